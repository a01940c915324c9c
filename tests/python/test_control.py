"""Controllers, allocation, trajectory generation and the papers' closed-loop scenarios (Python side)."""
import re
from pathlib import Path

import numpy as np
import pytest

import quadcopter as qc
from quadcopter.papers.claims import NAMES, Claim, measure

ERRATA = (Path(__file__).resolve().parents[2] / "docs" / "errata.md").read_text()


@pytest.fixture(scope="module")
def params():
    return qc.Params()


def _interp(traj, t, i):
    """State component i at time t, interpolated (independently of the claims module's sampling)."""
    return float(np.interp(t, traj.t, traj.x[:, i]))


def _check_open_loop(traj, _ctrl, rows):
    climb = _interp(traj, 0.5, 2) - traj.x[0, 2]
    assert abs(climb - 0.1) < 0.01, climb  # Luukkonen section 3: "about 0.1 m"
    assert rows["climb in the first 0.5 s"].value == pytest.approx(climb, abs=1e-6)
    roll = np.degrees(_interp(traj, 1.0, 6) - _interp(traj, 0.5, 6))
    assert abs(roll - 25.0) < 2.0, roll  # "about 25 deg"
    assert rows["roll increase during the roll phase (0.5-1.0 s)"].value == pytest.approx(roll, abs=1e-3)


def _check_pd(traj, _ctrl, rows):
    z5, x_end = _interp(traj, 5.0, 2), traj.x[-1, 0]
    assert abs(z5) < 0.1, z5  # Luukkonen section 4: altitude settled after 5 s, from z = 1 m
    assert x_end > 1.0, x_end  # "over 1 m" of x drift before hovering
    assert rows["altitude settled after 5 s (from z = 1 m)"].value == pytest.approx(z5, abs=1e-6)
    assert rows["x drift before hovering"].value == x_end


def _check_feedforward(traj, _ctrl, rows):
    plan = qc.luukkonen_feedforward_plan()
    err = max(np.linalg.norm(x[:3] - plan.at(t)["pos"]) for t, x in zip(traj.t, traj.x))
    assert err < 1e-4, err  # Luukkonen section 5.1: the simulated x equals the planned x
    assert rows["simulated x equals the planned x"].value == err


def _check_tp_uncontrolled(traj, _ctrl, rows):
    moved = np.max(np.abs(traj.x - traj.x[0]))
    assert moved < 1e-9, moved  # erratum TP10: X0 is an equilibrium, nothing moves (the paper: "grows")
    assert rows["position grows without bound"].value == moved


def _check_tp_lqr(traj, _ctrl, rows):
    r6 = np.linalg.norm([_interp(traj, 6.0, i) for i in range(3)])
    assert r6 < 5e-3, r6  # Tang & Phelps section 3.2.2: back over the origin after 6 s, within 5 mm
    assert rows["back over the origin after 6 s"].value == pytest.approx(r6, abs=1e-6)


def _check_checkpoints(traj, ctrl, rows):
    dest = qc.luukkonen_checkpoints()[-1]
    i = int(np.searchsorted(traj.t, ctrl.arrival_time - 1e-9))
    assert ctrl.reached and np.linalg.norm(traj.x[i, :3] - dest) < 0.25  # Fig. 14: reaches the destination


NUMBERS = {"luukkonen-open-loop": _check_open_loop, "luukkonen-pd": _check_pd,
           "luukkonen-feedforward": _check_feedforward, "luukkonen-checkpoints": _check_checkpoints,
           "tang-phelps-uncontrolled": _check_tp_uncontrolled, "tang-phelps-lqr": _check_tp_lqr}


def test_every_scenario_has_claims():
    assert set(NAMES) == set(qc.papers.scenarios.names())
    with pytest.raises(ValueError, match="no claims"):
        measure("nope", None)


