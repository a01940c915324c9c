"""Command line: ``python -m quadcopter {list, run, demo}``."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from . import scenarios
from ._sim import METHODS, VARIABLE_STEP_METHODS, SimulationError


def _measure_open_loop(traj):
    """The outcomes Luukkonen (2011) section 3 reports, measured on a trajectory."""
    def at(t):
        return traj.x[int(np.argmin(np.abs(traj.t - t)))]

    deg = np.degrees
    return [
        ("climb in the first 0.5 s", "about 0.1 m", f"{at(0.5)[2]:.3f} m"),
        ("roll increase during the roll phase (0.5-1.0 s)", "about 25 deg", f"{deg(at(1.0)[6] - at(0.5)[6]):.1f} deg"),
        ("y velocity after the roll", "negative", f"{at(1.0)[4]:+.3f} m/s"),
        ("pitch increase during the pitch phase (1.0-1.5 s)", "about 22 deg", f"{deg(at(1.5)[7] - at(1.0)[7]):.1f} deg"),
        ("x velocity after the pitch", "positive", f"{at(1.5)[3]:+.3f} m/s"),
        ("yaw increase during the yaw phase (1.5-2.0 s)", "about 10 deg", f"{deg(at(2.0)[8] - at(1.5)[8]):.1f} deg"),
        ("vertical velocity at 2 s", "descending", f"{at(2.0)[5]:+.3f} m/s"),
    ]


CLAIMS = {"luukkonen-open-loop": _measure_open_loop}


def _run(name, out_csv=None, out_png=None, method=None, dt=None, t_final=None, rtol=None, atol=None):
    sc = scenarios.get(name)
    traj = sc.run(method=method, dt=dt, t_final=t_final, rtol=rtol, atol=atol)
    if out_csv:
        traj.to_csv(out_csv)
    if out_png:
        from .plotting import plot_trajectory

        plot_trajectory(traj, title=sc.description, path=out_png)
    return sc, traj


def _print_table(rows, out=sys.stdout):
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    for j, r in enumerate(rows):
        print("  ".join(c.ljust(w) for c, w in zip(r, widths)), file=out)
        if j == 0:
            print("  ".join("-" * w for w in widths), file=out)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m quadcopter", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="list the scenarios")
    run = sub.add_parser("run", help="run one scenario")
    run.add_argument("name", help="scenario name (see `list`)")
    run.add_argument("--method", choices=METHODS + ("cvode",),
                     help="integration method (cvode = cvode-bdf; default: the scenario's)")
    run.add_argument("--dt", type=float,
                     help="fixed-step methods: the step [s]; variable-step methods: the output interval [s]")
    run.add_argument("--rtol", type=float, help="relative tolerance (variable-step methods; default 1e-6)")
    run.add_argument("--atol", type=float, help="absolute tolerance (variable-step methods; default 1e-9)")
    run.add_argument("--t-final", type=float, help="end time [s]")
    run.add_argument("--csv", help="write the trajectory to this CSV file")
    run.add_argument("--plot", help="write a figure to this PNG file")
    demo = sub.add_parser("demo", help="run every scenario, write CSVs and figures, print the claims table")
    demo.add_argument("--out", default="out", help="output folder (default: out)")
    args = parser.parse_args(argv)

    try:
        if args.command == "list":
            for n in scenarios.names():
                print(f"{n:24s} {scenarios.get(n).description}")
            return 0
        if args.command == "run":
            sc, traj = _run(args.name, args.csv, args.plot, args.method, args.dt, args.t_final, args.rtol, args.atol)
            if traj.method in VARIABLE_STEP_METHODS:
                s = traj.stats
                print(f"{sc.name}: {traj.t.size} samples every {traj.dt:g} s, {traj.steps} steps ({traj.method}, "
                      f"rtol {1e-6 if args.rtol is None else args.rtol:g}, atol {1e-9 if args.atol is None else args.atol:g}): "
                      f"{s['rhs_evals']} rhs evaluations, {s['jac_evals']} Jacobians, "
                      f"{s['err_test_fails']} rejected steps, {s['reinits']} restarts")
            else:
                print(f"{sc.name}: {traj.t.size} samples, {traj.steps} steps of {traj.dt:g} s ({traj.method})")
            for e in traj.events:
                print(f"  event {e.name!r} at t = {e.t:.9g} s")
            return 0
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        rows = [("scenario", "paper's claim", "paper", "engine")]
        for n in scenarios.names():
            csv, png = out / f"{n}.csv", out / f"{n}.png"
            sc, traj = _run(n, csv, png)
            print(f"{n}: wrote {csv} and {png}")
            for claim, paper, measured in CLAIMS.get(n, lambda t: [])(traj):
                rows.append((n, claim, paper, measured))
        print()
        _print_table(rows)
        return 0
    except SimulationError as e:
        print(f"error: {e} ({e.trajectory.t.size} samples kept)", file=sys.stderr)
        return 2
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
