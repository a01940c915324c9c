"""quadcopter.sysid: recovery of known parameters from synthetic logs flown by the engine (a known thrust
curve in the command and a known command lag realised as rotor speeds, IMU noise from qc.sensors.Imu),
the excitation check, bad input, and the real Crazyflie logs (skipped without the shared data)."""
import math
import os
from pathlib import Path

import numpy as np
import pytest

import quadcopter as qc
from quadcopter import logs, sysid

DATA = Path(os.environ.get("QUADCOPTER_DATA", Path(__file__).resolve().parents[2] / ".." / "shared" / "data"))
CF = DATA / "crazyflie"
needs_data = pytest.mark.skipif(not (CF / "log10").is_file(), reason=f"the shared flight logs are not in {DATA} "
                                "(set QUADCOPTER_DATA)")

# The synthetic vehicle: Crazyflie-sized, "x" layout, rotors 1 and 3 counter-clockwise.
CURVE = (0.002, 0.03, 0.12)     # thrust per rotor [N] = c0 + c1 v + c2 v^2
TAU = 0.04                      # command lag [s]
KAPPA = 0.006                   # yaw torque per thrust [m]
INERTIA = (1.6e-5, 1.75e-5, 2.9e-5)
K = 2e-8
ACCEL_BIAS = (0.05, -0.03, 0.1)  # [m/s^2]


def vehicle(**kw):
    p = qc.Params(layout="x", m=0.027, l=0.046, k=K, b=KAPPA * K, I_M=0.0, Ax=0.0, Ay=0.0, Az=0.0,
                  Ixx=INERTIA[0], Iyy=INERTIA[1], Izz=INERTIA[2])
    return p.replace(rotor_spins=(1, -1, 1, -1), **kw)


def fly(seconds=24.0, dt=1e-3, seed=0):
    """A synthetic flight: 0-8 s collective excitation, 8-16 s roll/pitch, 16-24 s yaw, on NewtonEuler
    with the rotor speeds w = sqrt(f(v) / k) of the lagged command v; a PD on the true state with
    random reference steps and a small dither on each motor; IMU at 1 kHz with noise and bias."""
    p = vehicle()
    model = qc.NewtonEuler(p)
    rng = np.random.default_rng(seed)
    r, s = np.asarray(p.rotor_positions), np.asarray(p.rotor_spins)
    A = np.vstack([np.ones(4), r[:, 1], -r[:, 0], -KAPPA * s])
    Ainv = np.linalg.inv(A)
    c0, c1, c2 = CURVE
    n = int(round(seconds / dt))
    x = model.hover_state()
    u_h = sysid.hover_command(CURVE, p.m, p.g)
    v = np.full(4, u_h)
    a = 1 - math.exp(-dt / TAU)
    ref = np.zeros(4)  # z, phi, theta, psi
    xs, us, ws = np.empty((n, 12)), np.empty((n, 4)), np.empty((n, 4))
    I = np.asarray(INERTIA)
    for j in range(n):
        t = j * dt
        if j % 250 == 0:  # new reference every 0.25 s in the phase's axis
            ref[:] = 0
            if t < 8:
                ref[0] = rng.uniform(-0.3, 0.3)
            elif t < 16:
                ref[1:3] = rng.uniform(-0.35, 0.35, 2)
            else:
                ref[3] = rng.uniform(-0.6, 0.6)
        eta, w = x[6:9], x[9:12]
        tilt = math.cos(eta[0]) * math.cos(eta[1])
        T = p.m * (p.g + 40 * (ref[0] - x[2]) - 10 * x[5]) / tilt
        tau = I * (120 * (ref[1:4] - eta) - 18 * w)
        f = Ainv @ np.array([T, *tau])
        u = np.clip((-c1 + np.sqrt(c1 * c1 + 4 * c2 * np.maximum(f - c0, 0))) / (2 * c2), 0, 1)
        u = np.clip(u + rng.normal(0, 0.01, 4), 0, 1)
        xs[j], us[j] = x, u
        omega = np.sqrt((c0 + c1 * v + c2 * v * v) / K)
        ws[j] = omega
        x = qc.rk4_step(model, x, omega, dt)
        v = v + a * (u - v)
    fB = np.empty((n, 3))
    for j in range(n):  # specific force: R_WB^T (v_W' + g e3), from the model's own derivative
        d = model.derivative(xs[j], ws[j])
        fB[j] = qc.rotation_WB(xs[j, 6:9]).T @ (d[3:6] + np.array([0, 0, p.g]))
    imu = qc.sensors.Imu(rate=1 / dt, accel_noise_density=0.02, gyro_noise_density=1e-3,
                         accel_bias=ACCEL_BIAS, gyro_bias=(0.01, -0.01, 0.005), seed=seed + 1)
    accel, gyro = imu.measure(fB, xs[:, 9:12])
    t = np.arange(n) * dt
    return p, logs.FlightLog(t=t, accel=accel, gyro=gyro, motors=us, meta={"source": "synthetic", "path": "synthetic"})