@pytest.mark.parametrize("name", qc.papers.scenarios.names())
def test_every_scenario_reproduces_its_paper_claims(name):
    sc = qc.papers.scenarios.get(name)
    ctrl = sc.make_input()
    traj = qc.simulate(sc.model, sc.x0, ctrl, t_final=sc.t_final, dt=sc.dt, method=sc.method,
                       record_every=sc.record_every, control=sc.control)
    rows = measure(name, traj, ctrl)
    assert rows and all(isinstance(c, Claim) for c in rows)
    assert len({c.claim for c in rows}) == len(rows)
    for c in rows:
        if c.informational:
            assert c.value is None and c.erratum is None, c
        elif c.erratum is None:
            assert c.holds is True, c
        else:  # the paper's claim is known not to hold: it must not, and the erratum must exist
            assert c.holds is False, c
            assert re.search(rf"^### .*\b{re.escape(c.erratum)}\b", ERRATA, re.MULTILINE), c.erratum
    assert [c.erratum for c in rows if c.erratum] == (["TP10"] if name == "tang-phelps-uncontrolled" else [])
    if name in NUMBERS:  # the key numbers, from the trajectory itself
        NUMBERS[name](traj, ctrl, {c.claim: c for c in rows})


def test_claim_verdict_strings():
    assert Claim("c", "p", "e", 1.0, True).verdict == "yes"
    assert Claim("c", "p", "e", 1.0, False).verdict == "no"
    assert Claim("c", "p", "e", 1.0, False, why_not="too slow").verdict == "no (too slow)"
    no_tp10 = Claim("c", "p", "e", 0.0, False, why_not="X0 is an equilibrium", erratum="TP10")
    assert no_tp10.verdict == "no (X0 is an equilibrium: erratum TP10)"
    assert Claim("c", "p", "e", 0.0, False, erratum="TP10").verdict == "no (erratum TP10)"
    assert Claim("c", "p", "e", 0.0, True, erratum="TP10").verdict == "yes"
    assert Claim("c", "-", "x = 1 m", None, None).verdict == "-"
    c = Claim("c", "p", "e", np.float64(2.0), np.bool_(True))
    assert c.holds is True and type(c.value) is float
    assert Claim("c", "p", "e", (np.float64(1.0), 2), True).value == (1.0, 2.0)
    with pytest.raises(ValueError, match="both None"):
        Claim("c", "p", "e", None, True)
    with pytest.raises(AttributeError):
        c.holds = False  # frozen


def test_run_in_cpp_is_deprecated_and_gives_the_scenarios_run():
    """The extension no longer compiles C++'s run_scenario; the old name warns and runs the scenario."""
    py_run = qc.papers.scenarios.get("luukkonen-pd").run(t_final=0.5)
    with pytest.warns(DeprecationWarning, match="get\\(name\\).run"):
        old = qc.papers.scenarios.run_in_cpp("luukkonen-pd", t_final=0.5)
    np.testing.assert_array_equal(py_run.x, old.x)
    np.testing.assert_array_equal(py_run.u, old.u)


def _pd_in_python(p):
    """eq. (23) with Table 2 written in Python: the same law as qc.PdController."""
    g = qc.PdGains()

    def law(t, x):
        eta, w = x[6:9], x[9:12]
        eta_dot = qc.body_to_euler_rates(eta) @ w
        T = (p.g + g.kz_d * (0.0 - x[5]) + g.kz_p * (0.0 - x[2])) * p.m / (np.cos(eta[0]) * np.cos(eta[1]))
        tau = np.array([(g.kphi_d * -eta_dot[0] + g.kphi_p * -eta[0]) * p.Ixx,
                        (g.ktheta_d * -eta_dot[1] + g.ktheta_p * -eta[1]) * p.Iyy,
                        (g.kpsi_d * -eta_dot[2] + g.kpsi_p * np.remainder(-eta[2] + np.pi, 2 * np.pi) - g.kpsi_p * np.pi) * p.Izz])
        return qc.allocate(p, T, tau).omega

    return law


def test_python_controller_and_cpp_controller_fly_the_same(params):
    model = qc.NewtonEuler(params)
    x0 = qc.luukkonen_pd_initial_state()
    cpp = qc.simulate(model, x0, qc.PdController(params), t_final=3.0, dt=1e-3, control="continuous")

    class Delegate(qc.Controller):  # a Python subclass (trampoline) calling the C++ law
        def __init__(self):
            super().__init__()
            self.inner = qc.PdController(params)

        def compute(self, t, x):
            return self.inner.compute(t, x)

    sub = qc.simulate(model, x0, Delegate(), t_final=3.0, dt=1e-3, control="continuous")
    np.testing.assert_array_equal(sub.x, cpp.x)  # bit for bit
    law = _pd_in_python(params)
    fn = qc.simulate(model, x0, law, t_final=3.0, dt=1e-3, control="continuous")
    np.testing.assert_allclose(fn.x, cpp.x, rtol=0, atol=1e-10)  # the same law, NumPy's rounding


