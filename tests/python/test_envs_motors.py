"""quadcopter.envs with first-order motors (motors=True): the physics is the motored quaternion model of
the batch engine (an identified vehicle's lag and command map, quadcopter.sysid), the action is the
motors' command, the state gains the rotor speeds, domain randomisation spreads the lag."""
import numpy as np
import pytest

import quadcopter as qc
import quadcopter.envs as qe
from quadcopter.envs.policies import LqrPolicy

gym = pytest.importorskip("gymnasium")

COL = {f: j for j, f in enumerate(qc.Params.FIELDS)}
# A command map w_cmd = 100 + 800 u [rad/s] and a 30 ms lag on the default drone (hover near u = 0.65).
MAPPED = qc.Params(motor_offset=100.0, motor_gain=800.0, tau_m=0.03)


@pytest.mark.parametrize("dtype", ["float64", "float32"])
@pytest.mark.parametrize("action,params", [("rotor_speeds", MAPPED), ("rotor_speeds", qc.Params(tau_m=0.03)),
                                           ("ctbr", MAPPED)], ids=["normalised", "speeds", "ctbr"])
def test_motored_env_step_flies_exactly_the_batch_engines_motored_model(dtype, action, params):
    n = 9
    envs = qe.QuadcopterVectorEnv(n, physics_dtype=dtype, action=action, params=params, motors=True,
                                  randomization=qe.Randomization(mass=0.2, inertia=0.1, lag=0.3))
    envs.reset(seed=11)
    core = envs._core
    x0, p = envs.states, core.params.copy()
    assert x0.shape == (n, 17) and x0.dtype == np.dtype(dtype)
    for i in range(n):  # each env starts with its rotors at its own drone's hover speeds
        hover = np.asarray(qc.NewtonEulerQuaternion(core.drone_params(i)).hover_input())
        np.testing.assert_allclose(x0[i, 13:], hover, rtol=1e-6)
    a = np.random.default_rng(4).uniform(-1, 1, (n, 4)).astype(np.float32)
    envs.step(a)
    a = a.astype(np.float64)
    kw = dict(dt=1.0 / core.config.physics_hz, steps=core.config.physics_per_action, params=p,
              model=qc.NewtonEulerQuaternionWithMotors)
    if action == "rotor_speeds":
        scale = 1.0 if params.motor_gain > 0 else p[:, [COL["omega_max"]]]  # normalised command or speed
        res = qc.rollout(x0, (0.5 * (a + 1.0) * scale).astype(dtype), **kw)
    else:
        k, w_max = p[:, COL["k"]], p[:, COL["omega_max"]]
        cmd = np.column_stack([0.5 * (a[:, 0] + 1.0) * 4.0 * k * w_max * w_max, a[:, 1:] * core.config.max_rates])
        res = qc.rollout(x0, ctbr=cmd.astype(dtype), **kw)
    np.testing.assert_array_equal(envs.states, res.final)
    # the lag: one action (10 ms) moves the rotors only part of the way to their command
    if action == "rotor_speeds" and params.motor_gain > 0:
        target = params.motor_offset + params.motor_gain * 0.5 * (a + 1.0)
        moved = (envs.states[:, 13:] - x0[:, 13:]) / (target - x0[:, 13:])
        assert ((moved > 0.1) & (moved < 0.4)).all()  # 1 - exp(-10 ms / tau), tau = 30 ms +- 30 %


def test_lqr_policy_hovers_the_motored_vehicle_through_its_command_map():
    env = qe.QuadcopterEnv(motors=True, params=MAPPED)
    policy = LqrPolicy(env)
    obs, _ = env.reset(seed=1)
    errors = []
    for _ in range(500):
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        errors.append(info["position_error"])
        if terminated or truncated:
            break
    assert truncated and not terminated
    assert np.mean(errors[-100:]) < 0.01  # [m]: measured 2 mm
    # with speeds for commands, the same policy scales its action by omega_max instead
    env2 = qe.QuadcopterEnv(motors=True, params=qc.Params(tau_m=0.03))
    obs, _ = env2.reset(seed=1)
    policy2 = LqrPolicy(env2)
    for _ in range(300):
        obs, _, terminated, truncated, info = env2.step(policy2(obs))
        assert not terminated
    assert info["position_error"] < 0.02


def test_lag_randomisation_draws_within_its_spread_and_keeps_the_other_draws():
    rnd = qe.Randomization(mass=0.2, lag=0.4)
    envs = qe.QuadcopterVectorEnv(64, motors=True, params=MAPPED, randomization=rnd)
    envs.reset(seed=5)
    tau = envs._core.params[:, COL["tau_m"]]
    assert (np.abs(tau / MAPPED.tau_m - 1) <= 0.4).all() and tau.std() > 0.05 * MAPPED.tau_m
    # the mass and the start state are drawn as without motors (the lag's uniform comes last)
    plain = qe.QuadcopterVectorEnv(64, params=MAPPED, randomization=qe.Randomization(mass=0.2))
    plain.reset(seed=5)
    np.testing.assert_array_equal(envs._core.params[:, COL["m"]], plain._core.params[:, COL["m"]])
    np.testing.assert_array_equal(envs.states[:, :13], plain.states)


def test_motored_env_bad_settings():
    with pytest.raises(ValueError, match="randomization.lag .* needs motors=True"):
        qe.QuadcopterEnv(randomization=qe.Randomization(lag=0.1))
    with pytest.raises(ValueError, match=r"Randomization.lag = 1.5 must be in \[0, 1\)"):
        qe.Randomization(lag=1.5)
    with pytest.raises(TypeError, match="motors must be True or False"):
        qe.QuadcopterEnv(motors="yes")
    env = qe.QuadcopterVectorEnv(2, motors=True, params=MAPPED)
    env.reset(seed=0)
    core = env._core
    mixed = np.repeat(core.params, 2, axis=0)
    mixed[1, COL["motor_gain"]] = 0.0
    with pytest.raises(ValueError, match="params: drone 1: every drone's motors must take one kind of command"):
        core._stepper.step(core.x, mixed, core.steps, core.center, core.amp, core.freq, core.phase, np.zeros((2, 4)))
    with pytest.raises(ValueError, match=r"x must be a C-contiguous float64 array of shape \(\*, 17\)"):
        core._stepper.step(core.x[:, :13].copy(), core.params, core.steps, core.center, core.amp, core.freq,
                           core.phase, np.zeros((2, 4)))


def test_motored_vector_env_gives_the_same_bits_at_every_isa_level():
    previous = qc.batch_isa()
    results = {}
    try:
        for level in qc.batch_isa_levels():
            qc.set_batch_isa(level)
            envs = qe.QuadcopterVectorEnv(13, motors=True, params=MAPPED, action="ctbr", reference="random")
            envs.reset(seed=3)
            envs.action_space.seed(1)
            results[level] = np.stack([envs.step(envs.action_space.sample())[0] for _ in range(20)])
    finally:
        qc.set_batch_isa(previous)
    for level, obs in results.items():
        np.testing.assert_array_equal(obs, results["baseline"], err_msg=level)
