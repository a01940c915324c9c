"""quadcopter.sensors: the IMU's Allan deviation (white noise slope -1/2 at N / sqrt(tau), bias
random walk slope +1/2 at K sqrt(tau / 3)), its reading at rest (+g on z), its truth against the
trajectory differentiated numerically, the position sensor's latency and noise, seeds, bad input."""
import numpy as np
import pytest

import quadcopter as qc

S = qc.sensors


def allan_deviation(y, dt, taus):
    """Overlapping Allan deviation of rate samples y (n,) at averaging times taus [s] (IEEE Std 952)."""
    theta = np.concatenate([[0.0], np.cumsum(y) * dt])
    out = []
    for tau in taus:
        m = int(round(tau / dt))
        d = theta[2 * m :] - 2.0 * theta[m:-m] + theta[: -2 * m]
        out.append(np.sqrt(np.mean(d**2) / (2.0 * (m * dt) ** 2)))
    return np.array(out)


def slope(taus, adev):
    return np.polyfit(np.log(taus), np.log(adev), 1)[0]


RATE, HOURS = 200.0, 1.0


def static_readings(**noise):
    imu = S.Imu(rate=RATE, seed=5, **noise)
    n = int(RATE * 3600 * HOURS)
    f = np.tile([0.0, 0.0, 9.81], (n, 1))
    w = np.zeros((n, 3))
    return imu.measure(f, w)


def test_allan_deviation_of_white_noise_has_slope_minus_half_at_the_density():
    N = 0.004  # (rad/s)/sqrt(Hz), a MEMS gyro's order
    _, gyro = static_readings(gyro_noise_density=N)
    taus = np.array([0.05, 0.2, 1.0, 5.0, 20.0])
    for axis in range(3):
        adev = allan_deviation(gyro[:, axis], 1.0 / RATE, taus)
        assert slope(taus, adev) == pytest.approx(-0.5, abs=0.05)
        np.testing.assert_allclose(adev, N / np.sqrt(taus), rtol=0.15)  # tau = 20 s: ~5% statistical error


def test_allan_deviation_of_the_bias_walk_has_slope_plus_half():
    K = 2e-4  # (m/s^3)/sqrt(Hz)
    accel, _ = static_readings(accel_bias_random_walk=K)
    taus = np.array([2.0, 5.0, 10.0, 20.0, 50.0])
    for axis in range(3):
        adev = allan_deviation(accel[:, axis], 1.0 / RATE, taus)
        assert slope(taus, adev) == pytest.approx(0.5, abs=0.12)
        np.testing.assert_allclose(adev, K * np.sqrt(taus / 3.0), rtol=0.3)  # tau = 50 s: ~15% statistical error


def test_both_terms_give_the_allan_minimum_near_their_crossover():
    N, K = 0.004, 2e-4
    _, gyro = static_readings(gyro_noise_density=N, gyro_bias_random_walk=K)
    taus = np.geomspace(0.05, 200.0, 25)
    adev = allan_deviation(gyro[:, 0], 1.0 / RATE, taus)
    tau_min = taus[np.argmin(adev)]
    assert 0.3 * np.sqrt(3.0) * N / K < tau_min < 3.0 * np.sqrt(3.0) * N / K  # N / sqrt(tau) = K sqrt(tau / 3)


def test_a_drone_at_rest_reads_plus_g_and_no_rates():
    model = qc.NewtonEulerQuaternion()
    tr = qc.simulate(model, model.hover_state(position=(0, 0, 1)), model.hover_input(), t_final=1.0, dt=1e-3)
    s = S.Imu(rate=100.0).sample(model, tr)
    assert s.t.shape == (101,) and s.accel.shape == (101, 3)
    np.testing.assert_allclose(s.accel, np.tile([0.0, 0.0, model.params.g], (101, 1)), atol=1e-12)
    np.testing.assert_allclose(s.gyro, 0.0, atol=1e-15)
    noisy = S.Imu(rate=100.0, accel_noise_density=0.01, accel_bias=(0.0, 0.0, 0.2), seed=1).sample(model, tr)
    assert abs(noisy.accel[:, 2].mean() - (model.params.g + 0.2)) < 5 * 0.01 * np.sqrt(100.0) / np.sqrt(101)


