"""Models flown through a time-varying wind (``Model(params, wind=...)``, models/with_wind.hpp): the
same law as the constant wind of Params at every instant, the exact drift of a level drone, every
integrator, exact Jacobians at the wind of an instant, the SE(3) controller in Dryden turbulence,
reproducibility by seed and bad input."""
import numpy as np
import pytest

import quadcopter as qc

W = qc.wind


def generic_qstate():
    x = np.array([0.3, -0.2, 1.5, 2.4, -1.7, 0.6, 0.9, 0.1, -0.3, 0.2, 0.8, -0.5, 1.2])
    x[6:10] /= np.linalg.norm(x[6:10])
    return x


def turbulence(seed=3):
    return W.Dryden(sigma=(1.5, 1.0, 0.5), scale=(40.0, 20.0, 5.0), airspeed=8.0, seed=seed, period=64.0)


def test_keywords_build_the_windy_classes():
    wind = W.Constant((1.0, 0.0, 0.0))
    assert isinstance(qc.NewtonEuler(qc.Params(), wind=wind), qc.NewtonEulerWithWind)
    assert isinstance(qc.NewtonEulerQuaternion(wind=wind), qc.NewtonEulerQuaternionWithWind)
    m = qc.NewtonEulerQuaternion(qc.Params(tau_m=0.03, omega_max=900.0), motors=True, wind=wind)
    assert isinstance(m, qc.NewtonEulerQuaternionWithMotorsWithWind) and m.n_states == 17
    assert isinstance(m.base, qc.NewtonEulerQuaternionWithMotors)
    assert type(qc.NewtonEuler(qc.Params())) is qc.NewtonEuler
    with pytest.raises(ValueError, match="not available"):
        qc.NewtonEuler(qc.Params(tau_m=0.03), motors=True, wind=wind)
    assert len(qc.NewtonEuler(wind=wind + turbulence()).wind) == 2


def test_the_wind_of_an_instant_is_the_constant_wind_of_params():
    wind = W.Constant((2.0, -1.0, 0.3)) + W.Gust((0.0, 3.0, 0.0), start=1.0, rise=0.5) + turbulence()
    aero = dict(c_Dx=0.5e-2, c_Dy=0.5e-2, c_Dz=1e-2, k_d=1.19e-4, k_z=2.32e-4, k_h=3.39e-3, k_flap=1e-4)
    p = qc.Params(wind_x=0.5, **aero)
    u = np.array([610.0, 620.0, 630.0, 640.0])
    xe = np.array([0.1, -0.2, 0.3, 0.5, -0.4, 0.2, 0.2, -0.1, 0.4, 0.3, -0.2, 0.1])
    for t in (0.0, 1.25, 3.0, 17.3):
        v = wind.velocity(t)
        still = p.replace(wind_x=0.5 + v[0], wind_y=v[1], wind_z=v[2])
        m = qc.NewtonEuler(p, wind=wind)
        np.testing.assert_array_equal(m.wind_at(t), [0.5 + v[0], v[1], v[2]])
        np.testing.assert_array_equal(m.derivative(t, xe, u), qc.NewtonEuler(still).derivative(xe, u))
        mq = qc.NewtonEulerQuaternion(p, wind=wind)
        xq = generic_qstate()
        np.testing.assert_array_equal(mq.derivative(t, xq, u), qc.NewtonEulerQuaternion(still).derivative(xq, u))
        A, B = mq.linearize(xq, u, t=t)
        A0, B0 = qc.NewtonEulerQuaternion(still).linearize(xq, u)
        np.testing.assert_array_equal(A, A0)
        np.testing.assert_array_equal(B, B0)


@pytest.mark.parametrize("method", ["rk4", "rk45", "cvode-bdf", "cvode-adams"])
def test_a_level_drone_drifts_with_the_wind(method):
    # v_x_dot = -(A/m)(v_x - w) exactly (level attitude, thrust m g): v = w (1 - exp(-A t / m)).
    p = qc.Params()
    m = qc.NewtonEuler(p, wind=W.Constant((2.0, -1.0, 0.0)))
    tr = qc.simulate(m, m.hover_state(), m.hover_input(), t_final=3.0, dt=1e-3 if method == "rk4" else 0.1,
                     method=method, rtol=None if method == "rk4" else 1e-10, atol=None if method == "rk4" else 1e-12)
    assert tr.status == "success"
    decay = 1.0 - np.exp(-p.Ax / p.m * 3.0)
    np.testing.assert_allclose(tr.x[-1, 3:6], [2.0 * decay, -decay, 0.0], atol=1e-7)
    np.testing.assert_allclose(tr.x[-1, 0], 2.0 * (3.0 - p.m / p.Ax * decay), atol=1e-6)


def test_rk4_step_reads_the_time():
    m = qc.NewtonEuler(wind=W.Gust((3.0, 0.0, 0.0), start=1.0, rise=0.5))
    x, u = m.hover_state(), m.hover_input()
    np.testing.assert_array_equal(qc.rk4_step(m, x, u, 0.01, t=0.5), qc.rk4_step(m.base, x, u, 0.01))  # before the gust
    assert qc.rk4_step(m, x, u, 0.01, t=1.6)[3] > 1e-3  # after it: pushed along x
    assert qc.euler_step(m, x, u, 0.01, t=1.6)[3] > 1e-3


def test_se3_holds_hover_through_dryden_turbulence_reproducibly():
    p = qc.Params()
    hold = qc.HoverReference(position=(0.0, 0.0, 2.0), yaw=0.0)
    x0 = qc.NewtonEulerQuaternion(p).hover_state(position=(0.0, 0.0, 2.0))

    def fly(seed):
        m = qc.NewtonEulerQuaternion(p, wind=turbulence(seed))
        tr = qc.simulate(m, x0, qc.Se3Controller(p, hold), t_final=10.0, dt=2e-3)
        assert tr.status == "success", tr.message
        return tr

    a, b, c = fly(1), fly(1), fly(2)
    np.testing.assert_array_equal(a.x, b.x)  # the same seed, the same flight
    assert np.abs(a.x - c.x).max() > 1e-3  # another seed, another one
    err = np.linalg.norm(a.x[:, :3] - [0.0, 0.0, 2.0], axis=1)
    assert 1e-3 < err.max() < 0.5  # pushed, and held within half a metre (sigma 1.5 m/s gusts)


def test_bad_input():
    with pytest.raises(TypeError, match="wind"):
        qc.NewtonEuler(wind="strong")
    m = qc.NewtonEuler(wind=W.Constant((1.0, 0.0, 0.0)))
    with pytest.raises(ValueError, match="t"):
        m.derivative(float("nan"), m.hover_state(), m.hover_input())
    with pytest.raises(ValueError, match="shape"):
        m.derivative(0.0, np.zeros(13), m.hover_input())
    with pytest.raises(TypeError):
        m.derivative(m.hover_state(), m.hover_input())  # the time is not optional
