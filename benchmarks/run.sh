#!/usr/bin/env bash
# Build the microbenchmarks in Release (-O3, portable x86-64 code: no -march=native, no -Ofast),
# run them and print ns per derivative / per integrator step with the templated/baseline ratios.
#
#   benchmarks/run.sh                 # from anywhere; builds into <repo>/build-release
#   RUNS=1 benchmarks/run.sh          # one pass instead of three
#   benchmarks/run.sh --benchmark-samples 100   # extra arguments go to quadcopter_bench
#
# Each Catch2 benchmark times a dependent chain of 1000 evaluations per sample; the per-step figure
# is the sample mean / 1000. The binary is run RUNS times (default 3, ~6 s each) and the table
# shows, per benchmark, the lowest of the RUNS means (other processes only ever add time; the
# spread across runs is printed too). Raw Catch2 XML reports: build-release/bench-<i>.xml.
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

runs="${RUNS:-3}"
status=0
xmls=()
for ((i = 1; i <= runs; ++i)); do
  xml="$build/bench-$i.xml"
  echo "== run $i/$runs: quadcopter_bench --benchmark-samples 50"
  "$build/benchmarks/quadcopter_bench" --benchmark-samples 50 --benchmark-resamples 10000 \
    -r xml -o "$xml" "$@" || status=$?
  xmls+=("$xml")
done

python3 - "${xmls[@]}" <<'PY'
import sys
import xml.etree.ElementTree as ET

CHAIN = 1000  # evaluations per benchmark sample (kChain in bench_core.cpp)

runs = {}  # name -> list of (mean, sd) per run, ns per evaluation
failed = set()
for path in sys.argv[1:]:
    root = ET.parse(path).getroot()
    for b in root.iter("BenchmarkResults"):
        mean = float(b.find("mean").get("value")) / CHAIN  # Catch2 reports nanoseconds per sample
        sd = float(b.find("standardDeviation").get("value")) / CHAIN
        runs.setdefault(b.get("name"), []).append((mean, sd))
    for tc in root.iter("TestCase"):
        r = tc.find("OverallResult")
        if r is not None and r.get("success") != "true":
            failed.add(tc.get("name"))
if failed:
    print("FAILED test cases:", ", ".join(sorted(failed)))

res = {name: min(v) for name, v in runs.items()}  # the run with the lowest mean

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
print(f"ns per evaluation: lowest of {len(sys.argv) - 1} run means, ± sd of that run's samples "
      f"(each sample = {CHAIN} chained evaluations)")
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
if len(sys.argv) > 2:
    print()
    print("run-to-run spread of the means (max/min - 1):")
    for name, v in runs.items():
        ms = [m for m, _ in v]
        print(f"  {name:40s} {100 * (max(ms) / min(ms) - 1):5.1f} %")
PY

# The same rk4_step in a consumer of the *installed* package, with its own Release flags
# (consumer/: find_package(quadcopter) and the exported target, as a user builds it; issue 31).
echo
echo "== rk4_step against the hand-written loop, from a consumer of the installed package"
# The build tree's compiler, so that the two figures compare one compiler; a failure here is
# reported in the exit status without stopping the benchmarks that follow.
cxx="$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")"
{ cmake --install "$build" --prefix "$build/install" >/dev/null &&
  cmake -S benchmarks/consumer -B "$build/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$repo/$build/install" >/dev/null &&
  cmake --build "$build/consumer" -j "$jobs" &&
  "$build/consumer/rk4_consumer"; } || status=$?

# Variable-step integrators: whole section-3 runs of simulate() per method and tolerance
# (bench_integrators.cpp), then the same from Python against SciPy's solve_ivp (compare_ivp.py).
echo
echo "== build quadcopter_bench_integrators"
cmake --build "$build" --target quadcopter_bench_integrators -j "$jobs"
ibench="$build/benchmarks/quadcopter_bench_integrators"
echo "== integrators on section 3: accuracy against an RK4 long-double reference, and work"
"$ibench" "accuracy and work of the integrators on section 3" || status=$?
ixml="$build/bench-integrators.xml"
echo "== integrators on section 3: time per run"
"$ibench" "time per section-3 run" --benchmark-samples 30 --benchmark-resamples 10000 -r xml -o "$ixml" || status=$?
python3 - "$ixml" <<'PY'
import sys
import xml.etree.ElementTree as ET

