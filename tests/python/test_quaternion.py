"""NewtonEulerQuaternion from Python: against NewtonEuler through the conversions and against SciPy's
rotations, a flip through theta = 90 deg, the normalisation policy, bad input, shapes, pickling.
The derivations are in docs/quaternion.md; the C++ side in tests/cpp/test_quaternion*.cpp."""
import csv
import pickle

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import quadcopter as qc

QNAMES = ("x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "p", "q", "r")
W = np.array([630.0, 605.0, 612.0, 640.0])  # thrust, all three torques and a gyroscopic term
X12 = np.array([0.3, -0.2, 1.5, 0.4, -0.7, 0.2, 0.15, -0.25, 0.6, 0.8, -0.5, 1.2])


def quat_distance(a, b):
    """Distance between two quaternions up to sign (q and -q are one attitude)."""
    return min(np.abs(a - b).max(), np.abs(a + b).max())


def test_state_names_and_sizes():
    m = qc.NewtonEulerQuaternion()
    assert qc.NewtonEulerQuaternion.STATE_NAMES == QNAMES == m.STATE_NAMES
    assert m.n_states == 13 and m.n_inputs == 4
    assert qc.NewtonEuler.STATE_NAMES == qc.STATE_NAMES  # the 12-state names stay
    assert qc.LinearModel.STATE_NAMES == qc.STATE_NAMES


def test_conversion_matches_scipy_and_round_trips():
    rng = np.random.default_rng(5)
    for _ in range(200):
        x = rng.uniform(-1, 1, 12)
        x[6:9] = rng.uniform([-3.1, -1.5, -3.1], [3.1, 1.5, 3.1])
        xq = qc.euler_to_quaternion_state(x)
        q = xq[6:10]
        ref = Rotation.from_euler("ZYX", x[8:5:-1]).as_quat()  # (x, y, z, w), intrinsic yaw-pitch-roll
        assert quat_distance(q, np.r_[ref[3], ref[:3]]) < 1e-14
        # R_WB of the quaternion is rotation_WB of the angles.
        R = Rotation.from_quat(np.r_[q[1:], q[0]]).as_matrix()
        np.testing.assert_allclose(R, qc.rotation_WB(x[6:9]), atol=1e-14)
        np.testing.assert_allclose(qc.quaternion_to_euler_state(xq), x, atol=1e-13)
        xm = xq.copy()
        xm[6:10] *= -1  # -q: the same attitude
        np.testing.assert_allclose(qc.quaternion_to_euler_state(xm), x, atol=1e-13)


@pytest.mark.parametrize("theta", [np.pi / 2, -np.pi / 2, np.pi / 2 - 1e-7, -np.pi / 2 + 1e-9])
def test_round_trip_near_gimbal_lock(theta):
    # quaternion -> Euler -> quaternion recovers the attitude even where phi and psi are not unique.
    rng = np.random.default_rng(1)
    for _ in range(50):
        x = np.zeros(12)
        x[6:9] = rng.uniform(-3, 3), theta, rng.uniform(-3, 3)
        xq = qc.euler_to_quaternion_state(x)
        back = qc.euler_to_quaternion_state(qc.quaternion_to_euler_state(xq))
        assert quat_distance(back[6:10], xq[6:10]) < 1e-14


def test_stacked_conversions_and_shapes():
    xs = np.tile(X12, (5, 1))
    xs[:, 8] = np.linspace(-1, 1, 5)
    xq = qc.euler_to_quaternion_state(xs)
    assert xq.shape == (5, 13)
    np.testing.assert_array_equal(xq[2], qc.euler_to_quaternion_state(xs[2]))
    assert qc.quaternion_to_euler_state(xq).shape == (5, 12)
    np.testing.assert_allclose(qc.quaternion_to_euler_state(xq), xs, atol=1e-14)
    assert qc.euler_to_quaternion_state(np.zeros((0, 12))).shape == (0, 13)
    for bad in (np.zeros(13), np.zeros((2, 13)), np.zeros((2, 2, 12)), [1.0]):
        with pytest.raises(ValueError, match=r"shape \(12,\) or \(n, 12\)"):
            qc.euler_to_quaternion_state(bad)
    for bad in (np.zeros(12), np.zeros((3, 12))):
        with pytest.raises(ValueError, match=r"shape \(13,\) or \(n, 13\)"):
            qc.quaternion_to_euler_state(bad)
    with pytest.raises(ValueError, match="finite"):
        qc.euler_to_quaternion_state(np.full((2, 12), np.nan))
    bad = xq.copy()
    bad[3, 6:10] = [1, 1, 0, 0]
    with pytest.raises(ValueError, match=r"x\[3\]: the attitude quaternion .* unit quaternion"):
        qc.quaternion_to_euler_state(bad)


def test_derivative_is_newton_euler_through_the_conversion():
    # d/dt c(x) = dc/dx f_NE(x), dc/dx by central differences (error ~1e-9 here).
    ne, nq = qc.NewtonEuler(), qc.NewtonEulerQuaternion()
    f = ne.derivative(X12, W)
    h = 1e-6
    expected = (qc.euler_to_quaternion_state(X12 + h * f) - qc.euler_to_quaternion_state(X12 - h * f)) / (2 * h)
    got = nq.derivative(qc.euler_to_quaternion_state(X12), W)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-8 * np.abs(expected).max())


