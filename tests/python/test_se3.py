"""The geometric SE(3) controller from Python: tracking, the references, du/dx, Python references, errors."""
import numpy as np
import pytest

import quadcopter as qc


def reference_state(model, ref, t=0.0):
    """The NewtonEuler state on the reference at t: position, velocity, the reference's attitude
    (ZYX angles of R_c) and its rates."""
    f = ref.at(t)
    p = model.params
    # R_c of F = m (a + g e3) + A v at yaw psi (control/se3.hpp), built here independently
    F = p.m * (f["acc"] + np.array([0, 0, p.g])) + np.array([p.Ax, p.Ay, p.Az]) * f["vel"]
    b3 = F / np.linalg.norm(F)
    b1d = np.array([np.cos(f["psi"]), np.sin(f["psi"]), 0.0])
    b2 = np.cross(b3, b1d)
    b2 /= np.linalg.norm(b2)
    R = np.column_stack([np.cross(b2, b3), b2, b3])
    phi, theta, psi = np.arctan2(R[2, 1], R[2, 2]), -np.arcsin(R[2, 0]), np.arctan2(R[1, 0], R[0, 0])
    # body rates from finite differences of R_c(t): hat(w) = R^T R_dot
    h = 1e-6

    def Rc(tt):
        ff = ref.at(tt)
        Fv = p.m * (ff["acc"] + np.array([0, 0, p.g])) + np.array([p.Ax, p.Ay, p.Az]) * ff["vel"]
        c3 = Fv / np.linalg.norm(Fv)
        c2 = np.cross(c3, np.array([np.cos(ff["psi"]), np.sin(ff["psi"]), 0.0]))
        c2 /= np.linalg.norm(c2)
        return np.column_stack([np.cross(c2, c3), c2, c3])

    W = R.T @ (Rc(t + h) - Rc(t - h)) / (2 * h)
    w = np.array([W[2, 1], W[0, 2], W[1, 0]])
    return np.concatenate([f["pos"], f["vel"], [phi, theta, psi], w])


def test_figure_eight_from_its_reference_state_stays_on_it():
    p = qc.Params(I_M=0.0)  # the law does not compensate the rotors' gyroscopic torque
    model = qc.NewtonEuler(p)
    ref = qc.LemniscateReference(center=(0, 0, 1), a=1.5, b=1.0, period=4.0, yaw=0.3)
    c = qc.Se3Controller(p, ref)
    x0 = reference_state(model, ref)
    for method, tol, tols in (("rk4", 1e-6, {}), ("rk45", 1e-5, {"rtol": 1e-9, "atol": 1e-11})):
        tr = qc.simulate(model, x0, c, t_final=4.0, dt=1e-3, method=method, control="continuous", **tols)
        assert tr.status == "success"
        pos = np.array([ref.at(t)["pos"] for t in tr.t])
        assert np.max(np.linalg.norm(tr.x[:, :3] - pos, axis=1)) < tol, method


def test_hover_recovery_from_a_large_tilt():
    model = qc.NewtonEuler()
    c = qc.Se3Controller(model.params, qc.HoverReference(position=(1, -1, 2), yaw=0.5))
    x0 = np.array([0, 0, 0, 0.5, 0, -1, 0.8, -0.6, 2.0, 1, -2, 0.5])
    tr = qc.simulate(model, x0, c, t_final=6.0, dt=1e-3, control="continuous")
    assert tr.status == "success"
    np.testing.assert_allclose(tr.x[-1, :3], [1, -1, 2], atol=1e-3)
    np.testing.assert_allclose(tr.x[-1, 6:8], 0.0, atol=1e-4)
    assert abs((tr.x[-1, 8] - 0.5 + np.pi) % (2 * np.pi) - np.pi) < 1e-4


