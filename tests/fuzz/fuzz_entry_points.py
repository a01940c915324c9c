"""Coverage-guided fuzzing (atheris) of the Python entry points: simulate (every method, every input
kind), rollout, Params, Schedule, Event, lqr, allocate, rate_control and the CLI's argument parsing.

Run by ``make fuzz`` (libFuzzer flags: ``-max_total_time``, ``-timeout`` for hangs, corpus folders).
A documented error (ValueError, TypeError, KeyError, SimulationError, RolloutError; SystemExit(2)
from the CLI's argparse) is a pass; any other exception, a crash of the extension or a hang fails.
Results that must hold whatever the input (finite rotor speeds from allocate, samples inside
[0, t_final]) are asserted too. Work per input is bounded (steps, drones, sizes) so that a slow but
legitimate request is never taken for a hang. Inputs that hit a known, unfixed defect are skipped by
``_known_defect``, naming it (today only lqr's RuntimeError on ill-conditioned weights): remove the
line when it is fixed.
"""
from __future__ import annotations

import contextlib
import io
import math
import os
import sys
import tempfile

os.environ.setdefault("MPLBACKEND", "Agg")

import atheris  # noqa: E402

with atheris.instrument_imports():
    import numpy as np
    import quadcopter as qc
    from quadcopter import __main__ as cli

EXPECTED = (ValueError, TypeError, KeyError, qc.SimulationError, qc.RolloutError)
MAX_STEPS = 20_000  # fixed-step runs and max_steps of variable-step runs: keeps every input quick
TMP = tempfile.mkdtemp(prefix="qc-fuzz-")

_SPECIAL_FLOATS = (0.0, -0.0, 1.0, -1.0, 1e-3, 0.5, 1e-300, 5e-324, 1e308, -1e308, math.inf, -math.inf,
                   math.nan, 700.0, 620.6, 1e3, 2.0**31, 2.0**63)
_SPECIAL_INTS = (0, 1, 2, -1, 3, 10, 100, 2**31, 2**31 - 1, 2**32, 2**63 - 1, 2**63, 2**64, -(2**63) - 1, 10**30)


class Known(Exception):
    """An input that hits a defect of issue 17 fixed elsewhere (named in the message)."""


def _known_defect(cond: bool, defect: str) -> None:
    if cond:
        raise Known(defect)


class Gen:
    """Values from the fuzzer's bytes: mostly sensible, sometimes hostile."""

    def __init__(self, data: bytes):
        self.fdp = atheris.FuzzedDataProvider(data)

    def pick(self, seq):
        return seq[self.fdp.ConsumeIntInRange(0, len(seq) - 1)]

    def chance(self, p: float) -> bool:
        return self.fdp.ConsumeProbability() < p

    def float(self, lo=-10.0, hi=10.0):
        k = self.fdp.ConsumeIntInRange(0, 9)
        if k == 0:
            return self.pick(_SPECIAL_FLOATS)
        if k == 1:
            return self.fdp.ConsumeFloat()  # any double, inf and nan included
        return lo + (hi - lo) * self.fdp.ConsumeProbability()

    def int(self, lo=0, hi=10):
        if self.chance(0.1):
            return self.pick(_SPECIAL_INTS)
        return self.fdp.ConsumeIntInRange(lo, hi)

    def hostile(self):
        return self.pick((None, "1", "abc", b"x", [], [[]], {}, {"a": 1}, object(), 1j, True, np.float32(1.0),
                          np.array([]), np.zeros((2, 2)), lambda *a: 0.0, math.nan, 2**70))

    def array(self, shape, lo=-10.0, hi=10.0):
        """An array of the given shape, now and then of another shape, dtype or kind."""
        if self.chance(0.05):
            return self.hostile()
        if self.chance(0.1):
            shape = tuple(self.fdp.ConsumeIntInRange(0, 5) for _ in range(self.fdp.ConsumeIntInRange(0, 3)))
        n = int(np.prod([int(d) for d in shape], dtype=object)) if shape else 1
        if n > 4096:  # generating it would be the hang, not the call
            return self.hostile()
        a = np.array([self.float(lo, hi) for _ in range(n)], dtype=float).reshape(shape)
        k = self.fdp.ConsumeIntInRange(0, 15)
        if k == 0:
            return a.tolist()
        if k == 1:
            return a.astype(np.float32)
        if k == 2:
            with np.errstate(all="ignore"):
                return np.nan_to_num(a).astype(np.int64)
        if k == 3 and a.ndim >= 1:
            return np.asfortranarray(np.repeat(a, 2, axis=0))[::2]  # strided view
        return a

    def state(self):
        x = np.zeros(12)
        x[:6] = [self.float(-5, 5) for _ in range(6)]
        x[6:9] = [self.float(-1.2, 1.2) for _ in range(3)]
        x[9:] = [self.float(-3, 3) for _ in range(3)]
        return self.array((12,)) if self.chance(0.1) else x

    def speeds(self, shape=(4,)):
        return self.array(shape, 0.0, 900.0)

    def params(self):
        if self.chance(0.7):
            return qc.Params()
        kw = {}
        for name in qc.Params.FIELDS:
            if self.chance(0.3):
                kw[name] = self.float(0.0, 2.0 * getattr(qc.Params(), name) + 1e-3) if self.chance(0.8) else self.hostile()
        if self.chance(0.05):
            kw[self.pick(("mass", "M", ""))] = 1.0
        return qc.Params(**kw)


