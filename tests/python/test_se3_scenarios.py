"""This engine's own SE(3) scenarios (se3-flip, se3-figure-eight) and Scenario.on_model (the CLI's --model)."""
import numpy as np
import pytest

import quadcopter as qc
from quadcopter.papers.claims import flip_attitude_error, measure, roll_turned, tracking_error


@pytest.fixture(scope="module")
def flip():
    sc = qc.papers.scenarios.get("se3-flip")
    ctrl = sc.make_input()
    return sc, ctrl, qc.simulate(sc.model, sc.x0, ctrl, t_final=sc.t_final, dt=sc.dt, method=sc.method,
                                 control=sc.control)


@pytest.fixture(scope="module")
def figure_eight():
    sc = qc.papers.scenarios.get("se3-figure-eight")
    ctrl = sc.make_input()
    return sc, ctrl, sc.run()


def test_the_scenarios_fly_the_quaternion_model_with_se3(flip, figure_eight):
    for sc, ctrl, tr in (flip, figure_eight):
        assert isinstance(sc.model, qc.NewtonEulerQuaternion) and isinstance(ctrl, qc.Se3Controller)
        assert tr.status == "success" and tr.x.shape == (round(sc.t_final / sc.dt) + 1, 13)
        assert np.all(np.isfinite(tr.x)) and np.all(np.isfinite(tr.u)) and np.all(tr.u >= 0)
        np.testing.assert_allclose(np.linalg.norm(tr.x[:, 6:10], axis=1), 1.0, rtol=0, atol=1e-12)
        assert "not the papers'" in sc.description


def test_flip_turns_a_full_roll_and_returns_to_hover(flip):
    sc, ctrl, tr = flip
    ref = ctrl.reference
    turn = np.degrees(roll_turned(tr))
    t0, t1 = ref.t_start, ref.t_start + ref.duration
    before, during, after = tr.t < t0, (tr.t >= t0) & (tr.t <= t1), tr.t > t1 + 0.5
    assert np.abs(turn[before]).max() < 1e-6  # level hover until the flip starts
    assert turn[during].min() > -1.0 and abs(turn[-1] - 360.0) < 1.0  # one turn, forwards
    # Every quarter of the turn is passed: the body really went over the top (upside down at 180 deg).
    for k in (90, 180, 270, 359):
        assert np.any(turn >= k), k
    z_body_up = 1 - 2 * (tr.x[:, 7] ** 2 + tr.x[:, 8] ** 2)  # R_WB[2, 2] of the quaternion
    assert z_body_up.min() < -0.999
    # Attitude mode follows R_c(t); the drone is back at (0, 0, 2), level, at the end.
    _, err = flip_attitude_error(tr, ref)
    # Attitude mode on [t_start, t_end): right-continuous at both ends, where the solver restarts.
    assert err.size == round(ref.duration / sc.dt) and np.degrees(err.max()) < 10.0
    np.testing.assert_allclose(tr.x[-1, :3], [0, 0, 2], atol=5e-3)
    assert np.abs(tr.x[after, 2] - 2.0).max() < 0.3
    assert abs(abs(tr.x[-1, 6]) - 1.0) < 1e-6


def test_figure_eight_tracking_after_one_period(figure_eight):
    sc, ctrl, tr = figure_eight
    e = tracking_error(tr, ctrl.reference)
    late = tr.t >= qc.papers.claims.SE3_FIGURE_EIGHT_SETTLE
    # Starts on the curve at rest (hover at its centre) while the reference moves at 2.8 m/s: falls behind.
    assert e[0] < 1e-12 and e[~late].max() > 0.3
    assert e[late].max() < 2e-3
    np.testing.assert_allclose(np.ptp(tr.x[late, 0]), 3.0, rtol=0.01)  # x = 1.5 sin(w t)
    np.testing.assert_allclose(np.ptp(tr.x[late, 1]), 1.0, rtol=0.01)  # y = 0.5 sin(2 w t)
    np.testing.assert_allclose(tr.x[:, 2], 1.0, atol=0.2)