@pytest.fixture(scope="module")
def synthetic():
    p, log = fly()
    fit = sysid.identify(p, thrust=[log.window(0, 8)], roll_pitch=[log.window(8, 16)], yaw=[log.window(16, 24)],
                         izz=INERTIA[2], bootstrap=40)
    return p, log, fit


def test_synthetic_recovers_the_lag_thrust_curve_and_inertia(synthetic):
    p, log, fit = synthetic
    assert fit.tau_m == pytest.approx(TAU, rel=0.02)  # measured 39.7 ms (41.0 with the one-sample lead)
    # The curve over the flown range (not its collinear coefficients). The accelerometer's z bias is
    # indistinguishable from thrust: it lands in c0 as m b_z / 4 per rotor.
    u = np.linspace(0.3, 0.9, 13)
    c0, c1, c2 = CURVE
    np.testing.assert_allclose(fit.model.thrust(u), c0 + p.m * ACCEL_BIAS[2] / 4 + c1 * u + c2 * u * u, rtol=0.015)
    biased = (c0 + p.m * ACCEL_BIAS[2] / 4, c1, c2)
    assert fit.hover_command == pytest.approx(sysid.hover_command(biased, p.m, p.g), rel=0.005)
    assert fit.inertia[0] == pytest.approx(INERTIA[0], rel=0.05)
    assert fit.inertia[1] == pytest.approx(INERTIA[1], rel=0.05)
    assert fit.yaw_ratio == pytest.approx(KAPPA / INERTIA[2], rel=0.10)
    assert fit.torque_coefficient == pytest.approx(KAPPA, rel=0.10)
    for key in ("tau_m", "c1", "Ixx", "Iyy", "yaw_ratio", "hover_command"):
        assert 0 < fit.stderr[key] < 0.2 * abs({"tau_m": fit.tau_m, "c1": max(abs(fit.thrust_curve[1]), 0.01),
                                                "Ixx": fit.inertia[0], "Iyy": fit.inertia[1],
                                                "yaw_ratio": fit.yaw_ratio, "hover_command": 1.0}[key]) + 1e-12
    assert fit.fits["thrust"].r2 > 0.9 and fit.fits["roll"].r2 > 0.8 and fit.fits["pitch"].r2 > 0.8


def test_lagged_is_the_exact_solution_for_a_held_command():
    # v' = (u - v) / tau with u held over [t_j, t_j+1): v(t_j) = 1 - exp(-(t_j - t_s) / tau) after a unit
    # step held from t_s. v[j] depends on u[0..j-1] only: the command of a sample acts from that sample on.
    dt, tau, s = 1e-3, 0.04, 5
    u = np.r_[np.zeros(s), np.ones(60)][:, None] * [1.0, 2.0]
    t = np.arange(u.shape[0]) * dt
    exact = np.where(t > s * dt, 1.0 - np.exp(-(t - s * dt) / tau), 0.0)
    np.testing.assert_allclose(sysid.lagged(u, dt, tau), exact[:, None] * [1.0, 2.0], atol=1e-12)
    steady = np.full((10, 2), 0.6)
    np.testing.assert_allclose(sysid.lagged(steady, dt, tau), steady, atol=1e-15)  # starts at rest at u[0]
    np.testing.assert_array_equal(sysid.lagged(u, dt, 0.0), u)