def test_the_truth_is_the_trajectory_differentiated():
    # Two formulations: f_B from the model's derivative vs R^T (dv/dt + g e3) by central differences.
    p = qc.Params()
    model = qc.NewtonEulerQuaternion(p, wind=qc.wind.Gust((2.0, -1.0, 0.0), start=0.2, rise=0.5))
    ctl = qc.Se3Controller(p, qc.LemniscateReference(center=(0, 0, 1), a=1.0, b=0.5, period=4.0, yaw=0.0))
    tr = qc.simulate(model, model.hover_state(position=(0, 0, 1)), ctl, t_final=2.0, dt=1e-3, control="continuous")
    assert tr.status == "success", tr.message
    s = S.Imu(rate=50.0).sample(model, tr)
    assert s.t.size == 101
    dt = 1e-3
    for k in range(1, s.t.size - 1):
        i = int(round(s.t[k] / dt))
        v = tr.x[i - 2 : i + 3, 3:6]  # the fourth-order central difference: error O(dt^4)
        a_W = (v[0] - 8 * v[1] + 8 * v[3] - v[4]) / (12 * dt) + [0.0, 0.0, p.g]
        R = qc.quaternion_rotation_WB(tr.x[i, 6:10])
        np.testing.assert_allclose(s.accel[k], R.T @ a_W, atol=1e-6)
        np.testing.assert_array_equal(s.gyro[k], tr.x[i, 10:13])
    # It manoeuvres (the thrust varies, the drag shows sideways): not a check of hover.
    assert np.ptp(s.accel[:, 2]) > 0.1 and np.abs(s.accel[:, :2]).max() > 1e-4


def test_position_sensor_latency_and_noise():
    model = qc.NewtonEuler(wind=qc.wind.Constant((1.0, 0.0, 0.0)))
    tr = qc.simulate(model, model.hover_state(), model.hover_input(), t_final=2.0, dt=1e-3)
    s = S.Position(rate=100.0, latency=0.02).sample(tr)
    assert s.t[0] == pytest.approx(0.02) and s.t.size == 199
    np.testing.assert_allclose(s.t_measured, s.t - 0.02)
    ref = tr.x[np.round(s.t_measured / 1e-3).astype(int)]
    np.testing.assert_allclose(s.position, ref[:, :3], atol=1e-12)
    np.testing.assert_allclose(s.velocity, ref[:, 3:6], atol=1e-12)
    long = qc.simulate(model, model.hover_state(), model.hover_input(), t_final=60.0, dt=0.01, record_every=1)
    n1 = S.Position(rate=100.0, position_noise=(0.01, 0.02, 0.03), velocity_noise=0.05, seed=3).sample(long)
    n2 = S.Position(rate=100.0, position_noise=(0.01, 0.02, 0.03), velocity_noise=0.05, seed=3).sample(long)
    np.testing.assert_array_equal(n1.position, n2.position)
    err = n1.position - long.x[:, :3]
    np.testing.assert_allclose(err.std(axis=0), [0.01, 0.02, 0.03], rtol=0.05)
    np.testing.assert_allclose((n1.velocity - long.x[:, 3:6]).std(axis=0), 0.05, rtol=0.05)


def test_seeds_and_reset():
    f, w = np.tile([0.0, 0.0, 9.81], (10, 1)), np.zeros((10, 3))
    a = S.Imu(accel_noise_density=0.01, gyro_bias_random_walk=1e-3, seed=2)
    b = S.Imu(accel_noise_density=0.01, gyro_bias_random_walk=1e-3, seed=2)
    c = S.Imu(accel_noise_density=0.01, gyro_bias_random_walk=1e-3, seed=3)
    ra = a.measure(f, w)
    np.testing.assert_array_equal(ra[0], b.measure(f, w)[0])
    assert np.abs(ra[0] - c.measure(f, w)[0]).max() > 0
    a.reset()
    np.testing.assert_array_equal(a.measure(f, w)[1], ra[1])
    one = S.Imu(accel_range=4.0).measure([0.0, 0.0, 9.81], [0.0, 0.0, 0.0])
    assert one[0].shape == (3,) and one[0][2] == 4.0  # saturated