@pytest.mark.parametrize("name", ["se3-flip", "se3-figure-eight"])
def test_claims_hold_and_name_their_source(name, flip, figure_eight):
    sc, ctrl, tr = flip if name == "se3-flip" else figure_eight
    rows = measure(name, tr, ctrl)
    assert all(c.source == "own (SE(3): Lee et al. 2010)" for c in rows)
    assert all(c.holds is not False for c in rows), [c for c in rows if c.holds is False]
    assert sum(c.holds is True for c in rows) >= 4
    assert measure(name, tr) == rows  # the reference rebuilt from the scenario when no controller is given
    assert measure("luukkonen-pd", qc.papers.scenarios.get("luukkonen-pd").run(t_final=5.0))[0].source == "Luukkonen 2011"


def test_flip_claims_can_fail(flip):
    # The same measurement on a flight that never flips: the turn and upside-down claims fail.
    sc, ctrl, _ = flip
    hover = qc.simulate(sc.model, sc.x0, qc.Se3Controller(sc.model.params, qc.HoverReference((0, 0, 2))),
                        t_final=sc.t_final, dt=sc.dt, control="continuous")
    rows = {c.claim: c for c in measure("se3-flip", hover, ctrl)}
    assert rows["rolls a full turn about x_B"].holds is False
    assert rows["upside down half way"].holds is False


def test_on_model_converts_the_state_and_keeps_the_motion():
    sc = qc.papers.scenarios.get("luukkonen-open-loop")
    q = sc.on_model("newton-euler-quaternion")
    assert isinstance(q.model, qc.NewtonEulerQuaternion) and q.x0.shape == (13,)
    te, tq = sc.run(dt=1e-3), q.run(dt=1e-3)
    np.testing.assert_allclose(qc.quaternion_to_euler_state(tq.x), te.x, rtol=0, atol=1e-9)
    # Back from the quaternion scenario to the Euler model (a roll flip keeps theta near 0).
    back = qc.papers.scenarios.get("se3-flip").on_model("newton-euler")
    assert isinstance(back.model, qc.NewtonEuler) and back.x0.shape == (12,)
    tr = back.run()
    assert np.ptp(np.unwrap(tr.x[:, 6])) > 2 * np.pi - 0.05
    np.testing.assert_allclose(tr.x[-1, :3], [0, 0, 2], atol=5e-3)
    # With motors: 17 states, rotors starting at the hover speed.
    m = qc.papers.scenarios.get("se3-figure-eight").on_model(motors=True)
    assert isinstance(m.model, qc.NewtonEulerQuaternionWithMotors) and m.x0.shape == (17,)
    np.testing.assert_allclose(m.x0[13:], qc.hover_speed(m.model.params))
    assert m.run(t_final=1.0).status == "success"


def test_on_model_euler_controller_sees_the_quaternion_as_euler_angles():
    sc = qc.papers.scenarios.get("luukkonen-pd")
    q = sc.on_model("newton-euler-quaternion")
    assert isinstance(q.make_input(), qc.papers.scenarios.EulerAngleView)
    te, tq = sc.run(t_final=2.0), q.run(t_final=2.0)
    np.testing.assert_allclose(qc.quaternion_to_euler_state(tq.x), te.x, rtol=0, atol=1e-6)


def test_on_model_refuses_what_it_cannot_move():
    with pytest.raises(ValueError, match="NewtonEulerInWindField.*NewtonEuler or NewtonEulerQuaternion"):
        qc.papers.scenarios.get("luukkonen-checkpoints").on_model("newton-euler-quaternion")
    with pytest.raises(ValueError, match="LinearModel"):
        qc.papers.scenarios.get("tang-phelps-lqr").on_model(motors=True)
    with pytest.raises(ValueError, match="valid models: newton-euler, newton-euler-quaternion"):
        qc.papers.scenarios.get("se3-flip").on_model("tang-phelps")


def test_the_flip_scenario_gives_the_quaternion_trajectory():
    tr = qc.papers.scenarios.get("se3-flip").run(t_final=2.0)
    assert tr.state_names == tuple(qc.NewtonEulerQuaternion.STATE_NAMES) and tr.x.shape[1] == 13
    spec = {s["name"]: s for s in qc._core.SCENARIO_SPECS}
    assert spec["se3-flip"]["states"] == 13 and spec["luukkonen-pd"]["states"] == 12