@pytest.mark.parametrize("method", ["rk4", "rk45"] + (["cvode-bdf", "cvode-adams"] if qc.HAS_CVODE else []))
def test_trajectories_agree_with_newton_euler(method):
    kw = {} if method == "rk4" else {"rtol": 1e-10, "atol": 1e-12}
    dt = 1e-3 if method == "rk4" else 0.05
    te = qc.simulate(qc.NewtonEuler(), X12, W, t_final=1.5, dt=dt, method=method, **kw)
    tq = qc.simulate(qc.NewtonEulerQuaternion(), qc.euler_to_quaternion_state(X12), W, t_final=1.5, dt=dt,
                     method=method, **kw)
    assert tq.x.shape == (te.x.shape[0], 13) and tq.state_names == QNAMES
    back = qc.quaternion_to_euler_state(tq.x)
    np.testing.assert_allclose(back[:, :6], te.x[:, :6], atol=1e-7)
    np.testing.assert_allclose(back[:, 9:], te.x[:, 9:], atol=1e-7)
    for a, b in zip(te.x[:, 6:9], tq.x[:, 6:10]):
        np.testing.assert_allclose(qc.rotation_WB(a), Rotation.from_quat(np.r_[b[1:], b[0]]).as_matrix(), atol=1e-7)


def test_flip_through_ninety_degrees():
    nq, ne = qc.NewtonEulerQuaternion(), qc.NewtonEuler()
    x0 = nq.hover_state()
    x0[11] = 2 * np.pi  # pitch rate: one full flip in 1 s
    xe = ne.hover_state()
    xe[10] = 2 * np.pi
    with pytest.raises(qc.SimulationError) as err:
        qc.simulate(ne, xe, ne.hover_input(), t_final=1.0, dt=1e-3)
    assert err.value.trajectory.status == "euler_singularity"
    traj = qc.simulate(nq, x0, nq.hover_input(), t_final=1.0, dt=1e-3)
    assert quat_distance(traj.x[-1, 6:10], np.array([1.0, 0, 0, 0])) < 1e-8
    assert traj["qw"].min() < -0.999  # upside down half way
    # An event on a quaternion component, by name: qw falls through 0 at t = 0.5 s (theta = 90 deg).
    ev = qc.Event.crossing("qw", 0.0, direction=-1)
    t = qc.simulate(nq, x0, nq.hover_input(), t_final=1.0, dt=0.01, method="rk45", rtol=1e-10, atol=1e-12,
                    events=[ev])
    assert t.status == "event" and abs(t.events[0].t - 0.5) < 1e-8
    assert t.events[0].x.shape == (13,) and abs(t.events[0].x[8] - 1.0) < 1e-8
    # A name means that state in the model simulated: "p" is index 9 of NewtonEuler, 10 here. A roll
    # torque (rotor 4 faster than 2) spins p up from 0; the event finds p = 0.5 in either model.
    wh = nq.hover_input()[0]
    roll = np.array([wh, wh - 5.0, wh, wh + 5.0])
    for model, x, i in ((nq, nq.hover_state(), 10), (ne, ne.hover_state(), 9)):
        tp = qc.simulate(model, x, roll, t_final=2.0, dt=0.01, method="rk45", rtol=1e-10, atol=1e-12,
                         events=[qc.Event.crossing("p", 0.5, direction=1)])
        assert tp.status == "event" and tp.events[0].name == "p = 0.5"
        assert abs(tp.events[0].x[i] - 0.5) < 1e-9
    with pytest.raises(ValueError, match="'qw', which this model does not have"):
        qc.simulate(ne, ne.hover_state(), ne.hover_input(), t_final=0.1, dt=0.01, method="rk45", events=[ev])
    with pytest.raises(ValueError, match="'theta', which this model does not have"):
        qc.simulate(nq, x0, nq.hover_input(), t_final=0.1, dt=0.01, method="rk45",
                    events=[qc.Event.crossing("theta", 1.0)])


@pytest.mark.parametrize("method", ["euler", "rk4", "rk45"] + (["cvode-bdf", "cvode-adams"] if qc.HAS_CVODE else []))
def test_normalisation_policy_keeps_samples_on_the_sphere(method):
    # A torque-free tumble (g = 0, no drag, no rotor inertia), spun about the unstable middle axis.
    p = qc.Params(g=0.0, Ax=0.0, Ay=0.0, Az=0.0, I_M=0.0, Ixx=4e-3, Iyy=6e-3, Izz=9e-3)
    model = qc.NewtonEulerQuaternion(p)
    x = np.zeros(12)
    x[6:9] = 0.3, -0.4, 0.8
    x[9:12] = 0.2, 6.0, 0.3
    x0 = qc.euler_to_quaternion_state(x)
    kw = {"dt": 1e-3} if method in ("euler", "rk4") else {"dt": 0.0, "rtol": 1e-8}
    traj = qc.simulate(model, x0, np.zeros(4), t_final=20.0, method=method, **kw)
    norms = np.linalg.norm(traj.x[:, 6:10], axis=1)
    assert np.abs(norms - 1).max() <= 4 * np.finfo(float).eps
    if method != "euler":
        I = np.array([p.Ixx, p.Iyy, p.Izz])
        energy = 0.5 * (I * traj.x[:, 10:13] ** 2).sum(axis=1)
        assert np.abs(energy / energy[0] - 1).max() < 1e-5


