"""Sweep throughput on Dask: flights per second with 1 and 2 worker processes, the scaling
efficiency, and the overhead of one chunk on a worker against the same chunk run in this process.

    .venv/bin/python benchmarks/python/sweep_scaling.py [--flights 2048] [--chunk-size 128] [--workers 1 2]

The sweep: Luukkonen's PD (Table 2 gains, z_d = 1 m, omega_max = 800 rad/s) on drones of random
mass, roll and pitch inertia, initial attitude and altitude, 5 s at 1 ms RK4 (one qc.rollout per
chunk), every metric kept (the saturation time included: one controller call per flight and 10 ms
sample). Each
embedded LocalCluster is started before the clock starts; the times cover submitting, flying,
sending the tables back and writing the chunks, the join, summary and plot. Every table is
checked equal, bit for bit, to the first.
"""
from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from quadcopter import sweep

SPEC = {
    "name": "bench", "seed": 1, "duration": 5.0, "dt": 1e-3, "record_every": 10,
    "controller": {"type": "pd", "z_d": 1.0},
    "params": {"m": {"uniform": [0.42, 0.55]}, "Ixx": {"uniform": [4.4e-3, 5.3e-3]},
               "Iyy": {"uniform": [4.4e-3, 5.3e-3]}, "omega_max": 800.0},
    "initial": {"phi": {"normal": [0.0, 0.15]}, "theta": {"normal": [0.0, 0.15]}, "z": {"uniform": [-0.5, 0.5]}},
    "failure": {"max_final_error": 0.05},
}


def timed_chunk(spec, a: int, b: int) -> float:
    """Seconds to fly flights a..b-1 with sweep.run_chunk, here (or on the worker that runs it)."""
    t0 = time.perf_counter()
    sweep.run_chunk(spec, a, b)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--flights", type=int, default=2048)
    ap.add_argument("--chunk-size", type=int, default=128)
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeats", type=int, default=5, help="single-chunk round trips timed per cluster")
    args = ap.parse_args()

    import pandas as pd
    from distributed import Client, LocalCluster

    spec = sweep.SweepSpec.from_dict({**SPEC, "samples": args.flights})
    c = args.chunk_size
    print(f"== load average: {' '.join(open('/proc/loadavg').read().split()[:3])}   ({os.cpu_count()} cores)")
    print(f"sweep: {spec.n_flights} flights of {spec.duration:g} s at dt = {spec.dt:g} s ({spec.method}), "
          f"chunks of {c}")

    # Local reference: the same chunk in this process (no Dask), median of a few.
    local_chunk = statistics.median(timed_chunk(spec, 0, c) for _ in range(args.repeats))
    print(f"local: one chunk of {c} flights in {local_chunk:.3f} s ({c / local_chunk:.1f} flights/s on one core)")
    lean = sweep.SweepSpec.from_dict({**spec.to_dict(), "metrics": [m for m in sweep.METRICS if m != "saturation_time"]})
    lean_chunk = statistics.median(timed_chunk(lean, 0, c) for _ in range(args.repeats))
    print(f"local, without saturation_time (no controller calls): {lean_chunk:.3f} s ({c / lean_chunk:.1f} flights/s)")

    rates = {}
    reference = None
    for n in args.workers:
        with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                          dashboard_address=None, silence_logs=40) as cluster, Client(cluster) as client:
            client.wait_for_workers(n, timeout=120)
            client.run(lambda: __import__("quadcopter.sweep"))  # imports done before the clock starts
            # per-chunk overhead: one chunk's round trip on a worker (submit, fly, table back) against
            # the same chunk here, and against its flying time measured on the worker itself
            trips, inside = [], []
            for i in range(args.repeats):
                t0 = time.perf_counter()
                inside.append(client.submit(timed_chunk, spec, 0, c, pure=False).result())
                trips.append(time.perf_counter() - t0)
            tiny = []
            for i in range(args.repeats):
                t0 = time.perf_counter()
                client.submit(sweep.run_chunk, spec, 0, 1, pure=False).result()
                tiny.append(time.perf_counter() - t0)
            with tempfile.TemporaryDirectory() as d:
                t0 = time.perf_counter()
                r = sweep.run(spec, Path(d) / "out", client=client, chunk_size=c, progress=False)
                wall = time.perf_counter() - t0
                table = r.table()
            if reference is None:
                reference = table
            else:
                pd.testing.assert_frame_equal(table, reference, check_exact=True)
            rates[n] = spec.n_flights / wall
            print(f"{n} worker{'s' if n > 1 else ''}: {spec.n_flights} flights in {wall:.2f} s = {rates[n]:.1f} flights/s"
                  f" (flying {r.seconds:.2f} s = {spec.n_flights / r.seconds:.1f} flights/s, then join, summary and"
                  f" figure {wall - r.seconds:.2f} s; failure rate {r.summary['failure_rate']:.3f}); one chunk on a worker "
                  f"{statistics.median(trips):.3f} s (median of {args.repeats}; flying it there "
                  f"{statistics.median(inside):.3f} s): overhead vs local {statistics.median(trips) - local_chunk:+.3f} s, "
                  f"Dask's own {statistics.median(t - i for t, i in zip(trips, inside)) * 1e3:.1f} ms; "
                  f"a 1-flight chunk round trip {1e3 * statistics.median(tiny):.1f} ms")
    if 1 in rates:
        for n, rate in rates.items():
            if n > 1:
                print(f"scaling efficiency {n} workers vs 1: {rate / (n * rates[1]):.2f} "
                      f"(speed-up {rate / rates[1]:.2f}x)")
    print("tables of every run equal bit for bit")


if __name__ == "__main__":
    main()
