"""quadcopter.rollout of the motored quaternion model (model=NewtonEulerQuaternionWithMotors, x0 (N, 17)):
the identified vehicle of quadcopter.sysid in the batch engine. Its input is the motors' command:
normalised commands in [0, 1] with a command map (motor_gain > 0), commanded speeds without; the
batch equals simulate() of the same model, every ISA level the baseline's bits, any thread count."""
import numpy as np
import pytest

import quadcopter as qc

MOTORED = qc.NewtonEulerQuaternionWithMotors
# A Crazyflie-like command map: w_cmd = 300 + 2200 u [rad/s], lag 40 ms, speeds in [0, 2600].
MAPPED = qc.Params(motor_offset=300.0, motor_gain=2200.0, tau_m=0.04, omega_max=2600.0)


def fleet(n, p=MAPPED, seed=0, spread=0.2):
    """x0 (n, 17) near hover with rotors at their hover speeds, per-drone Params varied around p
    (mass, lag, gain) and a command near each drone's hover input."""
    rng = np.random.default_rng(seed)
    params = [p.replace(m=p.m * (1 + 0.1 * rng.uniform(-1, 1)), tau_m=p.tau_m * (1 + 0.3 * rng.uniform(-1, 1)),
                        motor_gain=p.motor_gain * (1 + 0.1 * rng.uniform(-1, 1)) if p.motor_gain > 0 else 0.0)
              for _ in range(n)]
    models = [qc.NewtonEulerQuaternion(q, motors=True) for q in params]
    x0 = np.array([m.hover_state() for m in models])
    euler = spread * rng.uniform(-1, 1, (n, 12))
    x0[:, :13] = qc.euler_to_quaternion_state(euler)
    u = np.array([m.hover_input() for m in models])
    u = u * (1 + 0.02 * rng.uniform(-1, 1, (n, 4)))
    return x0, u, params, models


def rel(a, b):
    return np.max(np.abs(np.asarray(a, np.float64) - b)) / max(1.0, np.max(np.abs(b)))


@pytest.mark.parametrize("mapped", [True, False], ids=["normalised", "speeds"])
@pytest.mark.parametrize("method", ["rk4", "euler"])
def test_motored_batch_equals_simulate(method, mapped):
    # dt = 2^-10: simulate's step times are exactly k dt (test_batch.py's quaternion case).
    dt, steps, n = 1.0 / 1024, 200, 9
    x0, u, params, models = fleet(n, MAPPED if mapped else MAPPED.replace(motor_gain=0.0, motor_offset=0.0))
    res = qc.rollout(x0, u, dt, steps, model=MOTORED, params=params, method=method, threads=2)
    assert res.ok and res.final.shape == (n, 17) and res.final.dtype == np.float64
    for i in range(n):
        tr = qc.simulate(models[i], x0[i], u[i], t_final=steps * dt, dt=dt, method=method)
        assert tr.ok and len(tr.t) == steps + 1
        assert rel(res.final[i], tr.x[-1]) <= 1e-14
    # the motors moved towards the commanded speeds w_cmd = a + b u (not u itself)
    p0 = params[0]
    w_cmd = p0.motor_offset + p0.motor_gain * u[0] if mapped else u[0]
    assert np.all(np.abs(res.final[0, 13:] - w_cmd) < np.abs(x0[0, 13:] - w_cmd) + 1e-9)


def test_motored_batch_per_step_commands_saturate_as_the_motors_do():
    dt, steps, n = 1e-3, 120, 5
    x0, u, params, models = fleet(n, seed=1)
    rng = np.random.default_rng(2)
    u_steps = rng.uniform(-0.2, 1.3, (steps, n, 4))  # beyond [0, 1]: saturated speeds, not an error
    res = qc.rollout(x0, u_steps, dt, steps, model=MOTORED, params=params, record_every=1)
    assert res.ok and res.recorded.shape == (steps + 1, n, 17)
    speeds = res.recorded[:, :, 13:]
    assert speeds.min() >= -1e-9 and speeds.max() <= MAPPED.omega_max * (1 + 1e-9)
    for i in (0, n - 1):
        x = x0[i].copy()
        for s in range(steps):  # the single-drone step, the quaternion projected as the batch does
            x = np.asarray(qc.rk4_step(models[i], x, u_steps[s, i], dt))
            x[6:10] /= np.linalg.norm(x[6:10])
        assert rel(res.final[i], x) <= 1e-13


def test_motored_batch_ctbr_commands_the_rate_loop_speeds():
    """The rate loop's rotor speeds become the motors' command (command_for_speeds), as a C++
    controller's speeds do in simulate()."""
    p = MAPPED
    model = qc.NewtonEulerQuaternion(p, motors=True)
    x = np.asarray(model.hover_state(), dtype=float)
    x[10:13] = (0.4, -0.3, 0.2)
    cmd = np.array([1.05 * p.m * p.g, 0.5, -0.4, 0.2])
    omega = qc.rate_control(p, cmd[0], cmd[1:], x[10:13]).omega
    ref = np.asarray(qc.rk4_step(model, x, model.command_for_speeds(omega), 1e-3))
    ref[6:10] /= np.linalg.norm(ref[6:10])
    one = qc.rollout(x[None, :], dt=1e-3, steps=1, model=model, ctbr=cmd)
    np.testing.assert_allclose(one.final[0], ref, rtol=0, atol=1e-12)
    # held for 2 s the loop brings the body rates to the command through the motors' lag
    long = qc.rollout(x[None, :], dt=1e-3, steps=2000, model=model, ctbr=cmd)
    assert long.ok
    np.testing.assert_allclose(long.final[0, 10:13], cmd[1:], atol=0.05)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_motored_batch_every_level_and_thread_count_gives_the_baseline_bits(dtype):
    x0, u, params, _ = fleet(37, seed=3)
    previous = qc.batch_isa()
    try:
        out = {}
        for level in qc.batch_isa_levels():
            qc.set_batch_isa(level)
            for threads in (1, 3):
                out[level, threads] = qc.rollout(x0.astype(dtype), u.astype(dtype), 1e-3, 150, model=MOTORED,
                                                 params=params, threads=threads).final
    finally:
        qc.set_batch_isa(previous)
    ref = out["baseline", 1]
    assert ref.dtype == dtype
    for key, final in out.items():
        assert np.array_equal(final, ref), key


def test_motored_batch_errors():
    x0, u, params, _ = fleet(3)
    with pytest.raises(ValueError, match=r"x0 must have shape \(N, 17\) for NewtonEulerQuaternionWithMotors"):
        qc.rollout(x0[:, :13], u, model=MOTORED, params=params)
    mixed = [params[0], params[1].replace(motor_gain=0.0, motor_offset=0.0), params[2]]
    with pytest.raises(ValueError, match=r"params: drone 1: every drone's motors must take one kind of command, motor_gain > 0"):
        qc.rollout(x0, u, model=MOTORED, params=mixed)
    bad = u.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="omega: command 2 of drone 2 is nan, it must be finite"):
        qc.rollout(x0, bad, model=MOTORED, params=params)
    fast = x0.copy()
    fast[1, 15] = 1e4  # a rotor beyond omega_max: the model's own state check
    with pytest.raises(ValueError, match=r"x0\[1\] .*rotor 3 speed w3 = 10000 rad/s is outside"):
        qc.rollout(fast, u, model=MOTORED, params=params)
    with pytest.raises(ValueError, match="12-state Euler-angle state; NewtonEulerQuaternionWithMotors .17 states."):
        qc.rollout(x0, model=MOTORED, params=params, controller="pd")