def test_bad_input():
    for kw in ({"accel_noise_density": -1.0}, {"gyro_bias_random_walk": -1e-3}, {"rate": 0.0}, {"gyro_range": 0.0}):
        with pytest.raises(ValueError):
            S.Imu(**kw)
    with pytest.raises(ValueError, match="latency"):
        S.Position(latency=-0.01)
    with pytest.raises(ValueError, match="position_noise"):
        S.Position(position_noise=(0.0, -1.0, 0.0))
    with pytest.raises(ValueError, match="shape"):
        S.Imu().measure(np.zeros((4, 2)), np.zeros((4, 3)))
    model = qc.NewtonEuler()
    tr = qc.simulate(model, model.hover_state(), model.hover_input(), t_final=0.1, dt=0.01)
    with pytest.raises(ValueError, match="above the trajectory"):
        S.Imu(rate=1000.0).sample(model, tr)
    with pytest.raises(ValueError, match="no sample"):
        S.Imu(rate=30.0).sample(model, tr)


def noisy_sensors(seed=7):
    imu = S.Imu(rate=500.0, accel_noise_density=2e-3, accel_bias_random_walk=3e-4, gyro_noise_density=1.7e-4,
                gyro_bias_random_walk=2e-5, gyro_bias=(0.01, -0.01, 0.0), seed=seed)
    pos = S.Position(rate=100.0, position_noise=2e-3, velocity_noise=1e-2, latency=0.01, seed=seed + 1)
    return imu, pos


def test_se3_flies_on_the_estimate_through_turbulence():
    p = qc.Params()
    wind = qc.wind.Dryden(sigma=(1.5, 1.0, 0.5), scale=(40.0, 20.0, 5.0), airspeed=8.0, seed=3, period=64.0)
    model = qc.NewtonEulerQuaternion(p, wind=wind)
    x0 = model.hover_state(position=(0.0, 0.0, 2.0))
    hold = qc.HoverReference(position=(0.0, 0.0, 2.0), yaw=0.0)
    imu, pos = noisy_sensors()
    sensed = S.SensedController(model, qc.Se3Controller(p, hold), imu, pos)
    tr = qc.simulate(model, x0, sensed, t_final=10.0, dt=1e-3, control_dt=imu.period)
    assert tr.status == "success", tr.message
    truth = qc.simulate(model, x0, qc.Se3Controller(p, hold), t_final=10.0, dt=1e-3, control_dt=imu.period)
    err = np.linalg.norm(tr.x[:, :3] - [0.0, 0.0, 2.0], axis=1)
    err_truth = np.linalg.norm(truth.x[:, :3] - [0.0, 0.0, 2.0], axis=1)
    assert err.max() < 0.35 and err.max() < 2.0 * err_truth.max() + 0.02  # the estimate costs little
    t, est = sensed.history()
    assert t.shape == (5000,) and est.shape == (5000, 13)  # one per control sample, t = 0 .. 9.998 s
    i = np.round(t / 1e-3).astype(int)
    assert np.linalg.norm(est[:, :3] - tr.x[i, :3], axis=1).max() < 0.02
    assert np.linalg.norm(sensed.gyro_bias[:2] - [0.01, -0.01]) < 0.005  # the gyro bias found in flight
    # Same seeds, same flight; a wrong control rate is refused with the reason.
    again = S.SensedController(model, qc.Se3Controller(p, hold), *noisy_sensors())
    np.testing.assert_array_equal(qc.simulate(model, x0, again, t_final=10.0, dt=1e-3, control_dt=imu.period).x, tr.x)
    with pytest.raises(ValueError, match="period"):
        qc.simulate(model, x0, S.SensedController(model, qc.Se3Controller(p, hold), imu, pos), t_final=0.1, dt=1e-3)