def test_callables_see_thirteen_states_and_controllers_are_refused():
    nq = qc.NewtonEulerQuaternion()
    seen = []

    def omega(t, x):
        seen.append(x.shape)
        return nq.hover_input()

    qc.simulate(nq, nq.hover_state(), omega, t_final=0.01, dt=1e-3)
    assert set(seen) == {(13,)}
    with pytest.raises(ValueError, match="12-state"):
        qc.simulate(nq, nq.hover_state(), qc.PdController(), t_final=0.01, dt=1e-3)
    # The suggested wrapping works.
    pd = qc.PdController()
    traj = qc.simulate(nq, nq.hover_state((0, 0, 1)), lambda t, x: pd.compute(t, qc.quaternion_to_euler_state(x)),
                       t_final=0.5, dt=1e-3)
    assert traj.ok


def test_bad_input_is_a_value_error():
    nq = qc.NewtonEulerQuaternion()
    x = nq.hover_state()
    for q, what in (([1, 1, 0, 0], "unit quaternion"), ([0, 0, 0, 0], r"norm 0 \(no attitude\)")):
        bad = x.copy()
        bad[6:10] = q
        for call in (lambda: nq.derivative(bad, W), lambda: qc.rk4_step(nq, bad, W, 1e-3),
                     lambda: nq.linearize(bad, W), lambda: qc.simulate(nq, bad, W, t_final=0.1, dt=0.01)):
            with pytest.raises(ValueError, match=what):
                call()
    nan = x.copy()
    nan[3] = np.nan
    with pytest.raises(ValueError, match="finite"):
        nq.derivative(nan, W)
    with pytest.raises(ValueError, match=r"shape \(13,\)"):
        nq.derivative(np.zeros(12), W)
    with pytest.raises(ValueError, match=r"shape \(13,\)"):
        qc.simulate(nq, np.zeros(12), W, t_final=0.1, dt=0.01)
    with pytest.raises(ValueError, match="zero"):
        nq.normalize_state(np.zeros(13))
    scaled = x.copy()
    scaled[6:10] *= 3.0
    assert abs(np.linalg.norm(nq.normalize_state(scaled)[6:10]) - 1) < 1e-15
    ok = x.copy()
    ok[6] = 1 + 0.5 * qc.NewtonEulerQuaternion.NORM_TOLERANCE  # within the stated tolerance
    nq.derivative(ok, W)


def test_linearize_matches_central_differences():
    nq = qc.NewtonEulerQuaternion()
    x = qc.euler_to_quaternion_state(X12)
    A, B = nq.linearize(x, W)
    assert A.shape == (13, 13) and B.shape == (13, 4)
    h = 1e-6
    A_fd = np.column_stack([(nq.derivative(x + h * e, W) - nq.derivative(x - h * e, W)) / (2 * h)
                            for e in np.eye(13)])
    np.testing.assert_allclose(A, A_fd, atol=1e-6 * np.abs(A_fd).max())


def test_pickling_repr_trajectory_columns_and_csv(tmp_path):
    nq = qc.NewtonEulerQuaternion(qc.Params(m=0.5))
    again = pickle.loads(pickle.dumps(nq))
    assert isinstance(again, qc.NewtonEulerQuaternion) and again.params == nq.params
    assert repr(nq).startswith("NewtonEulerQuaternion(")
    traj = qc.simulate(nq, nq.hover_state((0, 0, 1), psi=0.4), nq.hover_input(), t_final=0.1, dt=0.01)
    np.testing.assert_array_equal(traj["qz"], traj.x[:, 9])
    np.testing.assert_allclose(traj.column("qw"), np.cos(0.2))
    with pytest.raises(ValueError, match="unknown state name 'phi'"):
        traj["phi"]
    traj.to_csv(tmp_path / "q.csv")
    with open(tmp_path / "q.csv") as f:
        header = next(csv.reader(f))
    assert header == ["t", *QNAMES, "w1", "w2", "w3", "w4"]
    assert pickle.loads(pickle.dumps(traj)).state_names == QNAMES
    # The 12-state models keep their names and columns.
    t12 = qc.simulate(qc.NewtonEuler(), qc.NewtonEuler().hover_state(), W, t_final=0.01, dt=0.01)
    assert t12.state_names == qc.STATE_NAMES and t12["theta"].shape == (2,)