def fuzz_params(g: Gen):
    p = g.params()
    name = g.pick(qc.Params.FIELDS)
    value = g.float() if g.chance(0.8) else g.hostile()
    setattr(p, name, value)
    qc.NewtonEuler(p)


def _model(g: Gen):
    p = g.params()
    return g.pick((qc.NewtonEuler, qc.EulerLagrange, qc.TangPhelps))(p) if g.chance(0.3) else qc.NewtonEuler(p)


def _omega(g: Gen, model):
    kind = g.fdp.ConsumeIntInRange(0, 5)
    if kind == 0:
        return g.speeds()
    if kind == 1:
        n = g.fdp.ConsumeIntInRange(0, 5)
        times = np.sort(g.array((n,), 0.0, 2.0)) if g.chance(0.8) else g.array((n,), -1.0, 2.0)
        return qc.Schedule(times, g.speeds((n, 4)))
    if kind == 2:
        out = g.speeds()
        return lambda t, x: out
    if kind == 3:
        p = model.params if hasattr(model, "params") else qc.Params()
        return qc.PdController(qc.Params(**{f: getattr(p, f) for f in qc.Params.FIELDS}), z_d=g.float(-2, 2))
    if kind == 4:
        return g.hostile()
    return model.hover_input() if hasattr(model, "hover_input") else g.speeds()


def fuzz_simulate(g: Gen):
    model = _model(g)
    x0 = g.state()
    omega = _omega(g, model)
    method = g.pick(qc.METHODS + ("cvode", "RK4", ""))
    t_final = g.float(0.0, 0.5)
    dt = g.pick((None, 1e-3, 1e-2, 0.1)) if g.chance(0.5) else g.float(1e-4, 0.1)
    kw = {}
    if g.chance(0.3):
        kw["record_every"] = g.int(1, 5)
    if g.chance(0.3):
        kw["rtol"] = g.float(1e-10, 1e-3)
    if g.chance(0.3):
        kw["atol"] = g.float(1e-12, 1e-3) if g.chance(0.7) else g.array((12,), 1e-12, 1e-3)
    if g.chance(0.3):
        kw["max_step"] = g.float(1e-4, 1.0)
    if g.chance(0.2):
        kw["first_step"] = g.float(1e-6, 0.1)
    if g.chance(0.2):
        kw["t_eval"] = g.array((g.fdp.ConsumeIntInRange(0, 6),), 0.0, 0.5)
    if g.chance(0.3):
        kw["events"] = [qc.Event.crossing(g.pick(("z", "x", "theta", 2, 11, 12, -1, "nope")), g.float(),
                                          direction=g.int(-1, 1), terminal=g.chance(0.5))
                        if g.chance(0.5) else (lambda t, x: x[2] - 0.1)]
    if g.chance(0.2):
        kw["jacobian"] = g.pick(("exact", "fd", "none"))
    if g.chance(0.2):
        kw["control_dt"] = g.pick((0.0, 1e-3, 0.01, math.inf, -1.0, math.nan))
    if g.chance(0.2):
        kw["control"] = g.pick(("sampled", "continuous", "x"))
    kw["max_steps"] = min(g.int(1, MAX_STEPS), MAX_STEPS) if g.chance(0.9) else g.int(-5, MAX_STEPS)

    # Bounded work: a fixed-step run of more than MAX_STEPS steps is slow, not wrong.
    if isinstance(t_final, float) and isinstance(dt, float) and dt > 0 and t_final / dt > MAX_STEPS:
        return
    if isinstance(kw.get("max_step"), float) and 0 < kw["max_step"] < 1e-3:
        kw["max_step"] = 1e-3

    traj = qc.simulate(model, x0, omega, t_final, dt, method, **kw)
    t = np.asarray(traj.t)
    assert t.size >= 1 and np.all(np.isfinite(t)) and t[0] >= 0 and t[-1] <= t_final * (1 + 1e-12) + 1e-300, t
    assert np.all(np.diff(t) >= 0), "sample times go back"
    if traj.status == "success":
        assert np.all(np.isfinite(traj.x)), "success with a non-finite state"


