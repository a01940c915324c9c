"""Batched simulation: quadcopter.rollout against the tools a user would pick instead, in one run.

The same Newton-Euler model (Luukkonen 2011 with this engine's corrected conventions, default Params)
and the same scenario (N drones from random states near hover, constant rotor speeds near hover,
RK4, dt = 1 ms) in:

* quadcopter.rollout, float32 and float64, one thread and every core, at every x86-64 level the CPU
  runs (quadcopter.batch_isa_levels(): baseline SSE2, AVX2 + FMA, AVX-512);
* pure NumPy, vectorised over the drones (structure of arrays), float32 and float64;
* numba @njit, a loop over drones and steps, serial and parallel=True (prange over drones), without
  and with fastmath=True (the best numba kernel: scalar, non-allocating, contracted and reassociated);
* SciPy solve_ivp (RK45, rtol 1e-6, atol 1e-9) on one drone, the NumPy right-hand side;
* RotorPy's Multirotor.step (its own model and its solve_ivp integration; its step rate only).

Each figure is the best of --repeat runs after a warm-up (numba's compilation excluded). Every
implementation's final states are checked against quadcopter.rollout (float64). Prints one table;
benchmarks/README.md shows the latest with the machine it ran on.

    .venv/bin/python benchmarks/python/compare.py [--n 16384] [--steps 200] [--repeat 3]
"""
from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np

import quadcopter as qc

P = qc.Params()
PARAMS = np.array([P.m, P.g, P.l, P.k, P.b, P.I_M, P.Ixx, P.Iyy, P.Izz, P.Ax, P.Ay, P.Az])


def scenario(n, seed=0):
    rng = np.random.default_rng(seed)
    x0 = 0.2 * rng.uniform(-1, 1, (n, 12))
    omega = qc.hover_speed(P) * (1 + 0.01 * rng.uniform(-1, 1, (n, 4)))
    return x0, omega


def best_of(repeat, fn):
    fn()  # warm-up (numba compiles here)
    best = float("inf")
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


# ---- pure NumPy, structure of arrays: x is (12, N) --------------------------------------------
def numpy_derivative(x, w, p):
    m, g, l, k, b, I_M, Ixx, Iyy, Izz, Ax, Ay, Az = p
    w1, w2, w3, w4 = w[0] * w[0], w[1] * w[1], w[2] * w[2], w[3] * w[3]
    T = k * (w1 + w2 + w3 + w4)
    lk = l * k
    tau_phi, tau_theta, tau_psi = lk * (w4 - w2), lk * (w3 - w1), b * (w1 - w2 + w3 - w4)
    spin = -w[0] + w[1] - w[2] + w[3]
    vx, vy, vz = x[3], x[4], x[5]
    sphi, cphi = np.sin(x[6]), np.cos(x[6])
    sth, cth = np.sin(x[7]), np.cos(x[7])
    spsi, cpsi = np.sin(x[8]), np.cos(x[8])
    pr, qr, rr = x[9], x[10], x[11]
    Tm = T / m
    s = sphi * qr + cphi * rr
    h = I_M * spin
    return np.stack([
        vx, vy, vz,
        Tm * (cpsi * sth * cphi + spsi * sphi) - Ax * vx / m,
        Tm * (spsi * sth * cphi - cpsi * sphi) - Ay * vy / m,
        Tm * (cth * cphi) - g - Az * vz / m,
        pr + s * sth / cth,
        cphi * qr - sphi * rr,
        s / cth,
        ((Iyy - Izz) * qr * rr - h * qr + tau_phi) / Ixx,
        ((Izz - Ixx) * pr * rr + h * pr + tau_theta) / Iyy,
        ((Ixx - Iyy) * pr * qr + tau_psi) / Izz,
    ])


def numpy_rollout(x0, omega, dt, steps, dtype):
    x = np.ascontiguousarray(x0.T, dtype=dtype)
    w = np.ascontiguousarray(omega.T, dtype=dtype)
    p = PARAMS.astype(dtype)
    h, half, sixth, two = dtype(dt), dtype(dt / 2), dtype(dt / 6), dtype(2)
    for _ in range(steps):
        k1 = numpy_derivative(x, w, p)
        k2 = numpy_derivative(x + half * k1, w, p)
        k3 = numpy_derivative(x + half * k2, w, p)
        k4 = numpy_derivative(x + h * k3, w, p)
        x = x + sixth * (k1 + two * (k2 + k3) + k4)
    return x.T


