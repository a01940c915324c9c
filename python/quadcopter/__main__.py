"""Command line: ``python -m quadcopter {list, run, demo, sweep, env, sysid, fmu}``; ``list``, ``run`` and
``demo`` are the papers' reproduction (``quadcopter.papers``)."""
from __future__ import annotations

import argparse
import math
import os
import stat
import sys
from pathlib import Path

from .papers import claims, scenarios
from ._sim import CONTROL_MODES, METHODS, VARIABLE_STEP_METHODS, SimulationError


def _check_output_file(path, option):
    """ValueError when `path` cannot be written, found before the run rather than after it."""
    p = Path(path)
    if p.is_dir():
        raise ValueError(f"{option} {path}: is a directory")
    if not p.parent.is_dir():
        raise ValueError(f"{option} {path}: the directory {p.parent} does not exist")
    if not p.exists():
        if not os.access(p.parent, os.W_OK | os.X_OK):
            raise ValueError(f"{option} {path}: cannot create a file in {p.parent} (permission denied)")
        return
    if not os.access(p, os.W_OK):
        raise ValueError(f"{option} {path}: not writable (permission denied)")
    if stat.S_ISCHR(p.stat().st_mode):  # a device such as /dev/full accepts the open, not the data
        try:
            with open(p, "ab") as f:
                f.write(b"\n")
                f.flush()
        except OSError as e:
            raise ValueError(f"{option} {path}: cannot be written ({e.strerror})") from None


def _prepare_output_dir(path, option):
    """Creates the folder `path` (ValueError when it cannot be, or is not writable) before the runs."""
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise ValueError(f"{option} {path}: exists and is not a directory")
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ValueError(f"{option} {path}: cannot create the directory ({e.strerror})") from None
    if not os.access(p, os.W_OK | os.X_OK):
        raise ValueError(f"{option} {path}: not writable (permission denied)")
    return p


def _plot(sc, traj, ctrl, path):
    from . import _core

    if isinstance(ctrl, _core.Se3Controller):
        from .papers.figures import plot_se3

        plot_se3(traj, ctrl, title=sc.description, path=path)
    else:
        from .plotting import plot_trajectory

        plot_trajectory(traj, title=sc.description, path=path)


