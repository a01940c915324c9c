"""Property tests (hypothesis): laws that must hold for any valid input, not just the hand-picked ones.

Each test is bounded (max_examples, no deadline: the first call may compile nothing but still warms
caches) so that the whole file runs in a few seconds.
"""
import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import quadcopter as qc

_settings = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
_DEFAULT = qc.Params()


def _around(name, lo=0.25, hi=4.0):
    """A field's default scaled by a log-uniform factor in [lo, hi]: physically sized, never degenerate."""
    base = getattr(_DEFAULT, name)
    return st.floats(np.log(lo), np.log(hi)).map(lambda f: float(base * np.exp(f)))


@st.composite
def params(draw, gravity=True, drag=True):
    kw = {n: draw(_around(n)) for n in ("m", "l", "k", "b", "I_M")}
    # A rigid body's inertias obey the triangle inequality (Params checks it): Ixx/Iyy <= 2.7 and
    # Izz between half and all of Ixx + Iyy keep all three.
    kw["Ixx"], kw["Iyy"] = draw(_around("Ixx", 0.6, 1.6)), draw(_around("Iyy", 0.6, 1.6))
    kw["Izz"] = (kw["Ixx"] + kw["Iyy"]) * draw(st.floats(0.5, 1.0))
    kw["g"] = draw(st.floats(0.0, 30.0)) if gravity else 0.0
    for n in ("Ax", "Ay", "Az"):
        kw[n] = draw(st.floats(0.0, 1.0)) if drag else 0.0
    return qc.Params(**kw)


def _vec(n, lo, hi):
    return st.lists(st.floats(lo, hi), min_size=n, max_size=n).map(np.array)


@st.composite
def smooth_states(draw, max_tilt=0.8):
    """States away from the ZYX singularity (|theta| <= max_tilt), with moderate speeds and rates."""
    x = np.concatenate([draw(_vec(3, -5.0, 5.0)), draw(_vec(3, -3.0, 3.0)),
                        draw(_vec(2, -max_tilt, max_tilt)), draw(_vec(1, -np.pi, np.pi)),
                        draw(_vec(3, -2.0, 2.0))])
    return x


@_settings
@given(params(), _vec(3, -100.0, 100.0), st.floats(-10.0, 10.0))
def test_hover_is_an_equilibrium_for_any_params(p, position, psi):
    model = qc.NewtonEuler(p)
    xdot = model.derivative(model.hover_state(position=position, psi=psi), model.hover_input())
    # Thrust m g is formed as 4 k w^2 with w = sqrt(m g / 4 k): a few roundings of g; torques cancel exactly.
    assert np.abs(xdot[3:6]).max() <= 1e-13 * max(p.g, 1.0)
    assert np.abs(xdot[[0, 1, 2, 6, 7, 8]]).max() == 0.0
    assert np.abs(xdot[9:]).max() <= 1e-13 * max(p.g, 1.0)


@_settings
@given(params(), _vec(4, 0.05, 1.0), st.floats(10.0, 2000.0))
def test_rotor_map_and_its_inverse_are_inverses(p, frac, scale):
    # Rotors at least 5% of the fastest: a stopped rotor is the boundary case below.
    w = frac * scale
    T, tau = qc.rotor_wrench(p, w)
    wrench = np.concatenate([[T], tau])
    np.testing.assert_allclose(qc.mixer_matrix(p) @ w**2, wrench, rtol=1e-12, atol=1e-15 * np.abs(wrench).max())
    # The inverse loses digits where squares cancel: compare squares against the largest one.
    tol = 1e-10 * max((w**2).max(), 1e-300)
    np.testing.assert_allclose(qc.squared_rotor_speeds(p, T, tau), w**2, rtol=0, atol=tol)
    back = qc.rotor_speeds(p, T, tau)
    np.testing.assert_allclose(back**2, w**2, rtol=0, atol=tol)
    # And forward from the inverse: the wrench is reproduced.
    T2, tau2 = qc.rotor_wrench(p, back)
    np.testing.assert_allclose(np.concatenate([[T2], tau2]), wrench, rtol=0, atol=1e-10 * np.abs(wrench).max())


def test_rotor_speeds_round_trip_with_a_stopped_rotor():
    p = qc.Params()
    T, tau = qc.rotor_wrench(p, [0.0, 0.0, 0.0, 10.0])
    np.testing.assert_allclose(qc.rotor_speeds(p, T, tau), [0.0, 0.0, 0.0, 10.0], atol=1e-6)