res = {}
for b in ET.parse(sys.argv[1]).getroot().iter("BenchmarkResults"):
    res[b.get("name")] = (float(b.find("mean").get("value")) / 1e3, float(b.find("standardDeviation").get("value")) / 1e3)
print(f"{'section 3, one simulate() run, 201 samples':44s} {'mean [us]':>10s} {'sd':>7s} {'vs rk45':>8s}")
for name, (m, s) in res.items():
    tol = name.split()[-1]
    key = "rtol=1e-06" if tol in ("rtol=1e-06", "dt=0.001") else "rtol=1e-10"
    base = res.get(f"section3 rk45 {key}", (float("nan"),))[0]
    print(f"{name:44s} {m:10.1f} {s:7.1f} {m / base:7.2f}x")
PY
# linearize() on Dual against Eigen's AutoDiffScalar (bench_jacobians.cpp): the same Jacobians, timed.
echo
echo "== build quadcopter_bench_jacobians"
cmake --build "$build" --target quadcopter_bench_jacobians -j "$jobs"
jxml="$build/bench-jacobians.xml"
"$build/benchmarks/quadcopter_bench_jacobians" --benchmark-samples 30 --benchmark-resamples 10000 -r xml -o "$jxml" || status=$?
python3 - "$jxml" <<'PY'
import sys
import xml.etree.ElementTree as ET

res = {b.get("name"): float(b.find("mean").get("value")) / 100 for b in ET.parse(sys.argv[1]).getroot().iter("BenchmarkResults")}
print(f"{'linearize, one call':64s} {'ns':>8s} {'vs Eigen':>9s}")
for name, ns in res.items():
    base = res.get(name.replace("Dual", "Eigen AutoDiffScalar"), float("nan"))
    print(f"{name.replace(' x100', ''):64s} {ns:8.0f} {ns / base:8.2f}x")
PY
# Batched rollouts (bench_batch.cpp): RK4 per drone-step for N = 1 ... 65,536, float/double, 1 and
# all threads, and the LQR design.
# The same per x86-64 level the CPU runs (quadcopter_bench_batch_<level>: the headers compiled with
# that level's flags, as a C++ user gets them; batch/isa.hpp).
flags=" $(grep -m1 '^flags' /proc/cpuinfo 2>/dev/null) "
levels=(baseline)
if [[ $flags == *" avx2 "* && $flags == *" fma "* ]]; then levels+=(avx2); fi
if [[ $flags == *" avx512f "* && $flags == *" avx512dq "* && $flags == *" avx512vl "* && ${levels[*]} == *avx2* ]]; then
  levels+=(avx512)
fi
for level in "${levels[@]}"; do
target=quadcopter_bench_batch
[ "$level" = baseline ] || target="quadcopter_bench_batch_$level"
echo
echo "== build $target"
cmake --build "$build" --target "$target" -j "$jobs"
bxml="$build/bench-batch-$level.xml"
echo "== batched RK4 at $level (one sample = one rollout of N x max(64, 2^18 / N) drone-steps), the trig of a step, LQR design"
"$build/benchmarks/$target" --benchmark-samples 10 --benchmark-resamples 1000 -r xml -o "$bxml" || status=$?
python3 - "$bxml" <<'PY'
import re
import sys
import xml.etree.ElementTree as ET