def _positive(text: str) -> float:
    """An argparse type: a finite number > 0 (0 would mean something else to the API: continuous control,
    no limit)."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text}")
    return v


def _run(name, out_csv=None, out_png=None, method=None, dt=None, t_final=None, rtol=None, atol=None, control=None,
         control_dt=None, model=None, motors=False, max_step=None):
    sc = scenarios.get(name)
    if model is not None or motors:
        sc = sc.on_model(model, motors=motors)
    ctrl = sc.make_input()
    sc.make_input = lambda: ctrl  # keep the instance: the claims read a controller's memory
    extra = {} if control_dt is None else {"control_dt": control_dt}
    if max_step is not None:
        extra["max_step"] = max_step
    traj = sc.run(method=method, dt=dt, t_final=t_final, rtol=rtol, atol=atol, control=control, **extra)
    if out_csv:
        traj.to_csv(out_csv)
    if out_png:
        _plot(sc, traj, getattr(ctrl, "controller", ctrl), out_png)
    return sc, traj, ctrl


def _print_table(rows, out=sys.stdout):
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    for j, r in enumerate(rows):
        print("  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip(), file=out)
        if j == 0:
            print("  ".join("-" * w for w in widths), file=out)


def _sweep(args) -> int:
    from . import sweep
    from .sweep.summary import summary_text

    spec = sweep.SweepSpec.from_toml(args.spec)
    out = args.out or str(Path("out") / f"sweep-{spec.name}")
    try:
        result = sweep.run(spec, out, scheduler=args.scheduler, workers=args.workers, chunk_size=args.chunk_size,
                           fmt=args.format, progress=not args.no_progress, timeout=args.timeout,
                           plot=not args.no_plot)
    except KeyboardInterrupt:
        print(f"\ninterrupted: the chunks written are in {out}; the same command resumes", file=sys.stderr)
        return 130
    print(summary_text(spec.name, result.summary))
    reused = f", {result.chunks_reused} chunks found done" if result.chunks_reused else ""
    print(f"flew {result.flown} flights in {result.seconds:.1f} s, cluster start included ({result.chunks_run} "
          f"chunks{reused})")
    print(f"wrote {result.table_path}, {Path(out) / 'summary.json'}"
          + (f", {result.plot_path}" if result.plot_path else ""))
    return 0


def _env(args) -> int:
    """``env ID --out FILE``: one episode of a quadcopter.envs environment written as a GIF or MP4."""
    try:
        import gymnasium as gym
    except ImportError:
        raise RuntimeError("the env command needs gymnasium (pip install gymnasium)") from None
    from . import envs
    from .envs.policies import LqrPolicy, Se3Policy
    from .envs.render import record_episode

    if args.id not in envs.TASKS:
        raise ValueError(f"unknown environment {args.id!r}; the ids are {', '.join(envs.TASKS)}")
    _check_output_file(args.out, "--out")
    kw = {"render_mode": "rgb_array"}
    if args.seconds is not None:
        kw["episode_seconds"] = args.seconds
    env = gym.make(args.id, **kw)
    policy = None
    if args.policy in ("lqr", "se3"):
        model_based = (LqrPolicy if args.policy == "lqr" else Se3Policy)(env)
        policy = lambda obs, env: model_based(obs)  # noqa: E731
    result = record_episode(env, args.out, policy=policy, seed=args.seed, every=args.every)
    env.close()
    end = "terminated" if result["terminated"] else "truncated (time limit)"
    print(f"{args.id} ({args.policy} policy, seed {args.seed}): {result['steps']} steps, return "
          f"{result['return']:.2f}, {end}; wrote {result['frames']} frames to {args.out}")
    return 0


def _windows(spec_list, logs_by_name, option):
    """FlightLog windows from ``LOG:T0-T1`` specs (LOG a path given on the command line, or its file name)."""
    out = []
    for spec in spec_list or ():
        name, sep, span = spec.rpartition(":")
        t0, dash, t1 = span.partition("-")
        if not sep or not dash:
            raise ValueError(f"{option} {spec}: expected LOG:T0-T1 (seconds of the log's clock), e.g. log10:35-65")
        if name not in logs_by_name:
            raise ValueError(f"{option} {spec}: {name!r} is not one of the logs given ({', '.join(logs_by_name)})")
        try:
            a, b = float(t0), float(t1)
        except ValueError:
            raise ValueError(f"{option} {spec}: {t0!r}-{t1!r} are not numbers") from None
        out.append(logs_by_name[name].window(a, b))
    return out


def _sysid(args) -> int:
    """``sysid LOG... --vehicle V.toml --thrust LOG:T0-T1 ...``: identify, write report, figures, Params TOML."""
    from . import logs, sysid

    vehicle = sysid.read_params(args.vehicle)
    out = _prepare_output_dir(args.out, "--out")
    by_name = {}
    for path in args.logs:
        log = logs.read(path)
        by_name[path] = log
        by_name.setdefault(Path(path).name, log)
    fit = sysid.identify(vehicle, thrust=_windows(args.thrust, by_name, "--thrust"),
                         roll_pitch=_windows(args.roll_pitch, by_name, "--roll-pitch"),
                         yaw=_windows(args.yaw, by_name, "--yaw"), izz=args.izz, cutoff=args.cutoff,
                         bootstrap=args.bootstrap)
    report = fit.report()
    (out / "report.txt").write_text(report)
    c0, c1, c2 = fit.thrust_curve
    sysid.write_params(fit.params, out / "params.toml",
                       comment=f"Identified by python -m quadcopter sysid from {', '.join(args.logs)}\n"
                               f"thrust per rotor [N] = {c0:.6g} + {c1:.6g} u + {c2:.6g} u^2 in the lagged command u; "
                               f"tau_m = {fit.tau_m:.4g} s\nthe engine flies the square (alpha + beta u)^2 = "
                               f"k (motor_offset + motor_gain u)^2, alpha = {fit.square_curve[0]:.6g}, "
                               f"beta = {fit.square_curve[1]:.6g} sqrt(N); k is the vehicle's (no rotor speeds in the "
                               "logs), b = kappa k, omega_max = motor_offset + motor_gain: see "
                               "quadcopter.sysid.Identification.to_params; fly it with "
                               "NewtonEulerQuaternion(params, motors=True) on normalised commands")
    figures = [] if args.no_plot else fit.plot(out / "sysid")
    print(report, end="")
    print(f"wrote {out / 'report.txt'}, {out / 'params.toml'}" + "".join(f", {f}" for f in figures))
    return 0


def _wind_triple(text: str) -> tuple:
    """An argparse type: ``VX,VY,VZ``, three finite numbers [m/s]."""
    parts = text.split(",")
    try:
        v = tuple(float(p) for p in parts)
    except ValueError:
        v = ()
    if len(v) != 3 or not all(math.isfinite(c) for c in v):
        raise argparse.ArgumentTypeError(f"expected VX,VY,VZ (three finite numbers, m/s), got {text!r}")
    return v


def _fmu(args) -> int:
    """``fmu --model NAME [--motors] [--wind VX,VY,VZ] --kind cs|me [--solver rk4|cvode] --out FILE``."""
    from . import fmu

    _check_output_file(args.out, "--out")
    path = fmu.build(args.model, kind=args.kind, solver=args.solver, out=args.out, motors=args.motors, wind=args.wind,
                     step=args.step)
    target = fmu.resolve(args.model, motors=args.motors, wind=args.wind)
    inside = {"cs": f"co-simulation, {args.solver or 'rk4'} inside", "me": "model exchange"}[args.kind]
    print(f"wrote {path}: FMI 2.0 FMU of {target.name} ({inside}), binaries/linux64/{target.name}.so")
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m quadcopter", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="list the scenarios")
    run = sub.add_parser("run", help="run one scenario")
    run.add_argument("name", help="scenario name (see `list`)")
    run.add_argument("--method", choices=METHODS + ("cvode",),
                     help="integration method (cvode = cvode-bdf; default: the scenario's)")
    run.add_argument("--dt", type=_positive,
                     help="fixed-step methods: the step [s]; variable-step methods: the output interval [s]")
    run.add_argument("--rtol", type=_positive, help="relative tolerance (variable-step methods; default 1e-6)")
    run.add_argument("--atol", type=_positive, help="absolute tolerance (variable-step methods; default 1e-9)")
    run.add_argument("--t-final", type=float, help="end time [s]")
    run.add_argument("--max-step", type=_positive,
                     help="largest step of a variable-step method [s] (default: no limit)")
    run.add_argument("--control", choices=CONTROL_MODES,
                     help="controller evaluation: sampled (zero-order hold) or continuous (inside the right-hand "
                          "side, every method); default: the scenario's")
    run.add_argument("--control-dt", type=_positive,
                     help="sample the controller every CONTROL_DT s and hold it (implies --control sampled)")
    run.add_argument("--model", choices=tuple(scenarios.MODELS),
                     help="fly the scenario on this model instead of its own (scenarios on NewtonEuler or "
                          "NewtonEulerQuaternion; the initial state is converted)")
    run.add_argument("--motors", action="store_true",
                     help="add first-order motors (time constant: the params' tau_m, 0.05 s) to the model")
    run.add_argument("--csv", help="write the trajectory to this CSV file")
    run.add_argument("--plot", help="write a figure to this PNG file")
    demo = sub.add_parser("demo", help="run every scenario, write CSVs and figures, print the claims table")
    demo.add_argument("--out", default="out", help="output folder (default: out)")
    sw = sub.add_parser("sweep", help="a Monte-Carlo / parameter sweep on Dask (quadcopter.sweep), from a TOML spec")
    sw.add_argument("spec", help="the sweep's TOML file (keys: see quadcopter.sweep.SweepSpec, README)")
    sw.add_argument("--out", help="output folder; an interrupted sweep resumes there (default: out/sweep-NAME)")
    sw.add_argument("--scheduler", help="address of a running Dask scheduler, tcp://HOST:PORT (default: "
                                        "$QUADCOPTER_SCHEDULER, else an embedded LocalCluster)")
    sw.add_argument("--workers", type=int, help="worker processes of the embedded cluster (default: the CPU count)")
    sw.add_argument("--chunk-size", type=int, help="flights per task (default: 4 tasks per worker, at most 256 flights)")
    sw.add_argument("--format", choices=("parquet", "csv"), help="table format (default parquet)")
    sw.add_argument("--timeout", type=float, default=30.0, help="seconds to wait for the scheduler (default 30)")
    sw.add_argument("--no-progress", action="store_true", help="no progress bar")
    sw.add_argument("--no-plot", action="store_true", help="no summary.png")
    ev = sub.add_parser("env", help="fly one episode of a quadcopter.envs environment, write it as a GIF or MP4")
    ev.add_argument("id", nargs="?", default="quadcopter/Hover-v0",
                    help="environment id (quadcopter/Hover-v0, quadcopter/Waypoint-v0, quadcopter/Track-v0)")
    ev.add_argument("--out", required=True, help="output file: .gif (needs pillow) or .mp4 (needs ffmpeg or imageio-ffmpeg)")
    ev.add_argument("--policy", choices=("lqr", "se3", "random"), default="lqr",
                    help="the hover LQR on the observation (default), the SE(3) tracking controller, or random actions")
    ev.add_argument("--seed", type=int, default=0, help="episode seed (default 0)")
    ev.add_argument("--seconds", type=_positive, help="episode length [s] (default: the task's)")
    ev.add_argument("--every", type=int, default=4, help="render every EVERY-th action (default 4: 25 frames/s)")
    si = sub.add_parser("sysid", help="identify a vehicle from flight logs (quadcopter.sysid): lag, thrust curve, "
                                      "inertia, yaw ratio; writes a report, figures and the Params as TOML")
    si.add_argument("logs", nargs="+", metavar="LOG", help="flight logs (Bitcraze uSD or PX4 ULog)")
    si.add_argument("--vehicle", required=True,
                    help="TOML with a [params] table of what is known (m, layout, rotor_spins, ...)")
    si.add_argument("--thrust", action="append", required=True, metavar="LOG:T0-T1",
                    help="a window exciting the collective thrust (repeatable)")
    si.add_argument("--roll-pitch", action="append", metavar="LOG:T0-T1", help="a roll/pitch window (repeatable)")
    si.add_argument("--yaw", action="append", metavar="LOG:T0-T1", help="a yaw window (repeatable)")
    si.add_argument("--izz", type=_positive, help="Izz [kg m^2] if known (else Ixx + Iyy is assumed)")
    si.add_argument("--cutoff", type=_positive, default=30.0, help="low-pass cutoff [Hz] (default 30)")
    si.add_argument("--bootstrap", type=int, default=200, help="bootstrap replicates for the standard errors (default 200)")
    si.add_argument("--out", required=True, help="output folder")
    si.add_argument("--no-plot", action="store_true", help="no figures")
    fm = sub.add_parser("fmu", help="build an FMI 2.0 FMU of a model (quadcopter.fmu): co-simulation or model exchange")
    fm.add_argument("--model", required=True,
                    help="NewtonEuler (the papers' model) or NewtonEulerQuaternion (also newton-euler, ...)")
    fm.add_argument("--motors", action="store_true", help="first-order motors: the inputs are commanded speeds")
    fm.add_argument("--wind", type=_wind_triple, metavar="VX,VY,VZ",
                    help="a constant wind [m/s], world frame (its components are the FMU's parameters wind.x/y/z)")
    fm.add_argument("--kind", choices=("cs", "me"), default="cs",
                    help="cs: co-simulation, the FMU integrates (default); me: model exchange, the importer does")
    fm.add_argument("--solver", choices=("rk4", "cvode"),
                    help="the co-simulation FMU's integrator (default rk4; cvode needs SUNDIALS >= 6)")
    fm.add_argument("--step", type=_positive, default=1e-3, help="RK4's internal step [s] (default 0.001)")
    fm.add_argument("--out", required=True, help="the .fmu file to write")
    args = parser.parse_args(argv)

    try:
        if args.command == "list":
            for n in scenarios.names():
                print(f"{n:26s} {scenarios.get(n).description}")
            return 0
        if args.command == "sweep":
            return _sweep(args)
        if args.command == "env":
            return _env(args)
        if args.command == "sysid":
            return _sysid(args)
        if args.command == "fmu":
            return _fmu(args)
        if args.command == "run":
            if args.csv:
                _check_output_file(args.csv, "--csv")
            if args.plot:
                _check_output_file(args.plot, "--plot")
            sc, traj, _ = _run(args.name, args.csv, args.plot, args.method, args.dt, args.t_final, args.rtol, args.atol,
                               args.control, args.control_dt, args.model, args.motors, args.max_step)
            if traj.method in VARIABLE_STEP_METHODS:
                s = traj.stats
                print(f"{sc.name}: {traj.t.size} samples every {traj.dt:g} s, {traj.steps} steps ({traj.method}, "
                      f"rtol {1e-6 if args.rtol is None else args.rtol:g}, atol {1e-9 if args.atol is None else args.atol:g}): "
                      f"{s.rhs_evals} rhs evaluations, {s.jac_evals} Jacobians, "
                      f"{s.err_test_fails} error-test failures, {s.reinits} restarts ({traj.control} control)")
            else:
                print(f"{sc.name}: {traj.t.size} samples, {traj.steps} steps of {traj.dt:g} s ({traj.method})")
            for e in traj.events:
                print(f"  event {e.name!r} at t = {e.t:.9g} s")
            return 0
        out = _prepare_output_dir(args.out, "--out")
        rows = [("scenario", "claim", "source", "stated", "engine", "holds")]
        for n in scenarios.names():
            csv, png = out / f"{n}.csv", out / f"{n}.png"
            sc, traj, ctrl = _run(n, csv, png)
            print(f"{n}: wrote {csv} and {png}")
            if n == "luukkonen-checkpoints":
                from . import _core
                from .papers.figures import plot_path_xy

                xy = out / f"{n}-xy.png"
                plot_path_xy(traj, _core.luukkonen_checkpoints(), ctrl.legs, title=sc.description, path=xy)
                print(f"{n}: wrote {xy} (the x-y path, like Fig. 14)")
            for c in claims.measure(n, traj, ctrl):
                rows.append((n, c.claim, c.source, c.paper, c.engine, c.verdict))
        from .papers import sil  # beyond the registry: flown on the estimated state (sensors, issue 14)

        run_sil = sil.run()
        csv, png = out / f"{sil.NAME}.csv", out / f"{sil.NAME}.png"
        run_sil.sensed.to_csv(csv)
        sil.plot(run_sil, png)
        print(f"{sil.NAME}: wrote {csv} and {png}")
        for c in sil.measure(run_sil):
            rows.append((sil.NAME, c.claim, c.source, c.paper, c.engine, c.verdict))
        print()
        _print_table(rows)
        return 0
    except SimulationError as e:
        print(f"error: {e} ({e.trajectory.t.size} samples kept)", file=sys.stderr)
        return 2
    except (ValueError, OSError, RuntimeError) as e:  # OSError: an output that failed while being written;
        print(f"error: {e}", file=sys.stderr)          # RuntimeError: no Dask scheduler answered (sweep)
        return 2


if __name__ == "__main__":
    sys.exit(main())