@_settings
@given(_vec(3, -1e3, 1e3))
def test_rotation_is_orthonormal_with_det_one_for_any_angles(eta):
    R = qc.rotation_WB(eta)
    np.testing.assert_allclose(R.T @ R, np.eye(3), rtol=0, atol=1e-14)
    assert abs(np.linalg.det(R) - 1.0) <= 1e-14


def _rk4(model, x, w, t, n):
    for _ in range(n):
        x = qc.rk4_step(model, x, w, t / n)
    return x


@settings(max_examples=25, deadline=None)
@given(params(), smooth_states(max_tilt=0.6), _vec(3, -4.0, 4.0), st.floats(0.5, 2.0))
def test_rk4_converges_at_order_four(p, x0, alpha, thrust_g):
    # Inputs from a bounded wrench (angular acceleration |alpha| <= 4 rad/s^2 whatever the arm and
    # inertias) and a short flight: the attitude stays well inside (-90, 90) deg, where the solution
    # is smooth and h = t/8 .. t/32 is in the asymptotic range.
    model = qc.NewtonEuler(p)
    T, tau = p.m * 9.81 * thrust_g, np.array([p.Ixx, p.Iyy, p.Izz]) * alpha * [1, 1, 0.25]
    # A small rotor-drag constant b with a large lift constant k cannot make every yaw torque of this
    # range: only realisable wrenches (every squared speed >= 0) are a test of the integrator.
    assume(qc.squared_rotor_speeds(p, T, tau).min() >= 0.0)
    w = qc.rotor_speeds(p, T, tau)
    t = 0.2
    x8, x16, x32 = (_rk4(model, x0, w, t, n) for n in (8, 16, 32))
    e1, e2 = np.linalg.norm(x8 - x16), np.linalg.norm(x16 - x32)
    if e1 < 1e-9:  # a nearly linear flight (no rates, no drag): nothing to measure above round-off
        return
    assert 12.0 < e1 / e2 < 20.0, (e1, e2)


@settings(max_examples=15, deadline=None)
@given(st.data(), st.integers(1, 9), st.integers(1, 60))
def test_rollout_equals_simulate_per_drone(data, n, steps):
    ps = [data.draw(params()) for _ in range(n)]
    x0 = np.array([data.draw(smooth_states(max_tilt=0.5)) for _ in range(n)])
    w = np.array([qc.hover_speed(p) * data.draw(_vec(4, 0.9, 1.1)) + 1.0 for p in ps])
    dt = 1e-3
    res = qc.rollout(x0, w, dt, steps, params=ps, method="rk4")
    for i in range(n):
        single = qc.simulate(qc.NewtonEuler(ps[i]), x0[i], w[i], t_final=steps * dt, dt=dt, method="rk4")
        assert single.steps == steps
        # The lanes' sin/cos differ from libm's by under 1 ULP: equal up to that, not bit for bit.
        np.testing.assert_allclose(res.final[i], single.x[-1], rtol=1e-10, atol=1e-10)


@settings(max_examples=20, deadline=None)
@given(params(gravity=False, drag=False), _vec(3, -0.4, 0.4), _vec(3, -1.0, 1.0))
def test_torque_free_body_conserves_angular_momentum_and_energy(p, eta, rates):
    # Rotors stopped (no thrust, torque or gyroscopic term), no gravity, no drag: Euler's equations.
    x0 = np.concatenate([np.zeros(6), eta, rates])
    traj = qc.simulate(qc.NewtonEuler(p), x0, np.zeros(4), t_final=0.2, dt=0.01, method="rk45",
                       rtol=1e-12, atol=1e-14)
    inertia = np.diag([p.Ixx, p.Iyy, p.Izz])

    def momentum(x):
        return qc.rotation_WB(x[6:9]) @ inertia @ x[9:12]

    L0, E0 = momentum(x0), 0.5 * rates @ inertia @ rates
    scale_L = np.linalg.norm(L0) + 1e-300
    for x in traj.x:
        assert np.linalg.norm(momentum(x) - L0) <= 1e-9 * scale_L
        assert abs(0.5 * x[9:12] @ inertia @ x[9:12] - E0) <= 1e-9 * E0 + 1e-300
        np.testing.assert_allclose(x[3:6], 0.0, atol=0)  # nothing moves the centre of mass