def test_params_map_the_identification_and_read_back(synthetic, tmp_path):
    p, log, fit = synthetic
    q = fit.params
    assert (q.Ixx, q.Iyy, q.Izz) == pytest.approx(fit.inertia)
    assert q.b / q.k == pytest.approx(fit.torque_coefficient)
    assert q.k == p.k and q.m == p.m
    # The engine's motors: w = motor_offset + motor_gain v, thrust k w^2 = the identified square.
    a, g = q.motor_offset, q.motor_gain
    assert g > 0 and q.omega_max == pytest.approx(a + g) and q.omega_min == max(0.0, a) and q.I_M == 0
    assert q.tau_m == fit.tau_m
    v = np.linspace(0.0, 1.0, 11)
    np.testing.assert_allclose(q.k * (a + g * v) ** 2, fit.engine_model.thrust(v), rtol=1e-12)
    # The synthetic curve is no perfect square, (2 + m b_z / 4, 30, 120) mN: 4 c0 c2 > c1^2; the square
    # through its hover point departs from it most at the lowest commands flown (0.12-0.90: measured 1.2 %).
    assert fit.square_difference < 0.03 and 0.05 < fit.command_range[0] < 0.2 and 0.85 < fit.command_range[1] < 0.95
    assert fit._square_gap() < 0.01 * p.m * p.g / 4
    m = qc.NewtonEulerQuaternion(q, motors=True)
    assert m.commands_normalised
    np.testing.assert_allclose(m.hover_input(), fit.hover_command, rtol=1e-9)  # the square passes through it
    assert 0 < fit.stderr["alpha"] < 0.2 * math.sqrt(fit.thrust_curve[2]) and 0 < fit.stderr["beta"] < 0.05 * g * math.sqrt(q.k)
    assert "tau_m" in fit.report() and "Ixx" in fit.report()
    paths = fit.plot(tmp_path / "fit")
    assert all(Path(x).stat().st_size > 1000 for x in paths) and len(paths) == 3


def test_a_window_that_does_not_excite_is_reported_not_fitted(synthetic):
    p, log, _ = synthetic
    # The thrust phase holds the attitude level: roll and pitch see only the dither.
    fit = sysid.identify(p, thrust=[log.window(0, 8)], roll_pitch=[log.window(8, 16), log.window(0, 8)],
                         bootstrap=0, min_excitation=0.01)
    assert [w[1] for w in fit.fits["roll"].skipped] == [pytest.approx(0.0)]
    assert any("does not excite" in n for n in fit.notes)
    assert "TOO LOW" in fit.report()
    assert fit.inertia[0] == pytest.approx(INERTIA[0], rel=0.05)


def test_bad_input_is_a_value_error(synthetic):
    p, log, _ = synthetic
    with pytest.raises(ValueError, match="at least one thrust window"):
        sysid.identify(p, roll_pitch=[log.window(8, 16)])
    with pytest.raises(ValueError, match="FlightLog"):
        sysid.identify(p, thrust=[np.zeros(3)])
    with pytest.raises(ValueError, match="too short"):
        sysid.identify(p, thrust=[log.window(0, 0.9)])
    with pytest.raises(ValueError, match="Params"):
        sysid.identify({"m": 1}, thrust=[log.window(0, 8)])
    with pytest.raises(ValueError, match="no command"):
        sysid.hover_command((0.0, 0.01, 0.01), mass=1.0)
    # Rotor order mirrored (y flipped): the roll fit turns non-physical and says why.
    wrong = p.replace(rotor_positions=np.asarray(p.rotor_positions) * [1, -1, 1])
    with pytest.raises(ValueError, match="Ixx"):
        sysid.identify(wrong, thrust=[log.window(0, 8)], roll_pitch=[log.window(8, 16)], bootstrap=0)


# --------------------------------------------------------------------------- the real Crazyflie logs

CRAZYFLIE = dict(layout="x", m=0.027, l=0.046)


@pytest.fixture(scope="module")
def crazyflie():
    p = qc.Params(**CRAZYFLIE).replace(rotor_spins=(1, -1, 1, -1))
    l10, l15 = logs.read(CF / "log10"), logs.read(CF / "log15")
    fit = sysid.identify(p, thrust=[l10.window(35, 65)], roll_pitch=[l15.window(55, 75)],
                         yaw=[l10.window(35, 65), l15.window(55, 90)], bootstrap=30)
    return p, l10, l15, fit


