"""Closed-loop ODEs from Python: control="continuous" with rk45 and CVODE against an independent
high-accuracy reference (SciPy's DOP853 at rtol 1e-12 on the same closed loop), controller
Jacobians, Python controllers inside the right-hand side, and what stops such a run."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import quadcopter as qc

VARIABLE = [m for m in ("rk45", "cvode-bdf", "cvode-adams") if m == "rk45" or qc.HAS_CVODE]


# The breakpoints of section 5's jounce plan (eq. 28, a = 1, b = 0.5 s, c = 2 s): its pieces last
# b, 2b, b, c, b, 2b, b, and the plan's higher derivatives have kinks where they meet. DOP853 run
# straight across them is only good to ~1e-6 at rtol 1e-12 (measured: 9e-7 between rtol 1e-12 and
# 1e-13, against 1e-11 when it stops at each breakpoint), too coarse for a 1e-6 test. Written out
# here, not taken from the controller, so that the reference does not depend on what it checks.
_PLAN_BREAKS = (0.5, 1.5, 2.0, 4.0, 4.5, 5.5, 6.0)


def _reference(sc, t_final, breaks=()):
    """The scenario's continuous closed loop, x_dot = f(x, u(t, x)), by SciPy alone, restarted at
    each of the input's breakpoints."""
    model, ctrl = sc.model, sc.omega

    def f(t, x):
        return model.derivative(x, ctrl.compute(t, x))

    x, t0 = np.asarray(sc.x0, dtype=float), 0.0
    for t1 in [b for b in breaks if b < t_final] + [t_final]:
        sol = solve_ivp(f, (t0, t1), x, method="DOP853", rtol=1e-12, atol=1e-12)
        assert sol.success
        x, t0 = sol.y[:, -1], t1
    return x


@pytest.mark.parametrize("name, t_final, breaks", [("luukkonen-pd", 10.0, ()),
                                                   ("luukkonen-feedforward", 8.0, _PLAN_BREAKS),
                                                   ("luukkonen-integrated-pd", 12.0, _PLAN_BREAKS)])
def test_the_papers_continuous_controllers_to_1e_6_of_dop853(name, t_final, breaks):
    sc = qc.papers.scenarios.get(name)
    ref = _reference(sc, t_final, breaks)
    for method in VARIABLE:
        tr = sc.run(method=method, rtol=1e-10, atol=1e-12, dt=0.01, t_final=t_final)
        assert tr.control == "continuous" and tr.status == "success"
        # One smooth ODE, no zero-order-hold restarts: only the stops at the plan's kinks.
        assert tr.stats.reinits == len([b for b in breaks if b < t_final]), method
        err = np.abs(tr.x[-1] - ref).max()
        assert err < 1e-6, (name, method, err)
    if breaks:
        assert tuple(sc.omega.stop_times()) == (0.0,) + breaks


def test_sampling_a_continuous_scenario_is_explicit():
    sc = qc.papers.scenarios.get("luukkonen-pd")
    assert sc.run(method="rk45", t_final=0.2).control == "continuous"
    held = sc.run(method="rk45", t_final=0.2, control_dt=0.01)
    assert held.control == "sampled" and held.stats.input_updates == 20
    assert sc.run(method="rk45", t_final=0.2, dt=0.01, control="sampled").stats.input_updates == 20  # every dt


def test_controller_jacobians_are_the_laws_derivatives():
    p = qc.Params()
    x = np.array(qc.papers.scenarios.get("luukkonen-pd").x0, dtype=float)
    x[9:12] = (0.1, -0.2, 0.05)
    for c in (qc.PdController(p), qc.IntegratedPdController(p, qc.luukkonen_integrated_pd_plan())):
        J = c.jacobian(1.0, x)
        assert J.shape == (4, 12)
        fd = np.empty((4, 12))
        for j in range(12):
            h = 1e-6 * max(1.0, abs(x[j]))
            xp, xm = x.copy(), x.copy()
            xp[j] += h
            xm[j] -= h
            fd[:, j] = (c.compute(1.0, xp) - c.compute(1.0, xm)) / (2 * h)
        assert np.abs(J - fd).max() < 1e-5 * np.abs(J).max()

    class Plain(qc.Controller):
        def compute(self, t, x):
            return np.full(4, 620.0)

    assert Plain().jacobian(0.0, x) is None

    class Super(Plain):
        def jacobian(self, t, x):
            return super().jacobian(t, x)  # the base's: None, not this override again

    assert Super().jacobian(0.0, x) is None


@pytest.mark.skipif(not qc.HAS_CVODE, reason="this build has no SUNDIALS CVODE")
def test_python_controllers_inside_cvode_match_the_cpp_one():
    p = qc.Params()
    model, x0 = qc.NewtonEuler(p), qc.papers.scenarios.get("luukkonen-pd").x0
    pd = qc.PdController(p)
    kw = dict(t_final=3.0, dt=0.01, method="cvode-bdf", rtol=1e-10, atol=1e-12, control="continuous")
    ref = qc.simulate(model, x0, pd, **kw)

    calls = {"jacobian": 0}

    class WithJacobian(qc.Controller):
        def compute(self, t, x):
            return pd.compute(t, x)

        def jacobian(self, t, x):
            calls["jacobian"] += 1
            return pd.jacobian(t, x)

    fn = qc.simulate(model, x0, lambda t, x: pd.compute(t, x), **kw)  # controller differenced
    sub = qc.simulate(model, x0, WithJacobian(), **kw)
    fd = qc.simulate(model, x0, pd, jacobian="fd", **kw)
    for tr in (fn, sub, fd):
        assert tr.ok and np.abs(tr.x[-1] - ref.x[-1]).max() < 1e-8
    assert calls["jacobian"] == sub.stats.jac_evals > 0
    assert fd.stats.rhs_evals_jacobian > 0 and ref.stats.rhs_evals_jacobian == 0


