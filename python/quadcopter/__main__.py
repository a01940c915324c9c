"""Command line: ``python -m quadcopter {list, run, demo}``."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from . import claims, scenarios
from ._sim import CONTROL_MODES, METHODS, VARIABLE_STEP_METHODS, SimulationError


def _run(name, out_csv=None, out_png=None, method=None, dt=None, t_final=None, rtol=None, atol=None, control=None):
    sc = scenarios.get(name)
    ctrl = sc.make_input()
    sc.make_input = lambda: ctrl  # keep the instance: the claims read a controller's memory
    traj = sc.run(method=method, dt=dt, t_final=t_final, rtol=rtol, atol=atol, control=control)
    if out_csv:
        traj.to_csv(out_csv)
    if out_png:
        from .plotting import plot_trajectory

        plot_trajectory(traj, title=sc.description, path=out_png)
    return sc, traj, ctrl


def _print_table(rows, out=sys.stdout):
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    for j, r in enumerate(rows):
        print("  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip(), file=out)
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
    run.add_argument("--control", choices=CONTROL_MODES,
                     help="controller evaluation: sampled (zero-order hold) or continuous (every integrator "
                          "stage; fixed-step methods only); default: the scenario's")
    run.add_argument("--csv", help="write the trajectory to this CSV file")
    run.add_argument("--plot", help="write a figure to this PNG file")
    demo = sub.add_parser("demo", help="run every scenario, write CSVs and figures, print the claims table")
    demo.add_argument("--out", default="out", help="output folder (default: out)")
    args = parser.parse_args(argv)

    try:
        if args.command == "list":
            for n in scenarios.names():
                print(f"{n:26s} {scenarios.get(n).description}")
            return 0
        if args.command == "run":
            sc, traj, _ = _run(args.name, args.csv, args.plot, args.method, args.dt, args.t_final, args.rtol, args.atol,
                               args.control)
            if traj.method in VARIABLE_STEP_METHODS:
                s = traj.stats
                print(f"{sc.name}: {traj.t.size} samples every {traj.dt:g} s, {traj.steps} steps ({traj.method}, "
                      f"rtol {1e-6 if args.rtol is None else args.rtol:g}, atol {1e-9 if args.atol is None else args.atol:g}): "
                      f"{s.rhs_evals} rhs evaluations, {s.jac_evals} Jacobians, "
                      f"{s.err_test_fails} rejected steps, {s.reinits} restarts")
            else:
                print(f"{sc.name}: {traj.t.size} samples, {traj.steps} steps of {traj.dt:g} s ({traj.method})")
            for e in traj.events:
                print(f"  event {e.name!r} at t = {e.t:.9g} s")
            return 0
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        rows = [("scenario", "paper's claim", "paper", "engine", "reproduced")]
        for n in scenarios.names():
            csv, png = out / f"{n}.csv", out / f"{n}.png"
            sc, traj, ctrl = _run(n, csv, png)
            print(f"{n}: wrote {csv} and {png}")
            if n == "luukkonen-checkpoints":
                from . import _core
                from .plotting import plot_path_xy

                xy = out / f"{n}-xy.png"
                plot_path_xy(traj, _core.luukkonen_checkpoints(), ctrl.legs, title=sc.description, path=xy)
                print(f"{n}: wrote {xy} (the x-y path, like Fig. 14)")
            for c in claims.measure(n, traj, ctrl):
                rows.append((n, c.claim, c.paper, c.engine, c.verdict))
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