def test_controller_subclass_errors(params):
    class NoCompute(qc.Controller):
        pass

    with pytest.raises(TypeError, match="compute"):
        qc.simulate(qc.NewtonEuler(params), np.zeros(12), NoCompute(), t_final=0.01, dt=1e-3)

    class BadShape(qc.Controller):
        def compute(self, t, x):
            return np.zeros(3)

    with pytest.raises(ValueError, match=r"shape \(4,\)"):
        qc.simulate(qc.NewtonEuler(params), np.zeros(12), BadShape(), t_final=0.01, dt=1e-3)


def test_continuous_needs_a_stateless_controller_and_no_control_dt(params):
    sc = qc.papers.scenarios.get("luukkonen-checkpoints")
    with pytest.raises(ValueError, match="memory"):
        qc.simulate(sc.model, sc.x0, sc.omega, t_final=0.1, dt=1e-3, control="continuous")
    with pytest.raises(ValueError, match="no control_dt"):
        qc.simulate(qc.NewtonEuler(params), np.zeros(12), qc.PdController(params), t_final=0.1, dt=1e-3,
                    method="rk45", control="continuous", control_dt=0.01)
    with pytest.raises(ValueError, match="sampled, continuous"):
        qc.simulate(qc.NewtonEuler(params), np.zeros(12), qc.PdController(params), t_final=0.1, dt=1e-3,
                    control="zoh-ish")


def test_sampled_converges_to_continuous(params):
    model = qc.NewtonEuler(params)
    x0 = qc.luukkonen_pd_initial_state()
    ref = qc.simulate(model, x0, qc.PdController(params), t_final=2.0, dt=1e-4, control="continuous").x[-1]
    err = [np.linalg.norm(qc.simulate(model, x0, qc.PdController(params), t_final=2.0, dt=h).x[-1] - ref)
           for h in (4e-3, 2e-3, 1e-3)]
    assert err[0] / err[1] == pytest.approx(2.0, rel=0.15) and err[1] / err[2] == pytest.approx(2.0, rel=0.15)


def test_allocation_bounds_and_yaw_first():
    p = qc.Params(omega_max=800.0)
    T = p.m * p.g
    ok = qc.allocate(p, T, [0.02, -0.03, 0.004])
    assert ok.saturated == () and ok.feasible
    w = qc.rotor_wrench(p, ok.omega)
    np.testing.assert_allclose(w[0], T, rtol=1e-13)
    yaw = qc.allocate(p, T, [0.01, 0.01, 0.5])
    assert yaw.saturated == ("yaw",) and 0 < yaw.yaw_scale < 1 and yaw.tilt_scale == 1.0
    rng = np.random.default_rng(5)
    for _ in range(300):
        a = qc.allocate(p, T * (1 + 2 * rng.uniform(-1, 1)), rng.uniform(-0.5, 0.5, 3))
        assert np.all(a.omega >= 0) and np.all(a.omega <= 800.0 * (1 + 1e-12))
    with pytest.raises(ValueError, match="shape"):
        qc.allocate(p, T, [0.0, 0.0])
    with pytest.raises(ValueError, match="finite"):
        qc.allocate(p, float("nan"), [0.0, 0.0, 0.0])