@needs_data
def test_crazyflie_hover_command_lag_inertia_and_yaw_ratio(crazyflie):
    p, l10, l15, fit = crazyflie
    measured = l15.window(52, 54).motors.mean()  # hovering before the roll/pitch excitation (held out)
    assert fit.hover_command == pytest.approx(measured, rel=0.02)
    assert 0.02 < fit.tau_m < 0.12 and fit.stderr["tau_m"] < 0.3 * fit.tau_m
    for i, key in ((0, "Ixx"), (1, "Iyy")):
        assert 8e-6 < fit.inertia[i] < 3e-5 and fit.stderr[key] < 0.15 * fit.inertia[i]
    assert fit.yaw_ratio > 0 and fit.stderr["yaw_ratio"] < 0.3 * fit.yaw_ratio


@needs_data
def test_crazyflie_held_out_angular_accelerations_beat_the_nominal_model(crazyflie):
    p, l10, l15, fit = crazyflie
    nominal = sysid.nominal_crazyflie(tau_m=fit.tau_m)
    held_out = l15.window(75, 90)  # not in the roll/pitch fit
    _, meas, pred = fit.model.angular_acceleration(held_out)
    _, _, pred_nom = nominal.angular_acceleration(held_out)
    mse = np.mean((meas - pred) ** 2, axis=0)
    mse_nom = np.mean((meas - pred_nom) ** 2, axis=0)
    assert (mse < mse_nom).all(), (mse, mse_nom)                  # no axis worse
    assert mse.sum() < 0.8 * mse_nom.sum(), (mse, mse_nom)        # and clearly better overall (measured: 0.63)
    _, _, pred_nom0 = sysid.nominal_crazyflie(tau_m=0.0).angular_acceleration(held_out)
    assert mse.sum() < 0.1 * np.mean((meas - pred_nom0) ** 2, axis=0).sum()  # the nominal without any lag


def test_params_toml_round_trip_and_bad_vehicle_files(synthetic, tmp_path):
    p, _, fit = synthetic
    f = tmp_path / "p.toml"
    sysid.write_params(fit.params, f, comment="test")
    assert sysid.read_params(f) == fit.params
    m = qc.NewtonEulerQuaternion(sysid.read_params(f), motors=True)  # the file builds the identified vehicle
    assert m.commands_normalised
    np.testing.assert_allclose(m.derivative(m.hover_state(), m.hover_input()), 0.0, atol=1e-9)
    (tmp_path / "v.toml").write_text('[params]\nlayout = "x"\nm = 0.027\nrotor_spins = [1, -1, 1, -1]\n')
    v = sysid.read_params(tmp_path / "v.toml")
    assert list(v.rotor_spins) == [1, -1, 1, -1] and v.rotor_positions[0, 1] < 0
    (tmp_path / "bad.toml").write_text("[vehicle]\nm = 1\n")
    with pytest.raises(ValueError, match=r"no \[params\] table"):
        sysid.read_params(tmp_path / "bad.toml")
    (tmp_path / "bad2.toml").write_text("[params]\nm = -1\n")
    with pytest.raises(ValueError, match="params"):
        sysid.read_params(tmp_path / "bad2.toml")


@needs_data
def test_cli_sysid_writes_report_and_params(tmp_path, capsys):
    from quadcopter.__main__ import main

    v = tmp_path / "cf.toml"
    v.write_text('[params]\nlayout = "x"\nm = 0.027\nl = 0.046\nrotor_spins = [1, -1, 1, -1]\n')
    args = [str(CF / "log10"), "--vehicle", str(v), "--thrust", "log10:35-65", "--out", str(tmp_path / "o"),
            "--bootstrap", "3", "--no-plot"]
    assert main(["sysid", *args]) == 0
    assert "hover_command" in (tmp_path / "o" / "report.txt").read_text()
    q = sysid.read_params(tmp_path / "o" / "params.toml")
    assert q.m == 0.027 and q.motor_gain > 0
    report = (tmp_path / "o" / "report.txt").read_text()
    u_h = float(next(ln for ln in report.splitlines() if ln.split()[:1] == ["hover_command"]).split()[1])
    m = qc.NewtonEulerQuaternion(q, motors=True)  # params.toml read back flies the identified square
    assert m.commands_normalised and m.hover_input() == pytest.approx(np.full(4, u_h), abs=1e-4)
    assert main(["sysid", *args[:3], "--thrust", "log99:1-2", "--out", str(tmp_path / "o")]) == 2
    assert "is not one of the logs" in capsys.readouterr().err


