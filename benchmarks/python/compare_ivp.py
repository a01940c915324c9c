"""Our integrators from Python against SciPy's solve_ivp on Luukkonen's section-3 scenario.

    .venv/bin/python benchmarks/python/compare_ivp.py [--repeat N]

The scenario: 2 s from hover, eight 0.25 s phases of piecewise-constant rotor speeds, output on a
0.01 s grid (201 samples). Ours: quadcopter.simulate with rk45, cvode-bdf, cvode-adams (C++ right-hand
side; restarts at the breakpoints). SciPy: solve_ivp with RK45, DOP853 and LSODA on a NumPy right-hand
side (the same equations, checked against the C++ model below), integrated segment by segment
between the breakpoints (what our solvers do internally; across a jump SciPy's step control would
only waste steps), output through t_eval. Same tolerances for all: rtol 1e-6 and 1e-10, atol =
1e-3 rtol.

Accuracy is the max-norm error over the grid against a reference computed independently of our
engine: SciPy DOP853 at rtol 1e-13 on the NumPy right-hand side (it agrees with our RK4 in long
double to ~1e-12). Time is the best of --repeat wall-clock runs, the whole call included. The table
gives, per tolerance, each method's time relative to our rk45 and rhs evaluations. Runs in well
under two minutes.
"""
from __future__ import annotations

import argparse
import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

import quadcopter as qc

T_FINAL = 2.0
DT_OUT = 0.01


def numpy_rhs(p: qc.Params):
    """The Newton-Euler right-hand side of include/quadcopter/models/newton_euler.hpp in NumPy."""
    m, g, l, k, b, IM = p.m, p.g, p.l, p.k, p.b, p.I_M
    Ixx, Iyy, Izz, Ax, Ay, Az = p.Ixx, p.Iyy, p.Izz, p.Ax, p.Ay, p.Az

    def f(t, x, w):
        vx, vy, vz, phi, th, psi, P, Q, R = x[3:12]
        w2 = w * w
        T = k * w2.sum()
        tau = (l * k * (w2[3] - w2[1]), l * k * (w2[2] - w2[0]), b * (w2[0] - w2[1] + w2[2] - w2[3]))
        h = IM * (-w[0] + w[1] - w[2] + w[3])  # rotor angular momentum / spin convention of rotors.hpp
        sphi, cphi, sth, cth, spsi, cpsi = math.sin(phi), math.cos(phi), math.sin(th), math.cos(th), math.sin(psi), math.cos(psi)
        Tm = T / m
        s = sphi * Q + cphi * R
        return np.array([
            vx, vy, vz,
            Tm * (cpsi * sth * cphi + spsi * sphi) - Ax * vx / m,
            Tm * (spsi * sth * cphi - cpsi * sphi) - Ay * vy / m,
            Tm * (cth * cphi) - g - Az * vz / m,
            P + s * sth / cth,
            cphi * Q - sphi * R,
            s / cth,
            ((Iyy - Izz) * Q * R - h * Q + tau[0]) / Ixx,
            ((Izz - Ixx) * P * R + h * P + tau[1]) / Iyy,
            ((Ixx - Iyy) * P * Q + tau[2]) / Izz,
        ])

    return f


def scipy_run(f, sched, x0, method, rtol, atol):
    """solve_ivp segment by segment between the breakpoints; output on the 0.01 s grid."""
    grid = np.linspace(0.0, T_FINAL, int(round(T_FINAL / DT_OUT)) + 1)
    times = [t for t in np.asarray(sched.times) if 0.0 < t < T_FINAL]
    edges = [0.0] + times + [T_FINAL]
    out, x, nfev = [x0[None, :]], x0.copy(), 0
    for a, b in zip(edges[:-1], edges[1:]):
        w = np.asarray(sched(a))
        te = np.append(grid[(grid > a + 1e-12) & (grid < b - 1e-12)], b)  # always end on b
        sol = solve_ivp(f, (a, b), x, method=method, t_eval=te, rtol=rtol, atol=atol, args=(w,))
        if not sol.success:
            raise RuntimeError(f"solve_ivp {method} failed: {sol.message}")
        on_grid = np.any(np.abs(grid - b) < 1e-12)
        out.append(sol.y.T if on_grid else sol.y.T[:-1])
        x = sol.y[:, -1]
        nfev += sol.nfev  # LSODA's count includes its difference-quotient Jacobians
    return np.vstack(out), nfev