def test_jounce_plan_and_inversion(params):
    ax = qc.JounceAxis(1.0, 0.5, 2.0)
    pos, vel, acc, jerk, snap = ax.at(ax.t_end + 1.0)
    assert abs(vel) < 1e-12 and abs(acc) < 1e-12 and pos == pytest.approx(ax.displacement)
    assert qc.JounceAxis.for_displacement(2.0, 0.5, 1.0).displacement == pytest.approx(2.0)
    with pytest.raises(ValueError, match="b > 0"):
        qc.JounceAxis(1.0, 0.0, 1.0)
    plan = qc.JounceTrajectory.line([0, 0, 0], [1.0, -2.0, 0.5], b=0.5, c=1.0)
    np.testing.assert_allclose(plan.final_position, [1.0, -2.0, 0.5], atol=1e-12)
    phi, theta, T = qc.tilt_thrust(params, [1.0, -0.5, 0.3], 0.4)
    f = T * qc.rotation_WB([phi, theta, 0.4])[:, 2]
    np.testing.assert_allclose(f, params.m * np.array([1.0, -0.5, 0.3 + params.g]), atol=1e-12)
    cmd = qc.FeedforwardController(params, plan).command(1.0, np.zeros(12))
    assert isinstance(cmd, qc.ControllerCommand) and isinstance(cmd.allocation, qc.Allocation)
    assert cmd.eta.shape == cmd.eta_dot.shape == cmd.eta_ddot.shape == cmd.tau_B.shape == (3,)
    assert cmd.allocation.feasible and cmd.allocation.omega.shape == (4,)
    with pytest.raises(AttributeError):
        cmd.thrust = 1.0  # results are read-only


def test_checkpoint_flight_is_seeded_and_reproducible(params):
    def fly(seed):
        model = qc.NewtonEulerInWindField(params, qc.luukkonen_checkpoint_wind(seed))
        ctrl = qc.CheckpointController(params, qc.luukkonen_checkpoints())
        return qc.simulate(model, np.zeros(12), ctrl, t_final=12.0, dt=1e-3, record_every=10), ctrl

    a, ca = fly(qc._core.CHECKPOINT_WIND_SEED)
    b, _ = fly(2011)
    c, _ = fly(99)
    np.testing.assert_array_equal(a.x, b.x)
    assert not np.array_equal(a.x, c.x)
    assert len(ca.legs) >= 2
    w = qc.WindField.random(1, 0.01, 0.01)
    np.testing.assert_array_equal(w.force(0.3, 0.4), qc.WindField.random(1, 0.01, 0.01).force(0.3, 0.4))
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        qc.CheckpointController(params, [[1.0, 2.0]])


def test_tang_phelps_linear_model_matches_linear_response():
    lin = qc.tang_phelps_printed_model()
    A, B, X0 = qc.tang_phelps_printed_linearization()
    ctrl = qc.tang_phelps_lqr_controller(lin)
    tr = qc.simulate(lin, X0, ctrl, t_final=10.0, dt=1e-3, record_every=20, control="continuous")
    t, x, _ = qc.linear_response(A, B, ctrl.K, X0, 10.0, 501)
    np.testing.assert_allclose(tr.x, x, atol=1e-9)
    with pytest.raises(ValueError, match=r"\(12, 12\)"):
        qc.LinearModel(np.eye(3), B, squared_inputs=True)


def test_every_model_type_can_be_simulated(params):
    x0 = qc.luukkonen_pd_initial_state()
    ne = qc.simulate(qc.NewtonEuler(params), x0, qc.PdController(params), t_final=1.0, dt=1e-3)
    # The same flight on the Euler-Lagrange states (angle rates instead of body rates).
    pd = qc.PdController(params)
    el = qc.simulate(qc.EulerLagrange(params), qc.to_euler_lagrange_state(x0),
                     lambda t, x: pd.compute(t, qc.to_newton_euler_state(x)), t_final=1.0, dt=1e-3)
    np.testing.assert_allclose(qc.to_newton_euler_state(el.x[-1]), ne.x[-1], atol=1e-9)
    tp = qc.simulate(qc.TangPhelps(params), np.zeros(12) + np.eye(12)[7] * 0.1, qc.TangPhelps(params).hover_input(),
                     t_final=0.5, dt=1e-3)
    assert tp.ok
    windy = qc.NewtonEulerInWindField(params, qc.WindField.random(3, 0.05, 0.0))
    A, _ = windy.linearize(np.zeros(12), windy.hover_input())
    assert A.shape == (12, 12)
    d = windy.derivative(np.zeros(12), windy.hover_input())
    np.testing.assert_allclose(d[3:5], windy.wind.force(0.0, 0.0) / params.m, rtol=1e-12)
