"""Rotor layouts, the full inertia tensor, wind and aerodynamics from Python, and the comparison
with RotorPy's own multirotor model (rotorpy 3.0, ``Multirotor._s_dot_fn``), run side by side.

RotorPy's state is ``[x(3), v(3), q = (qx, qy, qz, qw), w(3), wind(3), rotor speeds(4)]``; ours (the
quaternion model with motors) is ``[x(3), v(3), qw, qx, qy, qz, w(3), w1..w4]`` with the wind in
Params. RotorPy's ``rotor_directions`` is the direction of each rotor's drag torque on the body,
the opposite of our spin (the rotor's angular velocity about +z_B). RotorPy has neither the
papers' linear drag nor the rotors' gyroscopic term: both are switched off here.
"""
import pickle

import numpy as np
import pytest

import quadcopter as qc

rotorpy = pytest.importorskip("rotorpy", reason="rotorpy is not installed (pip install -r requirements-dev.txt)")
from rotorpy.vehicles.multirotor import Multirotor  # noqa: E402


def vehicles():
    from rotorpy.vehicles.crazyflie_params import quad_params as crazyflie
    from rotorpy.vehicles.hummingbird_params import quad_params as hummingbird
    # RotorPy's crazyflie has Izz = 2.89e-5 > Ixx + Iyy = 2.86e-5, which no rigid body has (errata
    # RP2; Params refuses it): both sides fly it with Izz = Ixx + Iyy, a planar body, the bound.
    crazyflie = dict(crazyflie, Izz=crazyflie["Ixx"] + crazyflie["Iyy"])
    return {"crazyflie": crazyflie, "hummingbird": dict(hummingbird)}


def test_rotorpys_crazyflie_inertia_is_not_a_rigid_bodys():
    from rotorpy.vehicles.crazyflie_params import quad_params as crazyflie
    with pytest.raises(ValueError, match="triangle inequality"):
        our_params(crazyflie)


def our_params(qp, wind=(0.0, 0.0, 0.0)):
    """RotorPy's vehicle dictionary as our Params (RotorPy's rotor numbering kept)."""
    pos = np.array([qp["rotor_pos"][k] for k in ("r1", "r2", "r3", "r4")])
    return qc.Params(
        m=qp["mass"], g=9.81, k=qp["k_eta"], b=qp["k_m"], I_M=0.0, Ax=0.0, Ay=0.0, Az=0.0,
        inertia=[[qp["Ixx"], qp["Ixy"], qp["Ixz"]], [qp["Ixy"], qp["Iyy"], qp["Iyz"]],
                 [qp["Ixz"], qp["Iyz"], qp["Izz"]]],
        l=float(np.max(np.hypot(pos[:, 0], pos[:, 1]))), rotor_positions=pos,
        rotor_spins=-np.asarray(qp["rotor_directions"], dtype=float),
        c_D=[qp["c_Dx"], qp["c_Dy"], qp["c_Dz"]], k_d=qp["k_d"], k_z=qp["k_z"], k_h=qp["k_h"],
        k_flap=qp["k_flap"], tau_m=qp["tau_m"], omega_min=qp["rotor_speed_min"],
        omega_max=qp["rotor_speed_max"], wind=wind)


def to_rotorpy(x17, wind):
    q = x17[6:10]
    return np.concatenate([x17[0:6], q[[1, 2, 3, 0]], x17[10:13], wind, x17[13:17]])


def from_rotorpy_derivative(sdot):
    """RotorPy's s_dot in our order (the wind's derivative, always 0 there, dropped)."""
    return np.concatenate([sdot[0:6], sdot[[9, 6, 7, 8]], sdot[10:13], sdot[16:20]])


def random_states(rng, n, wmax):
    out = []
    for _ in range(n):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        out.append(np.concatenate([rng.uniform(-2, 2, 3), rng.uniform(-4, 4, 3), q, rng.uniform(-3, 3, 3),
                                   rng.uniform(0.2, 0.9, 4) * wmax]))
    return out


@pytest.mark.parametrize("name", ["crazyflie", "hummingbird"])
def test_derivative_equals_rotorpy_on_random_states(name):
    qp = dict(vehicles()[name])
    qp["k_flap"] = 1e-4 * qp["mass"] / 0.5  # both vehicles ship k_flap = 0: switch the term on
    qp["k_h"] = qp["k_h"] or 1e-2 * qp["mass"] / 0.5
    rng = np.random.default_rng(7)
    wind = np.array([1.5, -0.8, 0.3])
    ours = qc.NewtonEulerQuaternion(our_params(qp, wind), motors=True)
    theirs = Multirotor(qp, aero=True, enable_ground=False)
    worst = 0.0
    for x in random_states(rng, 50, qp["rotor_speed_max"]):
        cmd = rng.uniform(0.1, 1.0, 4) * qp["rotor_speed_max"]
        a = ours.derivative(x, cmd)
        b = from_rotorpy_derivative(theirs._s_dot_fn(0.0, to_rotorpy(x, wind), cmd))
        worst = max(worst, np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-3 * np.max(np.abs(b)))))
    assert worst < 1e-9, f"largest relative difference {worst:.3g}"