# --------------------------------------------------------------------------- the identified vehicle flies


def test_the_square_curve_passes_through_hover_and_keeps_a_perfect_square():
    alpha, beta = 0.09, 0.27
    square = (alpha * alpha, 2 * alpha * beta, beta * beta)
    assert sysid.square_curve(square, 0.6, 0.3, 0.9) == pytest.approx((alpha, beta), rel=1e-12)
    curve = (0.0227, -0.0117, 0.128)  # the Crazyflie's free curve [N]: no square (c1 < 0 < c0)
    a, b = sysid.square_curve(curve, 0.63, 0.4, 0.8)
    f = lambda v: curve[0] + curve[1] * v + curve[2] * v * v  # noqa: E731
    assert (a + b * 0.63) ** 2 == pytest.approx(f(0.63), rel=1e-12)
    v = np.linspace(0.4, 0.8, 41)
    assert np.max(np.abs((a + b * v) ** 2 / f(v) - 1)) < 0.03  # measured 2.9 % (at 0.8)
    # beta is the least-squares slope: perturbing it raises the weighted residual
    cost = lambda bb: np.sum(((np.sqrt(f(v)) - math.sqrt(f(0.63))) - bb * (v - 0.63)) ** 2 / f(v))  # noqa: E731
    assert cost(b) < min(cost(b * 1.01), cost(b * 0.99))
    with pytest.raises(ValueError, match="not positive"):
        sysid.square_curve((-0.01, 0.0, 0.01), 0.5, 0.0, 1.0)


def replayed(fit, window):
    """The window flown through the engine with fit.params; checks that the engine computes the same
    equations as fit.engine_model, and returns (RMS, R^2) per axis of its angular accelerations against
    the measured ones (both filtered) and the largest thrust difference to fit.model."""
    raw = sysid.replay(fit.params, window, trim=0.0)
    dt = float(np.median(np.diff(raw.t)))
    v = sysid.lagged(raw.commands, dt, fit.tau_m)
    q, em = fit.params, fit.engine_model
    # The same equations: speeds (the lag on the speed is the lag on the command), thrust, torques.
    np.testing.assert_allclose(raw.speeds, q.motor_offset + q.motor_gain * v, rtol=1e-9)
    np.testing.assert_allclose(raw.thrust, em.thrust(v).sum(axis=1), rtol=1e-9)
    I = np.asarray(fit.inertia)
    expect = (em.torque(v) - np.cross(raw.rates, raw.rates * I)) / I
    np.testing.assert_allclose(raw.angular_acceleration, expect, rtol=1e-8, atol=1e-8 * np.abs(expect).max())
    rp = sysid.replay(fit.params, window)
    _, meas, pred = em.angular_acceleration(window)
    np.testing.assert_allclose(rp.predicted, pred, rtol=0, atol=1e-8 * np.abs(pred).max())
    np.testing.assert_allclose(rp.measured, meas, rtol=0, atol=1e-9)
    free = fit.model.thrust(v).sum(axis=1)
    err = rp.predicted - rp.measured
    r2 = 1 - np.sum(err ** 2, axis=0) / np.sum((rp.measured - rp.measured.mean(axis=0)) ** 2, axis=0)
    return np.sqrt(np.mean(err ** 2, axis=0)), r2, float(np.max(np.abs(raw.thrust / free - 1)))


def test_synthetic_replay_flies_the_identification(synthetic):
    p, log, fit = synthetic
    rms, r2, dthrust = replayed(fit, log.window(8, 16))
    assert (r2[:2] > 0.9).all(), r2
    assert dthrust < 0.01