def test_the_estimator_alone_and_its_bad_input():
    x0 = np.zeros(13)
    x0[2], x0[6] = 1.0, 1.0
    est = S.ComplementaryEstimator(x0)
    for k in range(200):
        est.predict([0.0, 0.0, 9.81], [0.0, 0.0, 0.0], 0.005)
        if k % 2:
            est.correct([0.0, 0.0, 1.0], [0.0, 0.0, 0.0], 0.01)
    np.testing.assert_allclose(est.state(), x0, atol=1e-12)
    with pytest.raises(ValueError, match="gain"):
        S.ComplementaryEstimator(x0, k_pos=-1.0)
    with pytest.raises(ValueError, match="quaternion"):
        S.ComplementaryEstimator(np.zeros(13))
    with pytest.raises(ValueError, match="dt"):
        est.predict([0.0, 0.0, 9.81], [0.0, 0.0, 0.0], 0.0)
    with pytest.raises(TypeError):
        S.SensedController(qc.TangPhelps(), qc.Se3Controller(qc.Params(), qc.HoverReference()), *noisy_sensors())


def yaw_of(R):
    return np.arctan2(R[..., 1, 0], R[..., 0, 0])


def test_magnetometer_reads_the_field_in_the_body_frame_along_a_run():
    # A drone yawing at 0.5 rad/s, tilted: each reading is R_WB^T field_W; undoing the true tilt, its
    # horizontal part gives the yaw. With noise: the standard deviation per axis, seeded.
    model = qc.NewtonEulerQuaternion()
    x0 = qc.euler_to_quaternion_state(np.array([0, 0, 1, 0, 0, 0, 0.2, -0.1, 0.3, 0, 0, 0.5]))
    tr = qc.simulate(model, x0, model.hover_input(), t_final=2.0, dt=0.005)
    mag = S.Magnetometer(rate=50.0)
    t, m = mag.sample(model, tr)
    assert t.shape == (101,) and m.shape == (101, 3)
    R = qc._core._attitude_truth(model, tr.x[np.round(t / 0.005).astype(int)])
    np.testing.assert_allclose(m, np.einsum("nji,j->ni", R, mag.field_W), atol=1e-15)
    np.testing.assert_allclose(mag.field_W, [0.2, 0.0, -0.45])
    euler = np.array([qc.quaternion_to_euler_state(x)[6:9] for x in tr.x[np.round(t / 0.005).astype(int)]])
    tilt = np.array([qc.rotation_WB([phi, theta, 0.0]) for phi, theta, _ in euler])
    h = np.einsum("nij,nj->ni", tilt, m)
    np.testing.assert_allclose(np.arctan2(-h[:, 1], h[:, 0]), euler[:, 2], atol=1e-12)
    noisy = S.Magnetometer(noise=(0.004, 0.005, 0.006), bias=(0.01, 0.0, -0.02), seed=3)
    np.testing.assert_array_equal(noisy.noise, [0.004, 0.005, 0.006])
    np.testing.assert_array_equal(noisy.bias, [0.01, 0.0, -0.02])
    d = noisy.measure(np.repeat(np.eye(3)[None], 20000, axis=0)) - (np.array([0.2, 0.0, -0.45]) + [0.01, 0.0, -0.02])
    np.testing.assert_allclose(d.std(axis=0), [0.004, 0.005, 0.006], rtol=0.03)
    assert np.all(np.abs(d.mean(axis=0)) < 5 * np.array([0.004, 0.005, 0.006]) / np.sqrt(20000))
    a, b = S.Magnetometer(noise=0.01, seed=1), S.Magnetometer(noise=0.01, seed=1)
    np.testing.assert_array_equal(a.measure(np.eye(3)), b.measure(np.eye(3)))
    assert not np.array_equal(a.measure(np.eye(3)), S.Magnetometer(noise=0.01, seed=2).measure(np.eye(3)))
    with pytest.raises(ValueError, match="horizontal part"):
        S.Magnetometer(field_W=(0.0, 0.0, -0.5))
    with pytest.raises(ValueError, match="noise"):
        S.Magnetometer(noise=-0.1)
    with pytest.raises(ValueError, match="shape"):
        mag.measure(np.eye(4))
    with pytest.raises(ValueError, match="above the trajectory"):
        S.Magnetometer(rate=500.0).sample(model, tr)