def test_roll_flip_turns_360_degrees_and_comes_back():
    # A roll flip keeps theta near 0, so the Euler model can fly it; about y_B it would stop at theta = 90 deg.
    p = qc.Params()
    model = qc.NewtonEuler(p)
    flip = qc.FlipReference(position=(0, 0, 2), t_start=0.5, duration=0.8, thrust=p.m * p.g, axis=(1, 0, 0))
    c = qc.Se3Controller(p, flip)
    tr = qc.simulate(model, model.hover_state(position=(0, 0, 2)), c, t_final=6.0, dt=1e-3, control="continuous")
    assert tr.status == "success", tr.message
    phi = np.unwrap(tr.x[:, 6])
    assert phi.max() - phi.min() > 2 * np.pi - 0.2  # the full turn
    np.testing.assert_allclose(tr.x[-1, :3], [0, 0, 2], atol=5e-3)  # and back at the set point
    assert abs(np.angle(np.exp(1j * tr.x[-1, 6]))) < 1e-3
    pitch = qc.Se3Controller(p, qc.FlipReference((0, 0, 2), 0.5, 0.8, p.m * p.g))  # about y_B
    with pytest.raises(qc.SimulationError, match="singularity") as err:
        qc.simulate(model, model.hover_state(position=(0, 0, 2)), pitch, t_final=2.0, dt=1e-3, control="continuous")
    assert err.value.trajectory.status == "euler_singularity"


def test_attitude_mode_reports_the_command():
    flip = qc.FlipReference((0, 0, 1), t_start=1.0, duration=0.5, thrust=3.0)
    assert flip.attitude(0.5) is None and flip.attitude(1.6) is None
    a = flip.attitude(1.25)  # half way: 180 deg about y_B, at the peak rate
    np.testing.assert_allclose(a["R_c"], np.diag([-1.0, 1.0, -1.0]), atol=1e-12)
    assert a["thrust"] == 3.0
    np.testing.assert_allclose(a["w_c"], [0, 2 * np.pi * 30 * 0.0625 / 0.5, 0], rtol=1e-12)


def test_jacobian_matches_differences():
    p = qc.Params()
    ref = qc.LemniscateReference((0, 0, 1), 1.0, 1.0, 5.0)
    c = qc.Se3Controller(p, ref)
    f = ref.at(0.8)
    x = np.concatenate([f["pos"], f["vel"], np.zeros(6)]) + 1e-3 * np.linspace(-1, 1, 12)
    J = c.jacobian(0.8, x)
    assert J.shape == (4, 12)
    J_fd = np.column_stack([(c.compute(0.8, x + e) - c.compute(0.8, x - e)) / 2e-6 for e in 1e-6 * np.eye(12)])
    np.testing.assert_allclose(J, J_fd, rtol=1e-5, atol=1e-5 * np.abs(J_fd).max())


class PyHover(qc.FlatReference):
    def __init__(self, pos):
        super().__init__()
        self.pos = np.asarray(pos, float)

    def at(self, t):
        return {"pos": self.pos}


def test_python_reference_flies_like_the_library_one():
    model = qc.NewtonEuler()
    x0 = np.array([0.2, 0, 0.5, 0, 0.1, 0, 0.1, -0.1, 0.2, 0, 0, 0])
    runs = []
    for ref in (qc.HoverReference((0.5, 0.5, 1.0)), PyHover((0.5, 0.5, 1.0))):
        c = qc.Se3Controller(model.params, ref)
        runs.append(qc.simulate(model, x0, c, t_final=1.0, dt=1e-3, control="continuous"))
    np.testing.assert_array_equal(runs[0].x, runs[1].x)


def test_python_reference_kept_alive_by_the_controller():
    c = qc.Se3Controller(qc.Params(), PyHover((0, 0, 1)))  # the only reference to the PyHover
    import gc

    gc.collect()
    np.testing.assert_allclose(c.reference.at(0.0)["pos"], [0, 0, 1])
    assert c.compute(0.0, np.zeros(12)).shape == (4,)


class Broken(qc.FlatReference):
    def at(self, t):
        if t > 0.1:
            raise RuntimeError("planner lost")
        return {"pos": np.zeros(3)}


class BadKeys(qc.FlatReference):
    def at(self, t):
        return {"position": np.zeros(3)}