# ---- numba: scalar code, a loop over drones ---------------------------------------------------
def make_numba(fastmath=False):
    import numba

    @numba.njit(inline="always", fastmath=fastmath)
    def deriv(x, w, p, out):
        m, g, l, k, b, I_M, Ixx, Iyy, Izz, Ax, Ay, Az = (p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8],
                                                          p[9], p[10], p[11])
        w1, w2, w3, w4 = w[0] * w[0], w[1] * w[1], w[2] * w[2], w[3] * w[3]
        T = k * (w1 + w2 + w3 + w4)
        lk = l * k
        spin = -w[0] + w[1] - w[2] + w[3]
        sphi, cphi = np.sin(x[6]), np.cos(x[6])
        sth, cth = np.sin(x[7]), np.cos(x[7])
        spsi, cpsi = np.sin(x[8]), np.cos(x[8])
        vx, vy, vz, pr, qr, rr = x[3], x[4], x[5], x[9], x[10], x[11]
        Tm = T / m
        s = sphi * qr + cphi * rr
        h = I_M * spin
        out[0], out[1], out[2] = vx, vy, vz
        out[3] = Tm * (cpsi * sth * cphi + spsi * sphi) - Ax * vx / m
        out[4] = Tm * (spsi * sth * cphi - cpsi * sphi) - Ay * vy / m
        out[5] = Tm * (cth * cphi) - g - Az * vz / m
        out[6] = pr + s * sth / cth
        out[7] = cphi * qr - sphi * rr
        out[8] = s / cth
        out[9] = ((Iyy - Izz) * qr * rr - h * qr + lk * (w4 - w2)) / Ixx
        out[10] = ((Izz - Ixx) * pr * rr + h * pr + lk * (w3 - w1)) / Iyy
        out[11] = ((Ixx - Iyy) * pr * qr + b * (w1 - w2 + w3 - w4)) / Izz

    def body(x0, omega, c, steps, p, out):
        n = x0.shape[0]
        for i in numba.prange(n):
            x = x0[i].copy()
            w = omega[i]
            t = np.empty_like(x)
            k1, k2, k3, k4 = np.empty_like(x), np.empty_like(x), np.empty_like(x), np.empty_like(x)
            h, half, sixth, two = c[0], c[1], c[2], c[3]
            for _ in range(steps):
                deriv(x, w, p, k1)
                for j in range(12):
                    t[j] = x[j] + half * k1[j]
                deriv(t, w, p, k2)
                for j in range(12):
                    t[j] = x[j] + half * k2[j]
                deriv(t, w, p, k3)
                for j in range(12):
                    t[j] = x[j] + h * k3[j]
                deriv(t, w, p, k4)
                for j in range(12):
                    x[j] = x[j] + sixth * (k1[j] + two * (k2[j] + k3[j]) + k4[j])
            out[i] = x

    serial = numba.njit(body, fastmath=fastmath)
    parallel = numba.njit(body, parallel=True, fastmath=fastmath)

    def run(fn, x0, omega, dt, steps, dtype):
        x0c, wc = np.ascontiguousarray(x0, dtype), np.ascontiguousarray(omega, dtype)
        c = np.array([dt, dt / 2, dt / 6, 2.0], dtype=dtype)
        out = np.empty_like(x0c)
        fn(x0c, wc, c, steps, PARAMS.astype(dtype), out)
        return out

    return (lambda *a: run(serial, *a)), (lambda *a: run(parallel, *a)), numba.get_num_threads()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=16384, help="drones (default 16384)")
    ap.add_argument("--steps", type=int, default=200, help="RK4 steps of 1 ms (default 200)")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    n, steps, dt = args.n, args.steps, 1e-3
    cores = os.cpu_count() or 1
    x0, omega = scenario(n)
    ref = qc.rollout(x0, omega, dt, steps).final
    rows = []  # (name, dtype, threads, drones, steps, seconds, max rel diff vs ref)

    def add(name, dtype, threads, drones, nsteps, fn, compare=True):
        sec, out = best_of(args.repeat, fn)
        diff = float("nan")
        if compare and out is not None:
            diff = float(np.max(np.abs(np.asarray(out, np.float64) - ref[:drones])) / np.max(np.abs(ref[:drones])))
        rows.append((name, dtype, threads, drones, nsteps, sec, diff))

    default_isa = qc.batch_isa()
    for level in qc.batch_isa_levels():
        qc.set_batch_isa(level)
        name = "quadcopter.rollout" if level == default_isa else f"quadcopter.rollout [{level}]"
        for dtype in (np.float32, np.float64):
            xd, wd = x0.astype(dtype), omega.astype(dtype)
            for th in sorted({1, cores}):
                add(name, dtype.__name__, th, n, steps, lambda: qc.rollout(xd, wd, dt, steps, threads=th).final)
    qc.set_batch_isa(default_isa)
    for dtype in (np.float32, np.float64):
        add("NumPy (vectorised over N)", dtype.__name__, 1, n, steps,
            lambda: numpy_rollout(x0, omega, dt, steps, dtype))
    nb_threads = cores
    try:
        for fm in (False, True):
            nb_serial, nb_parallel, nb_threads = make_numba(fastmath=fm)
            tag = ", fastmath=True" if fm else ""
            for dtype in (np.float32, np.float64):
                add(f"numba @njit({tag[2:]})" if fm else "numba @njit", dtype.__name__, 1, n, steps,
                    lambda: nb_serial(x0, omega, dt, steps, dtype))
                add(f"numba @njit(parallel=True{tag})", dtype.__name__, nb_threads, n, steps,
                    lambda: nb_parallel(x0, omega, dt, steps, dtype))
    except ImportError:
        print("numba not installed (pip install -r requirements-bench.txt): skipped")

    from scipy.integrate import solve_ivp

    def ivp():
        f = lambda t, x: numpy_derivative(x, omega[0], PARAMS)  # noqa: E731
        sol = solve_ivp(f, (0.0, steps * dt), x0[0], method="RK45", rtol=1e-6, atol=1e-9)
        return sol.y[:, -1][None, :]

    add("SciPy solve_ivp RK45 (1 drone, rtol 1e-6)", "float64", 1, 1, steps, ivp)

    try:
        from rotorpy.vehicles.hummingbird_params import quad_params
        from rotorpy.vehicles.multirotor import Multirotor

        rp_steps = max(20, min(steps, 200))
        vehicle = Multirotor(quad_params)
        w_hover = np.full(4, np.sqrt(quad_params["mass"] * 9.81 / (4 * quad_params["k_eta"])))

        def rotorpy_run():
            state = {"x": np.zeros(3), "v": np.zeros(3), "q": np.array([0.0, 0, 0, 1]), "w": np.zeros(3),
                     "wind": np.zeros(3), "rotor_speeds": w_hover.copy()}
            for _ in range(rp_steps):
                state = vehicle.step(state, {"cmd_motor_speeds": w_hover}, dt)
            return None

        add("RotorPy Multirotor.step (own model, 1 drone)", "float64", 1, 1, rp_steps, rotorpy_run, compare=False)
    except ImportError:
        print("rotorpy not installed (pip install -r requirements-dev.txt): skipped")

    def rate(r):
        return r[3] * r[4] / r[5]

    def find(name, dtype, threads):
        for r in rows:
            if r[0] == name and r[1] == dtype and r[2] == threads:
                return r
        return None

    print(f"machine: {platform.processor() or platform.machine()}, {cores} cores, {platform.system()} "
          f"{platform.release()}, Python {platform.python_version()}, NumPy {np.__version__}")
    print(f"scenario: N = {n} drones, {steps} RK4 steps of {dt * 1e3:g} ms from random states near hover; "
          f"best of {args.repeat}\n")
    head = (f"{'implementation':46s} {'dtype':8s} {'thr':>3s} {'N':>6s} {'time [s]':>9s} {'ns/drone-step':>13s} "
            f"{'M drone-steps/s':>15s} {'quadcopter is':>13s} {'max rel diff':>12s}")
    print(head)
    print("-" * len(head))
    for r in rows:
        qc_row = find("quadcopter.rollout", r[1], r[2]) or find("quadcopter.rollout", r[1], cores)
        ratio = rate(qc_row) / rate(r) if qc_row else float("nan")
        print(f"{r[0]:46s} {r[1]:8s} {r[2]:3d} {r[3]:6d} {r[5]:9.4f} {1e9 / rate(r):13.1f} {rate(r) / 1e6:15.3f} "
              f"{ratio:12.1f}x {r[6]:12.1e}")
    print("\n'quadcopter is': quadcopter.rollout's drone-steps/s (same dtype, same thread count; for the "
          "single-drone tools its\n1-thread figure) divided by the row's. RotorPy: its own model; only its "
          "step rate is comparable.")
    for dtype in ("float32", "float64"):
        nbs = [r for r in (find("numba @njit(parallel=True)", dtype, nb_threads),
                           find("numba @njit(parallel=True, fastmath=True)", dtype, nb_threads)) if r]
        if not nbs:
            continue
        nb = max(nbs, key=rate)
        for level in qc.batch_isa_levels():
            q = find("quadcopter.rollout", dtype, cores) if level == qc.batch_isa() else find(
                f"quadcopter.rollout [{level}]", dtype, cores)
            if q:
                print(f"{dtype} {level:8s}: quadcopter.rollout ({cores} threads) {rate(q) / 1e6:6.1f} M drone-steps/s "
                      f"= {rate(q) / rate(nb):.1f}x the best numba parallel ({nb[0]}, {rate(nb) / 1e6:.1f} M/s)")


if __name__ == "__main__":
    main()