@pytest.mark.parametrize("method", VARIABLE)
def test_what_stops_a_closed_loop_run(method):
    p = qc.Params()
    model, x0 = qc.NewtonEuler(p), qc.papers.scenarios.get("luukkonen-pd").x0
    pd = qc.PdController(p)
    kw = dict(t_final=1.0, dt=0.01, method=method, rtol=1e-8, control="continuous")

    class Boom(Exception):
        pass

    def raises(t, x):
        if t > 0.3:
            raise Boom("controller failed")
        return pd.compute(t, x)

    with pytest.raises(Boom, match="controller failed") as info:  # its own exception, with the samples so far
        qc.simulate(model, x0, raises, **kw)
    tr = info.value.trajectory
    assert tr.status == "input_error" and "controller failed" in tr.message
    assert 0.2 < tr.t[-1] <= 0.3 + 1e-12 and np.all(np.diff(tr.t) > 0) and np.isfinite(tr.x).all()
    assert any("input_error" in n for n in info.value.__notes__)

    def too_fast_after(t, x):
        u = pd.compute(t, x)
        return u if t <= 0.3 else np.full(4, 1e5)  # above omega_max

    with pytest.raises(qc.SimulationError, match="rotor 1") as info:
        qc.simulate(qc.NewtonEuler(qc.Params(omega_max=2000.0)), x0, too_fast_after, **kw)
    tr = info.value.trajectory
    assert tr.status == "infeasible_input" and 0.2 < tr.t[-1] <= 0.3 + 1e-12 and np.isfinite(tr.x).all()

    with pytest.raises(ValueError, match="must be finite"):  # refused where it is converted, as when sampled
        qc.simulate(model, x0, lambda t, x: np.full(4, math.nan), **kw)

    with pytest.raises(ValueError, match=r"shape \(4,\)"):
        qc.simulate(model, x0, lambda t, x: np.zeros(3), **kw)

    class BadJacobian(qc.Controller):
        def compute(self, t, x):
            return pd.compute(t, x)

        def jacobian(self, t, x):
            return np.zeros((3, 12))

    if method.startswith("cvode"):
        with pytest.raises(ValueError, match=r"jacobian\(t, x\) return value must have shape \(4, 12\)"):
            qc.simulate(model, x0, BadJacobian(), **kw)

    sc = qc.papers.scenarios.get("luukkonen-checkpoints")
    with pytest.raises(ValueError, match="memory"):
        qc.simulate(sc.model, sc.x0, sc.omega, t_final=0.1, dt=0.01, method=method, control="continuous")


@pytest.mark.parametrize("method", VARIABLE)
def test_a_continuous_closed_loop_stops_at_the_controllers_stop_times(method):
    p = qc.Params()
    pd = qc.PdController(p)

    class Kinked(qc.Controller):  # a PD whose set point steps up at t = 0.3 s
        def compute(self, t, x):
            z = 0.0 if t < 0.3 else 0.5
            return qc.PdController(p, z_d=z).compute(t, x) if z else pd.compute(t, x)

        def stop_times(self):
            return [0.3]

    x0 = qc.NewtonEuler(p).hover_state()
    tr = qc.simulate(qc.NewtonEuler(p), x0, Kinked(), t_final=1.0, method=method, rtol=1e-8,
                     control="continuous")
    assert tr.stats.reinits == 1 and 0.3 in tr.t  # a step ends exactly there, and one restart
    kinked = Kinked()

    def as_callable(t, x):  # a plain callable declares them the same way
        return kinked.compute(t, x)

    as_callable.stop_times = kinked.stop_times
    tc = qc.simulate(qc.NewtonEuler(p), x0, as_callable, t_final=1.0, method=method, rtol=1e-8,
                     control="continuous")
    assert tc.stats.reinits == 1 and np.array_equal(tc.x, tr.x)
    as_callable.stop_times = lambda: [math.nan]
    with pytest.raises(ValueError, match="finite"):
        qc.simulate(qc.NewtonEuler(p), x0, as_callable, t_final=1.0, method=method, control="continuous")
    plan = qc.papers.scenarios.get("luukkonen-feedforward").omega.plan
    assert tuple(plan.breakpoints) == (0.0,) + _PLAN_BREAKS
    flip = qc.FlipReference(position=(0, 0, 1), t_start=1.0, duration=0.5, thrust=1.0)
    assert flip.breakpoints() == [1.0, 1.5] and qc.Se3Controller(p, flip).stop_times() == [1.0, 1.5]
    assert flip.attitude(1.0) is not None and flip.attitude(1.5) is None  # [t_start, t_end)
    assert pd.stop_times() == []
