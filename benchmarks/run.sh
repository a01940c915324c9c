#!/usr/bin/env bash
# Build the microbenchmarks in Release (-O3, portable x86-64 code: no -march=native, no -Ofast),
# run them and print ns per derivative / per integrator step with the templated/baseline ratios.
#
#   benchmarks/run.sh                 # from anywhere; builds into <repo>/build-release
#   benchmarks/run.sh --benchmark-samples 100   # extra arguments go to quadcopter_bench
#
# Each Catch2 benchmark times a dependent chain of 1000 evaluations per sample; the per-step figure
# is the sample mean / 1000. The raw Catch2 XML report is kept in build-release/bench.xml.
# The figures are latencies on a shared machine: run it with nothing else busy (see the load
# average printed first) and expect a few per cent of run-to-run noise.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
build=build-release
jobs=2

echo "== load average: $(cut -d' ' -f1-3 /proc/loadavg)   ($(nproc) cores)"

echo "== configure + build ($build, Release)"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DQUADCOPTER_BUILD_BENCHMARKS=ON -DQUADCOPTER_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" --target quadcopter_bench -j "$jobs"

xml="$build/bench.xml"
echo "== run quadcopter_bench (50 samples per benchmark)"
status=0
"$build/benchmarks/quadcopter_bench" --benchmark-samples 50 --benchmark-resamples 10000 \
  -r xml -o "$xml" "$@" || status=$?

python3 - "$xml" <<'PY'
import sys
import xml.etree.ElementTree as ET

CHAIN = 1000  # evaluations per benchmark sample (kChain in bench_core.cpp)
root = ET.parse(sys.argv[1]).getroot()

res = {}
for b in root.iter("BenchmarkResults"):
    mean = float(b.find("mean").get("value")) / CHAIN  # Catch2 reports nanoseconds per sample
    sd = float(b.find("standardDeviation").get("value")) / CHAIN
    res[b.get("name")] = (mean, sd)

failed = [tc.get("name") for tc in root.iter("TestCase")
          if tc.find("OverallResult") is not None and tc.find("OverallResult").get("success") != "true"]
if failed:
    print("FAILED test cases:", ", ".join(failed))

def cell(name):
    if name not in res:
        return "     n/a      "
    m, s = res[name]
    return f"{m:7.1f} ±{s:5.1f}"

rows = [
    ("derivative", "NewtonEuler<double>::derivative x1000", "NewtonEuler<float>::derivative x1000",
     "baseline_derivative x1000"),
    ("rk4_step", "rk4_step<double> x1000", "rk4_step<float> x1000", "baseline_rk4_step x1000"),
    ("euler_step", "euler_step<double> x1000", None, None),
]
print()
print(f"ns per evaluation (mean ± sd over samples of {CHAIN})")
print(f"{'':12s} {'double':>14s} {'float':>14s} {'baseline':>14s}")
for label, d, f, b in rows:
    print(f"{label:12s} {cell(d):>14s} {cell(f) if f else '':>14s} {cell(b) if b else '':>14s}")

def ratio(a, b):
    if a in res and b in res:
        return res[a][0] / res[b][0]
    return float("nan")

print()
print(f"rk4_step<double> / baseline_rk4_step      = "
      f"{ratio('rk4_step<double> x1000', 'baseline_rk4_step x1000'):.3f}")
print(f"derivative<double> / baseline_derivative  = "
      f"{ratio('NewtonEuler<double>::derivative x1000', 'baseline_derivative x1000'):.3f}")
print(f"rk4_step<double> / derivative<double>     = "
      f"{ratio('rk4_step<double> x1000', 'NewtonEuler<double>::derivative x1000'):.2f}  (4 stages)")
print(f"rk4_step<float> / rk4_step<double>        = "
      f"{ratio('rk4_step<float> x1000', 'rk4_step<double> x1000'):.3f}")
PY

exit "$status"