def test_a_magnetometer_holds_the_heading_a_z_gyro_bias_would_drift():
    # SE(3) hover on the estimate with a z gyro bias of 0.02 rad/s: without a heading sensor the
    # estimate's yaw drifts with the bias, and the controller turns the drone to follow it; with the
    # magnetometer the yaw stays and the estimator finds the bias.
    p = qc.Params()
    model = qc.NewtonEulerQuaternion(p)
    x0 = model.hover_state(position=(0.0, 0.0, 2.0))
    hold = qc.HoverReference(position=(0.0, 0.0, 2.0), yaw=0.0)

    def fly(magnetometer):
        imu = S.Imu(rate=500.0, gyro_noise_density=1.7e-4, gyro_bias=(0.0, 0.0, 0.02), seed=5)
        pos = S.Position(rate=100.0, position_noise=2e-3, velocity_noise=1e-2, seed=6)
        sensed = S.SensedController(model, qc.Se3Controller(p, hold), imu, pos, magnetometer=magnetometer)
        tr = qc.simulate(model, x0, sensed, t_final=15.0, dt=1e-3, control_dt=imu.period)
        assert tr.status == "success", tr.message
        R = qc._core._attitude_truth(model, tr.x)
        return np.abs(yaw_of(R)), sensed.gyro_bias

    yaw_blind, bias_blind = fly(None)
    yaw_held, bias_held = fly(S.Magnetometer(rate=50.0, noise=0.005, seed=7))
    assert yaw_blind[-1] > 0.2  # ~0.02 rad/s x 15 s
    assert abs(bias_blind[2]) < 1e-3
    # a peak while the bias is still unknown (0.76 b / k_mag = 0.87 deg for the estimator alone, more
    # with the controller's yaw lag: measured 1.16), then held within
    # the magnetometer noise's wander (0.4 deg over the last 5 s)
    assert yaw_held.max() < np.radians(1.5) and yaw_held[-5000:].max() < np.radians(0.8)
    assert bias_held[2] == pytest.approx(0.02, rel=0.1)


def test_estimator_heading_correction_and_its_bad_input():
    x0 = np.zeros(13)
    x0[2], x0[6] = 1.0, 1.0
    est = S.ComplementaryEstimator(x0, k_mag=2.0, k_bias=0.0)
    # A reading of the field 0.3 rad further round than the estimate's heading: the estimate turns to it
    # (first order at k_mag without the bias integrator: exp(-20) left after 10 s).
    field = np.array([0.2, 0.0, -0.45])
    truth = qc.rotation_WB([0.0, 0.0, 0.3])
    for k in range(2000):
        est.predict([0.0, 0.0, 9.81], [0.0, 0.0, 0.0], 0.005)
        if k % 4 == 3:
            est.correct_heading(truth.T @ field, field)
    q = est.state()[6:10]
    assert 2 * np.arctan2(q[3], q[0]) == pytest.approx(0.3, abs=1e-6)
    with pytest.raises(ValueError, match="gain"):
        S.ComplementaryEstimator(x0, k_mag=-1.0)
    with pytest.raises(ValueError, match="horizontal"):
        est.correct_heading(field, [0.0, 0.0, -0.45])


# ---- issue 32: defects found by review ----