def best_time(fn, repeat):
    best, result = math.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - t0)
    return best, result


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5, help="timed runs per configuration (best is kept)")
    args = ap.parse_args(argv)
    t_start = time.perf_counter()

    sc = qc.papers.scenarios.get("luukkonen-open-loop")
    model, sched, x0, p = sc.model, sc.omega, sc.x0, sc.model.params
    f = numpy_rhs(p)
    rng = np.random.default_rng(1)
    for _ in range(20):  # the NumPy right-hand side is the C++ one
        x = rng.normal(size=12) * 0.5
        w = rng.uniform(400, 800, size=4)
        np.testing.assert_allclose(f(0.0, x, w), model.derivative(x, w), rtol=1e-12, atol=1e-12)

    ref, _ = scipy_run(f, sched, x0, "DOP853", 1e-13, 1e-15)
    ours_rk4 = qc.simulate(model, x0, sched, T_FINAL, 1e-4, method="rk4", record_every=100).x
    print(f"reference: SciPy DOP853 rtol 1e-13 (NumPy rhs); our RK4 at 1e-4 s differs by "
          f"{np.max(np.abs(ours_rk4 - ref)):.1e}")

    ours = [m for m in ("rk45", "cvode-bdf", "cvode-adams") if qc.HAS_CVODE or m == "rk45"]
    rows = []
    for rtol in (1e-6, 1e-10):
        atol = 1e-3 * rtol
        base = None
        for m in ours:
            secs, tr = best_time(lambda: qc.simulate(model, x0, sched, T_FINAL, DT_OUT, method=m, rtol=rtol, atol=atol),
                                 args.repeat)
            err = np.max(np.abs(tr.x - ref))
            base = secs if m == "rk45" else base
            rows.append((rtol, f"quadcopter {m}", err, tr.stats["steps"], tr.stats["rhs_evals"], secs))
        for m in ("RK45", "DOP853", "LSODA"):
            secs, (x, nfev) = best_time(lambda: scipy_run(f, sched, x0, m, rtol, atol), max(1, args.repeat // 2))
            err = np.max(np.abs(x - ref))
            rows.append((rtol, f"scipy {m}", err, None, nfev, secs))

    print()
    print(f"section 3, 2 s, 201 samples; atol = 1e-3 rtol; time = best of {args.repeat} runs "
          f"(SciPy: best of {max(1, args.repeat // 2)})")
    hdr = f"{'rtol':>6s}  {'method':22s} {'max error':>10s} {'err/rtol':>8s} {'steps':>6s} {'rhs evals':>9s} " \
          f"{'time [ms]':>10s} {'vs our rk45':>11s}"
    print(hdr)
    print("-" * len(hdr))
    for rtol in (1e-6, 1e-10):
        sel = [r for r in rows if r[0] == rtol]
        base = next(r[5] for r in sel if r[1] == "quadcopter rk45")
        for _, name, err, steps, nfev, secs in sel:
            print(f"{rtol:6.0e}  {name:22s} {err:10.2e} {err / rtol:8.2f} {'' if steps is None else steps:>6} "
                  f"{nfev:9d} {1e3 * secs:10.3f} {secs / base:10.1f}x")
    print()
    for rtol in (1e-6, 1e-10):
        sel = {r[1]: r for r in rows if r[0] == rtol}
        pairs = [("scipy RK45", "quadcopter rk45"), ("scipy LSODA", "quadcopter cvode-bdf"),
                 ("scipy LSODA", "quadcopter cvode-adams")]
        txt = ", ".join(f"{a} / {b} = {sel[a][5] / sel[b][5]:.0f}x" for a, b in pairs if a in sel and b in sel)
        print(f"rtol {rtol:.0e}: time ratios {txt}")
    print(f"\n(total {time.perf_counter() - t_start:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