@needs_data
def test_crazyflie_replay_through_the_engine_matches_the_held_out_fit(crazyflie):
    p, l10, l15, fit = crazyflie
    rms, r2, dthrust = replayed(fit, l15.window(75, 90))  # held out of the roll/pitch fit
    # docs/sysid.md, "The identified vehicle flies": the engine's held-out angular accelerations.
    np.testing.assert_allclose(rms, (15.25, 20.33, 1.56), rtol=0.05)  # RMS p', q', r' [rad/s^2]
    assert (r2[:2] > 0.75).all(), r2  # measured 0.84, 0.79 (0.11 in yaw)
    assert dthrust < 0.06  # the square vs the free curve on these commands: measured 4.5 %


def fleet_replay(fit, window, n=6, seed=0):
    """The window's commands flown by the batch engine (quadcopter.rollout, the motored quaternion model)
    for the identified vehicle and n - 1 others with its lag varied by up to 25 % and its command gain by 10 %
    (domain randomisation around the fit). Drone 0's rotor speeds must be sysid.replay's (simulate's)."""
    raw = sysid.replay(fit.params, window, trim=0.0)
    dt = float(np.median(np.diff(raw.t)))
    model = qc.NewtonEulerQuaternion(fit.params, motors=True)
    x0 = np.asarray(model.hover_state(position=(0.0, 0.0, 1.0)), dtype=float)
    x0[10:13] = raw.rates[0]
    x0[13:17] = raw.speeds[0]
    rng = np.random.default_rng(seed)
    q = fit.params
    params = [q] + [q.replace(tau_m=q.tau_m * rng.uniform(0.75, 1.25), motor_gain=q.motor_gain * rng.uniform(0.9, 1.1))
                    for _ in range(n - 1)]
    u = np.repeat(raw.commands[:-1, None, :], n, axis=1)  # step k holds sample k's command, as replay's Schedule
    res = qc.rollout(np.tile(x0, (n, 1)), u, dt, len(raw.t) - 1, model=model, params=params, record_every=1)
    assert res.ok
    np.testing.assert_allclose(res.recorded[:, 0, 13:17], raw.speeds, rtol=1e-12)
    return raw, res.recorded[:, :, 13:17], params


def test_synthetic_identified_vehicle_flies_in_the_batch_engine(synthetic):
    p, log, fit = synthetic
    raw, speeds, params = fleet_replay(fit, log.window(8, 10))
    # each randomised drone flies its own lag and gain: every one's rotor speeds depart from drone 0's
    spread = np.abs(speeds[:, 1:] - speeds[:, :1]).max(axis=(0, 2))
    assert (spread > 1.0).all(), spread


@needs_data
def test_crazyflie_identified_vehicle_flies_in_the_batch_engine(crazyflie):
    p, l10, l15, fit = crazyflie
    fleet_replay(fit, l15.window(75, 80))


@needs_data
def test_crazyflie_hub_offset_46_mm_not_the_data_readme_s_28_mm_along_the_axes(crazyflie):
    """Erratum ES2 (docs/errata.md): the logs give l / Ixx only, so the hub offset is decided by the vehicle:
    the Crazyflie 2.x frame is 92 mm motor to motor on the diagonal (firmware armLength 0.046 m, Förster's
    L = 46 mm), not 28 mm along x and y (39.6 mm). The independent check is Förster's measured inertia of
    that frame (16.57, 16.66) e-6 kg m^2: 46 mm lands within 10 % of it on both axes, 28 mm does not."""
    p, l10, l15, fit = crazyflie
    short = sysid.identify(p.replace(l=0.028 * math.sqrt(2.0)), thrust=[l10.window(35, 65)],
                           roll_pitch=[l15.window(55, 75)], bootstrap=0)
    foerster = np.asarray(sysid.FOERSTER_2015["inertia"][:2])
    ours, theirs = np.asarray(fit.inertia[:2]), np.asarray(short.inertia[:2])
    np.testing.assert_allclose(theirs / ours, 0.028 * math.sqrt(2.0) / 0.046, rtol=1e-6)  # Ixx, Iyy scale with l
    assert (np.abs(ours / foerster - 1) < 0.10).all(), ours          # measured -8.9 %, +1.5 %
    assert (np.abs(theirs / foerster - 1) > 0.12).all(), theirs      # measured -21.6 %, -12.6 %