def test_euler_lagrange_states_are_not_read_as_body_rates():
    # R7: EulerLagrange labelled its Euler-angle rates p, q, r, and the IMU then read them as gyro rates.
    p = qc.Params()
    el = qc.EulerLagrange(p)
    assert type(el).STATE_NAMES[9:] == ("phi_dot", "theta_dot", "psi_dot")
    assert qc.NewtonEuler.STATE_NAMES[9:] == ("p", "q", "r")
    x0 = np.zeros(12)
    x0[2], x0[6], x0[11] = 1.0, 0.3, 0.5  # rolled and yawing: theta_dot = 0 but the body rate q = 0.148 rad/s
    tr = qc.simulate(el, x0, el.hover_input(), t_final=0.05, dt=0.01)
    assert tr.state_names[9:] == ("phi_dot", "theta_dot", "psi_dot") and tr["theta_dot"][0] == 0.0
    with pytest.raises(ValueError, match="not a EulerLagrange: its last three states are Euler-angle rates"):
        qc.sensors.Imu(rate=100).sample(el, tr)
    with pytest.raises(ValueError, match="not a EulerLagrange"):
        qc.sensors.Magnetometer(rate=100).sample(el, tr)
    # what the message says to do gives the body rates
    ne = qc.NewtonEuler(p)
    tr_ne = qc.simulate(ne, qc.to_newton_euler_state(x0), ne.hover_input(), t_final=0.05, dt=0.01)
    gyro = qc.sensors.Imu(rate=100).sample(ne, tr_ne).gyro
    assert abs(gyro[0, 1] - np.sin(0.3) * 0.5) < 1e-12  # q = sin(phi) cos(theta) psi_dot


def test_models_without_wind_or_motors_say_where_they_are():
    # R12: EulerLagrange(p, wind=w) gave pybind11's 1,200-character list of overloads.
    w = qc.wind.Constant([1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="EulerLagrange has no wind: they are NewtonEuler's and Newton"):
        qc.EulerLagrange(qc.Params(), wind=w)
    with pytest.raises(ValueError, match="TangPhelps has no motors"):
        qc.TangPhelps(qc.Params(), motors=True)
    assert qc.EulerLagrange(qc.Params(), motors=False, wind=None).params.m == qc.Params().m


def test_more_bad_sensor_input_is_a_clear_error():
    with pytest.raises(ValueError, match="latency \\* rate must be at most 1e6"):  # was std::bad_alloc
        qc.sensors.Position(latency=1e9)
    with pytest.raises(ValueError, match=r"gyro_bias must have shape \(3,\)"):  # was "bias must ..."
        qc.sensors.Imu(gyro_bias=(0, 0))
    ne = qc.NewtonEuler(qc.Params())
    tr = qc.simulate(ne, ne.hover_state([0, 0, 1]), ne.hover_input(), t_final=0.05, dt=0.01)
    tr.t[2] = np.nan  # R11: a reading stamped NaN and another dropped
    with pytest.raises(ValueError, match="times must be finite and increasing"):
        qc.sensors.Imu(rate=100).sample(ne, tr)
    with pytest.raises(ValueError, match="times must be finite and increasing"):
        qc.sensors.Position(rate=100).sample(tr)
    # R11: finite Dryden settings that overflow were built as a NaN/inf realisation
    base = {"sigma": (1.0, 1.0, 0.5), "scale": (40.0, 20.0, 5.0), "airspeed": 5.0, "period": 16.0}
    for kw in ({"sigma": (1e154,) * 3}, {"scale": (1e155,) * 3}, {"airspeed": 1e-100}):
        with pytest.raises(ValueError, match="the realisation is not finite"):
            qc.wind.Dryden(**{**base, **kw})


def test_a_sensed_controller_flown_twice_needs_reset_and_says_so():
    # R9: the second run failed with "simulate with control_dt = the IMU's period" although it was.
    p = qc.Params()
    model = qc.NewtonEulerQuaternion(p)
    imu, pos = qc.sensors.Imu(rate=500), qc.sensors.Position(rate=100)
    inner = qc.Se3Controller(p, qc.HoverReference([0, 0, 1]))
    c = qc.sensors.SensedController(model, inner, imu, pos)
    x0 = model.hover_state([0, 0, 1])
    first = qc.simulate(model, x0, c, t_final=0.1, dt=1e-3, control_dt=2e-3)
    assert first.ok
    with pytest.raises(ValueError, match=r"call reset\(\) before flying it again"):
        qc.simulate(model, x0, c, t_final=0.1, dt=1e-3, control_dt=2e-3)
    c.reset()
    again = qc.simulate(model, x0, c, t_final=0.1, dt=1e-3, control_dt=2e-3)
    assert np.array_equal(again.x, first.x)
