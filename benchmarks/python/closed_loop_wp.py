"""Work-precision of closed loops: our rk45 / cvode-bdf / cvode-adams against SciPy's solve_ivp.

    .venv/bin/python benchmarks/python/closed_loop_wp.py [--repeat N] [--quick]

Scenarios (Luukkonen 2011):
  pd              section 4's PD, 10 s, continuous: ours with control="continuous" (the controller in the
                  C++ right-hand side); SciPy on the same closed loop written in NumPy (model and PD with
                  the allocation, checked against the C++ ones below).
  integrated-pd   section 5.2, 12 s, continuous: SciPy's right-hand side calls the C++ model and
                  controller through the bindings (faster than NumPy would be: ~3 us a call).
  checkpoints     Fig. 14, first 3 s, a controller with memory sampled at 1 kHz (zero-order hold): ours
                  restarts at each sample; SciPy integrates segment by segment between samples.
For each rtol (atol = 1e-3 rtol) the table gives the error of the final state against a reference
(SciPy DOP853 at rtol 1e-13 on the same right-hand side, restarted at the controller's stop_times() as
ours is), steps, rhs and Jacobian evaluations, time
(best of --repeat), and the time ratio against SciPy's fastest method *at equal achieved error*: SciPy
is run over a finer rtol sweep, and its time at our error is interpolated (log-log) between the two
runs that bracket it; "n/r" when no SciPy run reached that error.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_ivp import best_time, numpy_rhs  # noqa: E402

import quadcopter as qc  # noqa: E402


def numpy_pd(p: qc.Params, gains: qc.PdGains = qc.PdGains()):
    """eq. (23) and the best-feasible allocation (control/pd.hpp, control/allocation.hpp) in NumPy."""
    m, g, l, k, b, wmax = p.m, p.g, p.l, p.k, p.b, p.omega_max
    I = (p.Ixx, p.Iyy, p.Izz)
    smax = wmax * wmax

    def squared(T, tx, ty, tz):
        a, rp, rt, ry = T / (4 * k), tx / (2 * k * l), ty / (2 * k * l), tz / (4 * b)
        return np.array([a - rt + ry, a - rp - ry, a + rt + ry, a + rp - ry])

    def fraction(s0, ds):
        t = 1.0
        for s, d in zip(s0, ds):
            r = s / -d if d < 0 else ((smax - s) / d if d > 0 else 1.0)
            t = min(r, t)
        return max(t, 0.0)

    def law(t, x):
        phi, th, psi, P, Q, R = x[6:12]
        sphi, cphi, cth, tth = math.sin(phi), math.cos(phi), math.cos(th), math.tan(th)
        eta_dot = (P + (sphi * Q + cphi * R) * tth, cphi * Q - sphi * R, (sphi * Q + cphi * R) / cth)
        T = (g + gains.kz_d * (0 - x[5]) + gains.kz_p * (0 - x[2])) * m / (cphi * cth)
        wrap = -psi - 2 * math.pi * round(-psi / (2 * math.pi))
        tau = ((gains.kphi_d * -eta_dot[0] + gains.kphi_p * -phi) * I[0],
               (gains.ktheta_d * -eta_dot[1] + gains.ktheta_p * -th) * I[1],
               (gains.kpsi_d * -eta_dot[2] + gains.kpsi_p * wrap) * I[2])
        T = min(max(T, 0.0), 4 * k * smax)
        s_T = squared(T, 0.0, 0.0, 0.0)
        ds_tilt, ds_yaw = squared(0.0, tau[0], tau[1], 0.0), squared(0.0, 0.0, 0.0, tau[2])
        s_tilt = s_T + fraction(s_T, ds_tilt) * ds_tilt
        return np.sqrt(np.clip(s_tilt + fraction(s_tilt, ds_yaw) * ds_yaw, 0.0, smax))

    return law


def scipy_closed(f, x0, t_final, method, rtol, stops=()):
    """The continuous closed loop, restarted at the controller's stop times (the kinks of its plan in t,
    where ours restart too: a step across one is only first-order accurate there)."""
    x, t0, nfev = np.array(x0, dtype=float), 0.0, 0
    for t1 in [s for s in stops if 0.0 < s < t_final] + [t_final]:
        sol = solve_ivp(f, (t0, t1), x, method=method, rtol=rtol, atol=1e-3 * rtol)
        if not sol.success:
            raise RuntimeError(f"solve_ivp {method}: {sol.message}")
        x, t0, nfev = sol.y[:, -1], t1, nfev + sol.nfev
    return x, nfev


def scipy_sampled(f, make_ctrl, x0, t_final, period, method, rtol):
    """A zero-order hold: solve_ivp between samples, the controller (with memory) called at each."""
    ctrl, x, nfev = make_ctrl(), np.array(x0, dtype=float), 0
    n = int(round(t_final / period))
    for i in range(n):
        a, b = i * period, (i + 1) * period if i + 1 < n else t_final
        w = np.asarray(ctrl.compute(a, x))
        sol = solve_ivp(f, (a, b), x, method=method, rtol=rtol, atol=1e-3 * rtol, args=(w,))
        if not sol.success:
            raise RuntimeError(f"solve_ivp {method}: {sol.message}")
        x, nfev = sol.y[:, -1], nfev + sol.nfev
    return x, nfev


def interpolated_time(runs, err):
    """SciPy's time at error `err` from (error, time) runs of one method, log-log between the bracket."""
    runs = sorted(runs)  # by error, increasing
    for (e0, t0), (e1, t1) in zip(runs[:-1], runs[1:]):
        if e0 <= err <= e1 and e0 > 0:
            w = (math.log(err) - math.log(e0)) / (math.log(e1) - math.log(e0)) if e1 > e0 else 0.0
            return math.exp(math.log(t0) + w * (math.log(t1) - math.log(t0)))
    if runs and runs[0][0] <= err:  # better than every run: the most accurate one's time is a lower bound
        return runs[0][1]
    return None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="timed runs per configuration (best is kept)")
    ap.add_argument("--quick", action="store_true", help="rtol 1e-6 and 1e-10 only, a coarser SciPy sweep")
    args = ap.parse_args(argv)
    t_start = time.perf_counter()
    p = qc.Params()
    ours = [m for m in ("rk45", "cvode-bdf", "cvode-adams") if qc.HAS_CVODE or m == "rk45"]
    rtols = (1e-6, 1e-10) if args.quick else (1e-4, 1e-6, 1e-8, 1e-10)
    sweep = [10.0 ** -e for e in (np.arange(3, 13.1, 1.0) if args.quick else np.arange(3, 13.1, 0.5))]

    # The NumPy closed loop of the PD is the C++ one.
    f_model, law = numpy_rhs(p), numpy_pd(p)
    pd, rng = qc.PdController(p), np.random.default_rng(3)
    for _ in range(50):
        x = rng.normal(size=12) * 0.4
        np.testing.assert_allclose(law(0.0, x), pd.compute(0.0, x), rtol=1e-12, atol=1e-9)

    def cases():
        sc = qc.papers.scenarios.get("luukkonen-pd")
        yield ("pd", sc, 10.0, lambda t, x: f_model(t, x, law(t, x)), None)
        sc = qc.papers.scenarios.get("luukkonen-integrated-pd")
        model, ctrl = sc.model, sc.omega
        yield ("integrated-pd", sc, 12.0, lambda t, x: model.derivative(x, ctrl.compute(t, x)), None)
        sc = qc.papers.scenarios.get("luukkonen-checkpoints")
        wind = sc.model
        yield ("checkpoints", sc, 3.0, lambda t, x, w: wind.derivative(x, w), lambda: sc.omega)

    print(f"{'scenario':14s} {'rtol':>6s} {'method':22s} {'error':>9s} {'steps':>7s} {'rhs':>7s} {'jac':>5s} "
          f"{'time [ms]':>10s} {'SciPy best at equal error':>28s}")
    misses = []
    for name, sc, t_final, f, make_ctrl in cases():
        period = 1e-3
        if make_ctrl is None:
            stops = tuple(sc.omega.stop_times())
            ref, _ = scipy_closed(f, sc.x0, t_final, "DOP853", 1e-13, stops)
            run_scipy = lambda m, r: scipy_closed(f, sc.x0, t_final, m, r, stops)  # noqa: E731
        else:
            ref, _ = scipy_sampled(f, make_ctrl, sc.x0, t_final, period, "DOP853", 1e-13)
            run_scipy = lambda m, r: scipy_sampled(f, make_ctrl, sc.x0, t_final, period, m, r)  # noqa: E731
        scipy_runs = {}
        for m in ("RK45", "DOP853", "LSODA"):
            runs = []
            for r in sweep:
                if make_ctrl is not None and r < 1e-11:
                    continue  # thousands of segments: the tightest tolerances take minutes
                try:
                    secs, (x, _) = best_time(lambda: run_scipy(m, r), 1)
                except RuntimeError:
                    continue
                runs.append((max(float(np.abs(x - ref).max()), 1e-16), secs))
            scipy_runs[m] = runs
        for rtol in rtols:
            for m in ours:
                kw = dict(t_final=t_final, dt=0.0, method=m, rtol=rtol, atol=1e-3 * rtol, max_steps=10 ** 7)
                if make_ctrl is not None:
                    kw["control_dt"] = period  # sampled at 1 kHz, as SciPy's segments
                secs, tr = best_time(lambda: sc.run(**kw), args.repeat)
                err = max(float(np.abs(tr.x[-1] - ref).max()), 1e-16)
                best = None
                for sm, runs in scipy_runs.items():
                    ts = interpolated_time(runs, err)
                    if ts is not None and (best is None or ts < best[1]):
                        best = (sm, ts)
                ratio = f"{best[0]:6s} {best[1] / secs:8.0f}x" if best else "n/r"
                if best and best[1] / secs < 50:
                    misses.append((name, rtol, m, best[1] / secs))
                s = tr.stats
                print(f"{name:14s} {rtol:6.0e} {'quadcopter ' + m:22s} {err:9.1e} {s.steps:7d} {s.rhs_evals:7d} "
                      f"{s.jac_evals:5d} {1e3 * secs:10.2f} {ratio:>28s}")
        for sm, runs in scipy_runs.items():
            pts = ", ".join(f"{e:.0e}:{1e3 * t:.0f}ms" for e, t in sorted(runs)[:: max(1, len(runs) // 4)])
            print(f"{name:14s} {'':6s} {'scipy ' + sm:22s} (error:time) {pts}")
    print(f"\nrows under the 50x target: {len(misses)}" + "".join(f"\n  {m}" for m in misses))

    # What a zero-order-hold restart costs: the section-4 PD (2 s) sampled every control_dt; the
    # slope of time against restarts (least squares over the three rates) is the cost of one.
    print("\nper-restart cost, section-4 PD 2 s, rtol 1e-8, sampled every control_dt (10, 100, 1000 Hz):")
    sc = qc.papers.scenarios.get("luukkonen-pd")
    for m in ours:
        pts = []
        for cdt in (1e-1, 1e-2, 1e-3):
            secs, tr = best_time(lambda: sc.run(method=m, t_final=2.0, dt=0.01, rtol=1e-8, atol=1e-11,
                                                control_dt=cdt), args.repeat)
            pts.append((tr.stats.reinits, secs, tr.stats.steps, tr.stats.err_test_fails))
        n, t = np.array([q[0] for q in pts], float), np.array([q[1] for q in pts])
        slope = np.polyfit(n, t, 1)[0]
        extra = (pts[-1][2] - pts[0][2]) / max(1, pts[-1][0] - pts[0][0])
        fails = (pts[-1][3] - pts[0][3]) / max(1, pts[-1][0] - pts[0][0])
        cont, _ = best_time(lambda: sc.run(method=m, t_final=2.0, dt=0.01, rtol=1e-8, atol=1e-11), args.repeat)
        print(f"  {m:12s} {1e6 * slope:8.1f} us per restart ({extra:.1f} extra steps, {fails:.2f} error-test "
              f"failures each); 1 kHz run {1e3 * pts[-1][1]:.1f} ms, continuous {1e3 * cont:.2f} ms")
    print(f"(total {time.perf_counter() - t_start:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