def fuzz_rollout(g: Gen):
    n = g.int(0, 16)
    steps = g.int(0, 200)
    n_ = n if 0 <= n <= 64 else 2  # array shapes from bounded sizes; the hostile n and steps still go in
    steps_ = steps if 0 <= steps <= 200 else 3
    x0 = g.array((n_, 12), -1.0, 1.0)
    omega_shape = g.pick(((n_, 4), (4,), (steps_, n_, 4)))
    omega = None if g.chance(0.2) else g.speeds(omega_shape)
    kw = {"method": g.pick(("rk4", "euler", "rk45", ""))}
    if g.chance(0.3):
        kw["record_every"] = g.int(1, 50)
    if g.chance(0.3):
        kw["threads"] = g.int(0, 4)
    if g.chance(0.3):
        kw["params"] = g.pick((g.params(), {"m": g.array((n_,), 0.1, 1.0)}, {"nope": 1.0}, g.array((n_, 13), 0.0, 1.0)))
    if g.chance(0.2):
        kw["controller"] = g.pick(("pd", {"kp_z": g.float()}, qc.PdController(qc.Params()), g.array((4, 12), -1, 1),
                                   g.hostile()))
    if g.chance(0.15):  # the in-loop body-rate controller: collective thrust and body rates
        kw["ctbr"] = g.pick((g.array((n_, 4), -10.0, 10.0), g.array((4,), -10.0, 10.0), g.hostile()))
        if g.chance(0.5):
            kw["rate_gains"] = g.pick((g.array((3,), -1.0, 50.0), g.hostile()))
    if g.chance(0.2):
        kw["check"] = False
    dt = g.float(1e-4, 1e-2)
    if not (isinstance(steps, int) and steps <= 10_000 and isinstance(n, int) and n <= 10_000):
        steps, n = 0, 0  # only the conversion of the arguments; work bounded below
    qc.rollout(x0, omega, dt, steps, **kw)


def fuzz_event(g: Gen):
    if g.chance(0.5):
        e = qc.Event.crossing(g.pick(("z", "vx", "psi", 0, 11, 12, -13, "bad", 1.5)), g.float(),
                              direction=g.int(-2, 2), terminal=g.chance(0.5), name=g.pick(("", "ground", "\x00é")))
    else:
        out = g.float()
        e = qc.Event(g.pick((lambda t, x: out, lambda t, x: "no", g.hostile())), name="g", direction=g.int(-1, 1))
    e(g.float(), g.state())


def fuzz_schedule(g: Gen):
    n = g.fdp.ConsumeIntInRange(0, 6)
    s = qc.Schedule(g.array((n,), -1.0, 3.0), g.speeds((n, g.pick((4, 4, 3)))))
    s(g.float(-1.0, 4.0))


def fuzz_lqr(g: Gen):
    n, m = g.pick(((12, 4), (2, 1), (3, 2), (1, 1), (0, 0), (2, 3)))
    A = g.array((n, n), -2.0, 2.0)
    B = g.array((n, m), -2.0, 2.0)
    q = g.array((n,), 0.0, 10.0)
    r = g.array((m,), 1e-3, 10.0)
    Q = np.diag(q) if isinstance(q, np.ndarray) and q.ndim == 1 else q
    R = np.diag(r) if isinstance(r, np.ndarray) and r.ndim == 1 else r
    if g.chance(0.2):
        A, B, Q, R = qc.NewtonEuler(qc.Params()).linearize(np.zeros(12), qc.NewtonEuler(qc.Params()).hover_input()) + (
            np.eye(12), np.eye(4) * g.float(1e-6, 1.0))
    try:
        K, P, eigs = qc.lqr(A, B, Q, R)
    except RuntimeError as e:
        # Finding (reported on issue 17, not one of D1-D11): extreme scaling (R = 1e308) ends in this
        # deliberate RuntimeError of analysis/linear_analysis.hpp rather than a ValueError. Accepted, only this one.
        _known_defect("too ill-conditioned" in str(e), "finding: lqr RuntimeError on ill-conditioned input")
        raise
    assert np.all(np.isfinite(K)) and np.all(np.isfinite(P)), "lqr returned non-finite gains without an error"


