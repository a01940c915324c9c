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


# ---- the batch engine (qc.rollout(..., wind=...)): each drone in its own wind ----

def windy_batch(n, seed=0):
    rng = np.random.default_rng(seed)
    x0 = 0.3 * rng.uniform(-1, 1, (n, 12))
    omega = qc.hover_speed(qc.Params()) * (1 + 0.01 * rng.uniform(-1, 1, (n, 4)))
    masses = np.linspace(0.42, 0.52, n)
    return x0, omega, masses


def per_drone_turbulence(n, seed0):
    return [W.Dryden(sigma=(2.0, 1.5, 0.8), scale=(40.0, 20.0, 5.0), airspeed=3.0, seed=seed0 + i, period=16.0,
                     dt=0.005) for i in range(n)]


@pytest.mark.parametrize("quaternion", [False, True])
def test_batch_equals_each_drone_alone_in_its_own_wind(quaternion):
    # Drone i of the batch flies Dryden seed 10 + i; alone, NewtonEuler(params_i, wind=w_i) with the
    # same fixed RK4 steps (dt = 2^-10: simulate's steps are exactly dt) flies the same to rounding.
    n, steps, dt = 7, 300, 1.0 / 1024
    x0, omega, masses = windy_batch(n, seed=4)
    if quaternion:
        x0 = np.array([qc.euler_to_quaternion_state(x) for x in x0])
    winds = per_drone_turbulence(n, 10)
    Model = qc.NewtonEulerQuaternion if quaternion else qc.NewtonEuler
    res = qc.rollout(x0, omega, dt, steps, model=Model, params={"m": masses}, wind=winds, threads=2)
    calm = qc.rollout(x0, omega, dt, steps, model=Model, params={"m": masses}).final
    for i in range(n):
        m = Model(qc.Params(m=masses[i]), wind=winds[i])
        tr = qc.simulate(m, x0[i], omega[i], t_final=steps * dt, dt=dt, method="rk4")
        assert tr.status == "success"
        np.testing.assert_allclose(res.final[i], tr.x[-1], rtol=0, atol=1e-12 * max(1.0, np.abs(tr.x[-1]).max()))
        assert np.abs(res.final[i] - calm[i]).max() > 1e-3  # the wind moved it
    # float32 keeps its dtype and follows the float64 run to float rounding
    res32 = qc.rollout(x0.astype(np.float32), omega.astype(np.float32), dt, steps, model=Model, params={"m": masses},
                       wind=winds)
    assert res32.final.dtype == np.float32
    np.testing.assert_allclose(res32.final, res.final, rtol=0, atol=1e-4)