def test_bad_input():
    p = qc.Params()
    with pytest.raises(ValueError, match="k_R"):
        qc.Se3Gains(k_R=0.0)
    with pytest.raises(ValueError, match="k_x"):
        qc.Se3Gains(k_x=(1.0, np.nan, 1.0))
    with pytest.raises((ValueError, TypeError)):
        qc.Se3Controller(p, None)
    with pytest.raises(ValueError, match="period"):
        qc.LemniscateReference(period=0.0)
    with pytest.raises(ValueError, match="unknown key 'position'"):
        qc.Se3Controller(p, BadKeys()).compute(0.0, np.zeros(12))
    model = qc.NewtonEuler(p)
    with pytest.raises(RuntimeError, match="planner lost"):
        qc.simulate(model, model.hover_state(), qc.Se3Controller(p, Broken()), t_final=0.5, dt=1e-3)
    with pytest.raises(ValueError):
        qc.Se3Controller(p, qc.HoverReference()).law(0.0, np.zeros(11))
    g = qc.Se3Gains(k_x=2.0, k_w=(1.0, 2.0, 3.0))
    np.testing.assert_array_equal(g.k_x, [2.0, 2.0, 2.0])
    np.testing.assert_array_equal(g.k_w, [1.0, 2.0, 3.0])
    assert "Se3Gains(k_x=(2.0, 2.0, 2.0)" in repr(g)


def test_pitch_flip_on_the_quaternion_model():
    p = qc.Params(tau_m=0.005)  # fast motors for the motored model (the attitude loop is at ~23 rad/s)
    flip = qc.FlipReference((0, 0, 2), t_start=0.5, duration=0.8, thrust=p.m * p.g)  # about y_B
    c = qc.Se3Controller(p, flip)
    for model in (qc.NewtonEulerQuaternion(p), qc.NewtonEulerQuaternion(p, motors=True)):  # 13 and 17 states
        tr = qc.simulate(model, model.hover_state(position=(0, 0, 2)), c, t_final=5.0, dt=1e-3, control="continuous")
        assert tr.status == "success"
        q = tr.x[:, 6:10]
        np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
        # x_B's z component, 2 (qx qz - qw qy), sweeps -1 .. 1: the body went over the top
        xz = 2 * (q[:, 1] * q[:, 3] - q[:, 0] * q[:, 2])
        assert xz.min() < -0.99 and xz.max() > 0.99
        np.testing.assert_allclose(tr.x[-1, :3], [0, 0, 2], atol=5e-3)


def test_se3_flies_the_motored_models_on_their_base_state():
    p = qc.Params(tau_m=0.01)
    ref = qc.HoverReference((0.5, 0.0, 1.0))
    c = qc.Se3Controller(p, ref)
    for model in (qc.NewtonEuler(p, motors=True), qc.NewtonEulerQuaternion(p, motors=True)):
        tr = qc.simulate(model, model.hover_state(), c, t_final=6.0, dt=1e-3, control="continuous")
        assert tr.status == "success" and tr.x.shape[1] == model.n_states
        np.testing.assert_allclose(tr.x[-1, :3], [0.5, 0.0, 1.0], atol=2e-3)
        assert tr.state_names[-4:] == ("w1", "w2", "w3", "w4")
    with pytest.raises(ValueError, match="12-state"):
        qc.simulate(qc.NewtonEulerQuaternion(p), qc.NewtonEulerQuaternion(p).hover_state(), qc.PdController(p), t_final=0.1, dt=1e-3)


class SuperCaller(qc.FlatReference):
    def at(self, t):
        return {"pos": np.zeros(3)}

    def attitude(self, t):
        return super().attitude(t)  # the base: position mode, no recursion


def test_super_calls_and_final_library_references():
    c = qc.Se3Controller(qc.Params(), SuperCaller())
    assert c.reference.attitude(0.0) is None
    assert c.compute(0.0, np.zeros(12)).shape == (4,)
    with pytest.raises(TypeError):

        class Sub(qc.HoverReference):  # no trampoline: an override would be ignored, so refused
            pass
