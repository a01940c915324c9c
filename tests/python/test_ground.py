"""The ground (models/ground.hpp) from Python: Cheeseman-Bennett ground effect (hover takes less thrust
near the ground, by the formula), a landing that rests at the static penetration, every integrator on
it, the batch engine on it, and bad input."""
import numpy as np
import pytest

import quadcopter as qc


def ground_params(**kw):
    base = dict(rotor_radius=0.1, ground_stiffness=1e4, ground_damping=50.0, ground_friction=0.5)
    base.update(kw)
    return qc.Params(**base)


@pytest.mark.parametrize("cls", [qc.NewtonEuler, qc.NewtonEulerQuaternion])
def test_hover_in_ground_effect_needs_the_cheeseman_bennett_share_of_thrust(cls):
    R = 0.1
    m = cls(qc.Params(rotor_radius=R))
    for h, gain in ((R, 16 / 15), (2 * R, 64 / 63), (0.5 * R, 4 / 3), (0.2 * R, 4 / 3)):
        x = m.hover_state(position=(0.0, 0.0, h))
        w = m.hover_input() / np.sqrt(gain)
        assert abs(m.derivative(x, w)[5]) < 1e-12, h
    far = m.hover_state(position=(0.0, 0.0, 50.0))
    assert abs(m.derivative(far, m.hover_input())[5]) < 1e-4  # out of ground effect: 1 + 2.5e-7


@pytest.mark.parametrize("method", ["rk4", "rk45", "cvode-bdf"])
def test_a_drone_dropped_with_its_rotors_off_rests_on_the_ground(method):
    p = ground_params(rotor_radius=0.0, ground_z=0.5)
    m = qc.NewtonEulerQuaternion(p)
    kw = {"dt": 1e-4} if method == "rk4" else {"dt": 0.01, "rtol": 1e-8, "atol": 1e-10, "max_step": 1e-3}
    tr = qc.simulate(m, m.hover_state(position=(0.0, 0.0, 1.0)), np.zeros(4), t_final=2.0, method=method, **kw)
    assert tr.status == "success", tr.message
    # It never falls through: at most the undamped spring's v sqrt(m / k) + m g / k (2.2 cm) at the impact.
    v_impact = np.sqrt(2 * p.g * 0.5)
    assert 0.5 - v_impact * np.sqrt(p.m / p.ground_stiffness) - p.m * p.g / p.ground_stiffness < tr.x[:, 2].min() < 0.5
    np.testing.assert_allclose(tr.x[-1, 2], 0.5 - p.m * p.g / p.ground_stiffness, atol=1e-6)
    np.testing.assert_allclose(tr.x[-1, 3:6], 0.0, atol=1e-6)


def test_ground_in_the_batch_engine_matches_the_single_drone():
    p = ground_params()
    m = qc.NewtonEuler(p)
    x0 = m.hover_state(position=(0.0, 0.0, 0.15))
    u = m.hover_input() * 0.8  # 0.64 of the hover thrust: more than ground effect's 4/3 can make up
    single = qc.simulate(m, x0, u, t_final=1.0, dt=1e-3)
    batch = qc.rollout(np.tile(x0, (3, 1)), u, dt=1e-3, steps=1000, params=p)
    assert single.x[:, 2].min() < 0.0  # it reached the ground
    np.testing.assert_allclose(batch.final, np.tile(single.x[-1], (3, 1)), atol=1e-9)


def test_bad_ground_parameters():
    for field in ("rotor_radius", "ground_stiffness", "ground_damping", "ground_friction"):
        with pytest.raises(ValueError, match=field):
            qc.Params(**{field: -1.0})
    with pytest.raises(ValueError, match="ground_z"):
        qc.Params(ground_z=float("nan"))
    with pytest.raises(ValueError, match="ground"):
        qc.EulerLagrange(ground_params())
    with pytest.raises(ValueError, match="ground"):
        qc.TangPhelps(qc.Params(ground_stiffness=1e3))