def test_trajectory_matches_rotorpys_own_integration():
    qp = dict(vehicles()["hummingbird"])
    wind = np.array([2.0, 0.0, -0.5])
    ours = qc.NewtonEulerQuaternion(our_params(qp, wind), motors=True)
    theirs = Multirotor(qp, aero=True, enable_ground=False,
                        integrator_kwargs={"method": "DOP853", "rtol": 1e-11, "atol": 1e-11})
    x0 = np.concatenate([[0, 0, 1], [0.5, -0.2, 0], [1, 0, 0, 0], [0.2, -0.1, 0.3], [0, 0, 0, 0]])
    whover = np.sqrt(qp["mass"] * 9.81 / (4 * qp["k_eta"]))
    x0[13:] = whover
    cmd = whover * np.array([1.02, 0.99, 1.01, 0.98])
    state = {"x": x0[0:3], "v": x0[3:6], "q": x0[[7, 8, 9, 6]], "w": x0[10:13], "wind": wind,
             "rotor_speeds": x0[13:17].copy()}
    dt, steps = 0.01, 100
    for _ in range(steps):
        state = theirs.step(state, {"cmd_motor_speeds": cmd}, dt)
    tr = qc.simulate(ours, x0, cmd, t_final=dt * steps, method="rk45", rtol=1e-11, atol=1e-11)
    xf = tr.x[-1]
    theirs_x = np.concatenate([state["x"], state["v"], state["q"][[3, 0, 1, 2]], state["w"], state["rotor_speeds"]])
    assert np.linalg.norm(xf[0:3] - theirs_x[0:3]) < 1e-9  # position [m] after 1 s (measured 3e-12)
    assert np.max(np.abs(xf - theirs_x)) < 1e-8
    assert np.linalg.norm(xf[3:6] - x0[3:6]) > 0.1  # the run did go somewhere


def test_params_groups_layouts_and_bad_layouts():
    p = qc.Params(layout="x", l=0.2)
    assert p.l == 0.2
    assert p.rotor_positions.shape == (4, 3)
    np.testing.assert_allclose(p.rotor_positions[0], [0.2 / np.sqrt(2), -0.2 / np.sqrt(2), 0], atol=1e-15)
    np.testing.assert_array_equal(p.rotor_spins, qc.ROTOR_SPIN)
    assert qc.Params.LAYOUTS == ("+", "x")
    q = p.replace(layout="+")
    assert q == qc.Params(l=0.2)
    # rotor_positions in metres are stored in arm lengths: l scales a layout.
    r = qc.Params(rotor_positions=[[0.1, 0, 0], [0, -0.1, 0], [-0.1, 0, 0], [0, 0.1, 0]], l=0.1)
    assert r.r1x == 1.0 and r.l == 0.1
    np.testing.assert_allclose(r.replace(l=0.3).rotor_positions[2], [-0.3, 0, 0])
    with pytest.raises(ValueError, match="cannot produce independent thrust"):
        qc.Params(rotor_spins=[1, 1, 1, 1])
    with pytest.raises(ValueError, match="cannot produce independent thrust"):
        qc.Params(rotor_positions=[[0.1, 0, 0], [0.05, 0, 0], [-0.1, 0, 0], [-0.05, 0, 0]])
    with pytest.raises(ValueError, match="s2"):
        qc.Params(s2=0.0)
    with pytest.raises(ValueError, match="presets"):
        qc.Params(layout="h")
    with pytest.raises(ValueError, match="rotor_positions"):
        qc.Params(rotor_positions=np.zeros((3, 3)))
    with pytest.raises(TypeError, match="unknown keyword colour"):
        qc.Params(colour="red")
    # A group and a field (or group) it sets, given together, are ambiguous.
    with pytest.raises(TypeError, match="inertia and Ixy set the same fields"):
        qc.Params(inertia=np.diag([5e-3, 5e-3, 9e-3]), Ixy=1e-4)
    with pytest.raises(TypeError, match="layout and rotor_spins set the same fields"):
        qc.Params(layout="x", rotor_spins=[1, -1, 1, -1])
    with pytest.raises(TypeError, match="wind and wind_z"):
        qc.Params().replace(wind=[1, 0, 0], wind_z=1.0)
    # Inertia tensor and the vector groups round-trip; pickling keeps every field.
    I = [[5e-3, 1e-4, -2e-4], [1e-4, 5e-3, 3e-4], [-2e-4, 3e-4, 9e-3]]
    s = qc.Params(inertia=I, c_D=[0.1, 0.2, 0.3], wind=[1, 2, 3])
    np.testing.assert_array_equal(s.inertia, I)
    np.testing.assert_array_equal(s.c_D, [0.1, 0.2, 0.3])
    np.testing.assert_array_equal(s.wind, [1, 2, 3])
    assert pickle.loads(pickle.dumps(s)) == s
    assert qc.NewtonEuler(s).params.Ixy == 1e-4
    with pytest.raises(ValueError, match="symmetric"):
        qc.Params(inertia=[[5e-3, 1e-4, 0], [0, 5e-3, 0], [0, 0, 9e-3]])
    with pytest.raises(ValueError, match="principal moments"):
        qc.Params(Ixy=6e-3)


def test_papers_models_refuse_what_they_lack_and_the_batch_engine_flies_aero():
    p = qc.Params(k_h=1e-3, c_D=[0.01, 0.01, 0.02], wind=[1.0, 0, 0])
    with pytest.raises(ValueError, match="aerodynamics"):
        qc.EulerLagrange(p)
    with pytest.raises(ValueError, match="rotor layout"):
        qc.TangPhelps(qc.Params(layout="x"))
    m = qc.NewtonEuler(p)
    x0 = m.hover_state()
    w = m.hover_input()
    tr = qc.simulate(m, x0, w, t_final=0.2, dt=1e-3, method="rk4")
    batch = qc.rollout(np.tile(x0, (3, 1)), np.tile(w, (3, 1)), dt=1e-3, steps=200, params=[p, qc.Params(), p])
    np.testing.assert_allclose(batch.final[0], tr.x[-1], rtol=0, atol=1e-12)
    np.testing.assert_allclose(batch.final[2], tr.x[-1], rtol=0, atol=1e-12)
    assert tr.x[-1][3] > 0.01  # the wind pushes it downwind
    assert abs(batch.final[1][3]) < 1e-12  # the drone without wind stays
