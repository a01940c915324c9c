"""Command line: ``python -m quadcopter {list, run, demo}``."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from . import scenarios
from ._sim import CONTROL_MODES, METHODS, VARIABLE_STEP_METHODS, SimulationError


def _at(traj, t):
    return traj.x[int(np.argmin(np.abs(traj.t - t)))]


def _yes(ok, why_not=""):
    return "yes" if ok else ("no" + (f" ({why_not})" if why_not else ""))


def _measure_open_loop(traj, _ctrl):
    """The outcomes Luukkonen (2011) section 3 reports, measured on a trajectory."""
    at = lambda t: _at(traj, t)  # noqa: E731
    deg = np.degrees
    climb, roll = at(0.5)[2], deg(at(1.0)[6] - at(0.5)[6])
    pitch, yaw = deg(at(1.5)[7] - at(1.0)[7]), deg(at(2.0)[8] - at(1.5)[8])
    return [
        ("climb in the first 0.5 s", "about 0.1 m", f"{climb:.3f} m", _yes(abs(climb - 0.1) < 0.01)),
        ("roll increase during the roll phase (0.5-1.0 s)", "about 25 deg", f"{roll:.1f} deg", _yes(abs(roll - 25) < 2)),
        ("y velocity after the roll", "negative", f"{at(1.0)[4]:+.3f} m/s", _yes(at(1.0)[4] < 0)),
        ("pitch increase during the pitch phase (1.0-1.5 s)", "about 22 deg", f"{pitch:.1f} deg", _yes(abs(pitch - 22) < 2)),
        ("x velocity after the pitch", "positive", f"{at(1.5)[3]:+.3f} m/s", _yes(at(1.5)[3] > 0)),
        ("yaw increase during the yaw phase (1.5-2.0 s)", "about 10 deg", f"{yaw:.1f} deg", _yes(abs(yaw - 10) < 2)),
        ("vertical velocity at 2 s", "descending", f"{at(2.0)[5]:+.3f} m/s", _yes(at(2.0)[5] < 0)),
    ]


def _measure_pd(traj, _ctrl):
    x5, xe = _at(traj, 5.0), traj.x[-1]
    ang5 = np.degrees(np.max(np.abs(x5[6:9])))
    return [
        ("altitude settled after 5 s (from z = 1 m)", "z -> 0", f"z(5 s) = {x5[2]:.3f} m", _yes(abs(x5[2]) < 0.1)),
        ("angles settled after 5 s (from 10 deg)", "-> 0", f"max |angle(5 s)| = {ang5:.2f} deg", _yes(ang5 < 0.5)),
        ("x drift before hovering", "over 1 m, +x", f"x = {xe[0]:+.3f} m", _yes(xe[0] > 1.0)),
        ("y drift before hovering", "about 0.5 m, -y", f"y = {xe[1]:+.3f} m", _yes(abs(xe[1] + 0.5) < 0.1)),
    ]


def _plan_error(traj, plan, t_from=0.0):
    err = [np.linalg.norm(x[:3] - plan.at(t)["pos"]) for t, x in zip(traj.t, traj.x) if t >= t_from]
    return max(err)


def _measure_feedforward(traj, _ctrl):
    from . import _core

    plan = _core.luukkonen_feedforward_plan()
    e = _plan_error(traj, plan)
    yz = np.max(np.abs(traj.x[:, 1:3]))
    p = _core.Params()
    coast = plan.axes[0].cruise_velocity
    th_drag = np.degrees(np.arctan(p.Ax * coast / (p.m * p.g)))
    th3 = np.degrees(_at(traj, 3.0)[7])
    return [
        ("simulated x equals the planned x", "same", f"max |xi - plan| = {e:.1e} m", _yes(e < 1e-4)),
        ("y and z stay zero", "zero", f"max |y|, |z| = {yz:.1e} m", _yes(yz < 1e-4)),
        ("theta constant while coasting (drag)", "constant", f"{th3:.3f} deg (drag needs {th_drag:.3f})",
         _yes(abs(th3 - th_drag) < 1e-3)),
        ("final position (a=1, b=0.5, c=2)", "-", f"x = {traj.x[-1, 0]:.4f} m", "-"),
    ]


def _measure_integrated_pd(traj, _ctrl):
    from . import _core

    plan = _core.luukkonen_integrated_pd_plan()
    e_all, e_late = _plan_error(traj, plan), _plan_error(traj, plan, 6.0)
    e_end = np.linalg.norm(traj.x[-1, :3] - plan.at(traj.t[-1])["pos"])
    return [
        ("close to the planned position after 6 s", "close", f"max error after 6 s = {e_late * 100:.1f} cm",
         _yes(e_late < 0.06)),
        ("keeps fluctuating close to the plan", "fluctuates", f"max error {e_all * 100:.1f} cm, at the end "
         f"{e_end * 1000:.1f} mm", _yes(e_all > e_late > e_end)),
    ]


def _measure_checkpoints(traj, ctrl):
    from . import _core

    dest = _core.luukkonen_checkpoints()[-1]
    legs = ctrl.legs
    replans = sum(1 for a, b in zip(legs, legs[1:]) if a[3] == b[3])
    d = np.linalg.norm(ctrl.arrival_position - dest) if ctrl.reached else float("nan")
    return [
        ("reaches the final destination", "reached", f"within {d:.2f} m at t = {ctrl.arrival_time:.1f} s",
         _yes(ctrl.reached)),
        ("realised position differs from the plan; replans", "replans",
         f"{len(legs)} legs for {len(_core.luukkonen_checkpoints())} checkpoints ({replans} replanned)",
         _yes(replans >= 1)),
    ]


def _measure_tp_uncontrolled(traj, _ctrl):
    moved = np.max(np.abs(traj.x - traj.x[0]))
    return [("position grows without bound", "grows", f"max |x(t) - X0| = {moved:.1e}",
             _yes(moved > 1.0, "X0 is an equilibrium: erratum TP10"))]


def _measure_tp_lqr(traj, _ctrl):
    x6 = _at(traj, 6.0)
    return [("back over the origin after 6 s", "hovers at 0", f"|xi(6 s)| = {np.linalg.norm(x6[:3]) * 1000:.1f} mm",
             _yes(np.linalg.norm(x6[:3]) < 5e-3))]


CLAIMS = {
    "luukkonen-open-loop": _measure_open_loop,
    "luukkonen-pd": _measure_pd,
    "luukkonen-feedforward": _measure_feedforward,
    "luukkonen-integrated-pd": _measure_integrated_pd,
    "luukkonen-checkpoints": _measure_checkpoints,
    "tang-phelps-uncontrolled": _measure_tp_uncontrolled,
    "tang-phelps-lqr": _measure_tp_lqr,
}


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
                      f"{s['rhs_evals']} rhs evaluations, {s['jac_evals']} Jacobians, "
                      f"{s['err_test_fails']} rejected steps, {s['reinits']} restarts")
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
            for row in CLAIMS[n](traj, ctrl):
                rows.append((n,) + tuple(row))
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