def fuzz_allocate(g: Gen):
    p = g.params()
    thrust = g.float(0.0, 20.0)
    tau = g.array((3,), -1.0, 1.0)
    a = qc.allocate(p, thrust, tau)
    w = np.asarray(a.omega)
    assert np.all(np.isfinite(w)) and np.all(w >= 0) and np.all(w <= p.omega_max), w


def fuzz_rate_control(g: Gen):
    p = g.params()
    k_w = g.pick(((20.0, 20.0, 10.0), g.array((3,), -1.0, 100.0), g.hostile()))
    a = qc.rate_control(p, g.float(0.0, 20.0), g.array((3,), -50.0, 50.0), g.array((3,), -50.0, 50.0), k_w)
    w = np.asarray(a.omega)
    assert np.all(np.isfinite(w)) and np.all(w >= 0) and np.all(w <= p.omega_max), w


_CLI_WORDS = ("list", "run", "demo", "luukkonen-open-loop", "luukkonen-pd", "tang-phelps-lqr", "nope", "--method",
              "rk4", "rk45", "cvode", "euler", "cvode-adams", "bogus", "--dt", "0.01", "1e-3", "0", "-1", "nan",
              "inf", "x", "--rtol", "1e-6", "--atol", "1e-9", "--t-final", "0.05", "0.2", "--control", "sampled",
              "continuous", "--csv", "--plot", "--out", "--help", "-h", "", "--", "--dt=0.02", "é", "1e400")


def fuzz_cli(g: Gen):
    argv = [g.pick(_CLI_WORDS) for _ in range(g.fdp.ConsumeIntInRange(0, 10))]
    if g.chance(0.2):
        argv.append(g.fdp.ConsumeUnicodeNoSurrogates(12))
    for i, a in enumerate(argv):  # output files go to the temporary folder
        if a in ("--csv", "--plot") and i + 1 < len(argv):
            argv[i + 1] = os.path.join(TMP, f"out{i}.{'csv' if a == '--csv' else 'png'}")
    if "demo" in argv[:1] and "--help" not in argv and "-h" not in argv:
        return  # runs all seven scenarios (tens of seconds): covered by make demo and the tests
    if "run" in argv[:1]:
        # Bounded work: a run is only as long as the parsed --t-final / --dt allow.
        try:
            t_final = float(argv[argv.index("--t-final") + 1]) if "--t-final" in argv else 25.0
            dt = float(argv[argv.index("--dt") + 1]) if "--dt" in argv else 1e-3
        except (ValueError, IndexError):
            t_final, dt = 0.0, 1.0
        if dt > 0 and t_final / dt > MAX_STEPS:
            return
    out, err = io.StringIO(), io.StringIO()
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = cli.main(argv)
    except SystemExit as e:  # argparse: 0 for --help, 2 for a usage error
        assert e.code in (0, 2), e.code
        return
    assert code in (0, 2), code
    if code == 2:
        assert err.getvalue().startswith("error: "), err.getvalue()


ENTRY_POINTS = (fuzz_simulate, fuzz_simulate, fuzz_simulate, fuzz_rollout, fuzz_params, fuzz_schedule, fuzz_event,
                fuzz_lqr, fuzz_allocate, fuzz_rate_control, fuzz_cli)


def test_one_input(data: bytes) -> None:
    g = Gen(data)
    entry = ENTRY_POINTS[g.fdp.ConsumeIntInRange(0, len(ENTRY_POINTS) - 1)]
    try:
        with np.errstate(all="ignore"):
            entry(g)
    except Known:
        pass
    except EXPECTED:
        pass


if __name__ == "__main__":
    atheris.Setup(sys.argv, test_one_input)
    atheris.Fuzz()