res = {}
other = {}
models = {}
trig = {}
single = {}
for b in ET.parse(sys.argv[1]).getroot().iter("BenchmarkResults"):
    mean = float(b.find("mean").get("value"))
    mm = re.match(r"batch rk4 (euler|quaternion)<(\w+)> N=(\d+) steps=(\d+) threads=(\d+)", b.get("name"))
    m = re.match(r"batch (rk4|trig|single)<(\w+)> N=(\d+) steps=(\d+) threads=(\d+)", b.get("name"))
    if m and m.group(1) == "single":  # one drone, rk4_step, per step
        single[m.group(2)] = mean / int(m.group(4))
    elif m and m.group(1) == "trig":  # 12 sincos_lanes per drone (4 stages x 3 angles)
        trig[m.group(2)] = (int(m.group(3)), mean / int(m.group(3)))
    elif mm:
        models[(mm.group(1), mm.group(2))] = (mean / (int(mm.group(3)) * int(mm.group(4))), mm.group(3), mm.group(5))
    elif m:  # one sample = one rollout of N x steps drone-steps
        res[(m.group(2), int(m.group(3)), int(m.group(5)))] = mean / (int(m.group(3)) * int(m.group(4)))
    else:
        other[b.get("name")] = mean
threads = sorted({k[2] for k in res})
cols = [(t, th) for t in ("float", "double") for th in threads]
print("batched RK4, ns per drone-step (M drone-steps/s)")
print(f"{'N':>7s} " + " ".join(f"{t + ' x' + str(th):>20s}" for t, th in cols))
for n in sorted({k[1] for k in res}):
    cells = []
    for t, th in cols:
        v = res.get((t, n, th))
        cells.append(f"{v:8.2f} ({1e3 / v:7.1f})" if v else f"{'n/a':>20s}")
    print(f"{n:7d} " + " ".join(f"{c:>20s}" for c in cells))
if models:
    print("quaternion vs NewtonEuler on the lanes, ns per drone-step (M drone-steps/s)")
    for t in ("float", "double"):
        if ("euler", t) in models and ("quaternion", t) in models:
            e, q = models[("euler", t)], models[("quaternion", t)]
            print(f"  {t:6s} N={e[1]} threads={e[2]}: NewtonEuler {e[0]:7.2f} ({1e3 / e[0]:6.1f}), "
                  f"quaternion {q[0]:7.2f} ({1e3 / q[0]:6.1f}), quaternion/NewtonEuler time {q[0] / e[0]:.2f}")
for t, ns in single.items():
    worst = max((v / ns, n) for (tt, n, th), v in res.items() if tt == t and n <= 64 and th == 1)
    print(f"single-drone rk4_step<{t}>: {ns:.1f} ns; batches of N <= 64 pay at most {worst[0]:.2f}x that per "
          f"drone-step (N = {worst[1]})")
for t, (n, ns) in trig.items():
    step = res.get((t, n, 1))
    frac = f", {100 * ns / step:.0f} % of the 1-thread RK4 drone-step at N = {n}" if step else ""
    print(f"trig of one {t} RK4 drone-step (12 sincos of the lanes): {ns:.2f} ns{frac}")
for name, mean in other.items():
    print(f"{name:44s} {mean / 1e3:10.1f} us")
PY
done

py="$repo/.venv/bin/python"
echo
if "$py" -c "import quadcopter, scipy" 2>/dev/null; then
  echo "== Python: quadcopter.simulate vs scipy.integrate.solve_ivp (benchmarks/python/compare_ivp.py)"
  "$py" benchmarks/python/compare_ivp.py || status=$?
  echo
  echo "== Python: closed loops (continuous and sampled control) vs solve_ivp (benchmarks/python/closed_loop_wp.py)"
  "$py" benchmarks/python/closed_loop_wp.py || status=$?
  echo
  echo "== Python: quadcopter.rollout vs NumPy, numba, SciPy, RotorPy (benchmarks/python/compare.py)"
  "$py" benchmarks/python/compare.py || status=$?
  echo
  echo "== Python: sweeps on Dask, 1 and 2 worker processes (benchmarks/python/sweep_scaling.py)"
  "$py" benchmarks/python/sweep_scaling.py 2>/dev/null || status=$?
else
  echo "== skipped benchmarks/python/compare_ivp.py: it needs the package and SciPy in .venv (make python)"
fi

exit "$status"