def test_batch_wind_seeds_sharing_and_clock():
    n, steps, dt = 5, 256, 1.0 / 1024
    x0, omega, _ = windy_batch(n, seed=5)
    winds = per_drone_turbulence(n, 3)
    a = qc.rollout(x0, omega, dt, steps, wind=winds).final
    np.testing.assert_array_equal(qc.rollout(x0, omega, dt, steps, wind=per_drone_turbulence(n, 3)).final, a)
    b = qc.rollout(x0, omega, dt, steps, wind=per_drone_turbulence(n, 4)).final
    assert (np.abs(a - b).max(axis=1) > 1e-4).all()  # every drone: another seed, another flight
    # one wind shared == the same wind given to each; a tuple is a list
    np.testing.assert_array_equal(qc.rollout(x0, omega, dt, steps, wind=winds[2]).final,
                                  qc.rollout(x0, omega, dt, steps, wind=tuple([winds[2]] * n)).final)
    # a run continued from its midpoint with t0 = its time is the whole run, bit for bit
    half = qc.rollout(x0, omega, dt, steps // 2, wind=winds).final
    np.testing.assert_array_equal(qc.rollout(half, omega, dt, steps // 2, wind=winds, t0=steps // 2 * dt).final, a)
    # the sum of winds and the params' constant wind add up as for one drone
    gust = W.Gust((2.0, 0.0, 0.0), start=0.05, rise=0.1)
    p = qc.Params(wind_y=-1.0)
    r = qc.rollout(x0, omega, dt, steps, params=p, wind=[w + gust for w in winds]).final
    tr = qc.simulate(qc.NewtonEuler(p, wind=winds[1] + gust), x0[1], omega[1], t_final=steps * dt, dt=dt,
                     method="rk4")
    np.testing.assert_allclose(r[1], tr.x[-1], rtol=0, atol=1e-11)


def test_batch_flies_a_dryden_fleet_on_one_grid_with_the_bits_of_separate_winds():
    # Dryden.fleet(n): drone i at offset + i period / n, one shared grid. The batch reads it on its
    # lanes; the same offsets given as Drydens with grids of their own (the generic path) fly the same bits.
    n, steps, dt = 9, 300, 1.0 / 1024
    x0, omega, masses = windy_batch(n, seed=6)
    base = W.Dryden(sigma=(2.0, 1.5, 0.8), scale=(40.0, 20.0, 5.0), airspeed=3.0, seed=21, period=16.0, dt=0.005,
                    offset=0.25)
    fleet = base.fleet(n)
    assert [f.offset for f in fleet] == [0.25 + 16.0 * i / n for i in range(n)]
    assert all(f.shares_realisation(base) for f in fleet)
    own = [W.Dryden(sigma=f.sigma, scale=f.scale, airspeed=f.airspeed, seed=f.seed, period=f.period, dt=f.dt,
                    offset=f.offset) for f in fleet]
    assert not own[3].shares_realisation(fleet[3])
    for dtype in (np.float64, np.float32):
        a = qc.rollout(x0.astype(dtype), omega.astype(dtype), dt, steps, params={"m": masses}, wind=fleet, threads=2)
        b = qc.rollout(x0.astype(dtype), omega.astype(dtype), dt, steps, params={"m": masses}, wind=own, threads=1)
        np.testing.assert_array_equal(a.final, b.final)
    # each drone as it flies alone in its wind; the drones' winds differ
    res = qc.rollout(x0, omega, dt, steps, params={"m": masses}, wind=fleet).final
    for i in (0, n - 1):
        tr = qc.simulate(qc.NewtonEuler(qc.Params(m=masses[i]), wind=fleet[i]), x0[i], omega[i], t_final=steps * dt,
                         dt=dt, method="rk4")
        np.testing.assert_allclose(res[i], tr.x[-1], rtol=0, atol=1e-12 * max(1.0, np.abs(tr.x[-1]).max()))
    assert np.abs(fleet[0].velocity(1.0) - fleet[1].velocity(1.0)).max() > 1e-3


def test_batch_wind_bad_input():
    x0, omega, _ = windy_batch(3)
    winds = per_drone_turbulence(3, 0)
    with pytest.raises(ValueError, match="one wind per drone, N = 3, got 2"):
        qc.rollout(x0, omega, 1e-3, 2, wind=winds[:2])
    with pytest.raises(TypeError, match="wind must be a wind object or a list or tuple of N"):
        qc.rollout(x0, omega, 1e-3, 2, wind="gusty")
    with pytest.raises(TypeError, match=r"wind\[1\]"):
        qc.rollout(x0, omega, 1e-3, 2, wind=[winds[0], None, winds[2]])
    with pytest.raises(TypeError, match="list or tuple"):
        qc.rollout(x0, omega, 1e-3, 2, wind=np.array(winds, dtype=object))
    with pytest.raises(ValueError, match="t0"):
        qc.rollout(x0, omega, 1e-3, 2, wind=winds, t0=float("nan"))


def test_winds_and_windy_models_pickle_and_copy():
    # R10 (issue 32): the README says the models pickle for process pools; the windy ones and every
    # wind object did not.
    import copy
    import pickle

    parts = [W.Constant([1.0, -0.5, 0.2]), W.Gust([0.0, 2.0, 0.0], start=0.3, rise=0.2, hold=0.1), turbulence(5)]
    t = np.linspace(0.0, 3.0, 301)
    for w in parts + [parts[0] + parts[1] + parts[2]]:
        for back in (pickle.loads(pickle.dumps(w)), copy.deepcopy(w), copy.copy(w)):
            assert type(back) is type(w)
            assert np.array_equal(back.velocity(t), w.velocity(t))  # a Dryden realisation: the same bits
    s = parts[0] + parts[2]
    assert [type(p) for p in s.parts] == [W.Constant, W.Dryden] and len(pickle.loads(pickle.dumps(s))) == 2
    p = qc.Params(m=0.5, Ax=0.3, Ay=0.3, Az=0.2)
    x13 = generic_qstate()
    w4 = np.array([600.0, 610.0, 620.0, 630.0])
    for model, x in ((qc.NewtonEuler(p, wind=s), x13[[0, 1, 2, 3, 4, 5, 10, 11, 12, 10, 11, 12]] * 0.1),
                     (qc.NewtonEulerQuaternion(p, wind=s), x13),
                     (qc.NewtonEulerQuaternion(p, motors=True, wind=s), np.concatenate([x13, w4]))):
        back = pickle.loads(pickle.dumps(model))
        assert type(back) is type(model) and back.params == model.params
        for tt in (0.0, 1.7):
            assert np.array_equal(back.derivative(tt, x, w4), model.derivative(tt, x, w4))
    with pytest.raises(ValueError, match="bad pickle state of a wind.Gust"):
        W.Gust.__new__(W.Gust).__setstate__((1.0,))
