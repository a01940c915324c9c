"""Software in the loop (issue 14): the SE(3) controller holding hover on the *estimated* state
(IMU, motion capture and magnetometer fused by ``sensors.ComplementaryEstimator``) through Dryden
turbulence, the
same flight on the true state beside it, its figure and its claims (``make demo`` runs it as
``sil-turbulence``; docs/sensors.md).

>>> from quadcopter.papers import sil
>>> run = sil.run(t_final=2.0)
>>> run.sensed.status, run.truth.status
('success', 'success')
"""
from __future__ import annotations

import textwrap
from typing import NamedTuple, Tuple

import numpy as np

from .. import sensors, wind
from .._core import HoverReference, NewtonEulerQuaternion, Params, Se3Controller, quaternion_rotation_WB
from .._sim import Trajectory, simulate
from .claims import Claim

__all__ = ["NAME", "DESCRIPTION", "BOUNDS", "SilRun", "run", "measure", "plot"]

NAME = "sil-turbulence"
DESCRIPTION = "SE(3) hover on the estimated state (IMU + motion capture + magnetometer) through Dryden turbulence"
SET_POINT = (0.0, 0.0, 2.0)
#: About 1.5-3x what was measured when the scenario was written (20 s, the defaults below): 0.21 m,
#: 8 mm, 0.5 deg, a bias found to 1e-3 rad/s, the heading within 0.62 deg in the second half (1.12 deg
#: over the flight: the tilt estimate's error, 0.7 deg early on, leaks into the heading through the
#: field's inclination, about tan(66 deg) = 2.2 times; the seeds 1, 2, 5 give 0.46-0.75 deg).
BOUNDS = {"position": 0.35, "estimate": 0.02, "tilt_deg": 1.5, "bias": 0.005, "heading_deg": 1.5}
GYRO_BIAS = (0.01, -0.01, 0.005)


class SilRun(NamedTuple):
    sensed: Trajectory       # flown on the estimate
    truth: Trajectory        # the same flight on the true state
    t_est: np.ndarray        # (n,) the estimator's sample times
    estimate: np.ndarray     # (n, 13) its estimates
    gyro_bias: np.ndarray    # (3,) the estimator's gyro bias at the end
    wind_velocity: np.ndarray  # (len(sensed.t), 3) the wind along the flight [m/s]


def run(t_final: float = 20.0, seed: int = 3) -> SilRun:
    """Fly the scenario: turbulence of intensities (1.5, 1.0, 0.5) m/s, scales (40, 20, 5) m at 8 m/s;
    a 500 Hz IMU with a MEMS's noise and walk and a gyro bias of (0.01, -0.01, 0.005) rad/s; 100 Hz motion
    capture with 2 mm / 1 cm/s noise and 10 ms latency; a 50 Hz magnetometer with 5 mG noise (without it
    the z bias would turn the drone by 0.1 rad in 20 s)."""
    p = Params()
    turb = wind.Dryden(sigma=(1.5, 1.0, 0.5), scale=(40.0, 20.0, 5.0), airspeed=8.0, seed=seed, period=64.0)
    model = NewtonEulerQuaternion(p, wind=turb)
    x0 = model.hover_state(position=SET_POINT)
    hold = HoverReference(position=SET_POINT, yaw=0.0)
    imu = sensors.Imu(rate=500.0, accel_noise_density=2e-3, accel_bias_random_walk=3e-4, gyro_noise_density=1.7e-4,
                      gyro_bias_random_walk=2e-5, gyro_bias=GYRO_BIAS, seed=seed + 4)
    mocap = sensors.Position(rate=100.0, position_noise=2e-3, velocity_noise=1e-2, latency=0.01, seed=seed + 5)
    compass = sensors.Magnetometer(rate=50.0, noise=0.005, seed=seed + 6)
    sensed = sensors.SensedController(model, Se3Controller(p, hold), imu, mocap, magnetometer=compass)
    tr = simulate(model, x0, sensed, t_final=t_final, dt=1e-3, control_dt=imu.period)
    truth = simulate(model, x0, Se3Controller(p, hold), t_final=t_final, dt=1e-3, control_dt=imu.period)
    t_est, est = sensed.history()
    return SilRun(tr, truth, t_est, est, np.asarray(sensed.gyro_bias), turb.velocity(tr.t))


def _errors(r: SilRun):
    goal = np.asarray(SET_POINT)
    err = np.linalg.norm(r.sensed.x[:, :3] - goal, axis=1)
    err_truth = np.linalg.norm(r.truth.x[:, :3] - goal, axis=1)
    i = np.round(r.t_est / 1e-3).astype(int)
    est_err = np.linalg.norm(r.estimate[:, :3] - r.sensed.x[i, :3], axis=1)
    ze = np.array([quaternion_rotation_WB(q)[:, 2] for q in r.estimate[:, 6:10]])
    zt = np.array([quaternion_rotation_WB(q)[:, 2] for q in r.sensed.x[i, 6:10]])
    tilt = np.degrees(np.arccos(np.clip(np.sum(ze * zt, axis=1), -1.0, 1.0)))
    # The true heading (the set point's is 0): the body x axis's angle in the horizontal plane.
    xt = np.array([quaternion_rotation_WB(q)[:, 0] for q in r.sensed.x[i, 6:10]])
    heading = np.degrees(np.abs(np.arctan2(xt[:, 1], xt[:, 0])))
    return err, err_truth, est_err, tilt, heading


def measure(r: SilRun) -> Tuple[Claim, ...]:
    """The scenario's claims (this project's, with the bounds of BOUNDS)."""
    err, err_truth, est_err, tilt, heading = _errors(r)
    late = r.t_est >= r.t_est[-1] / 2
    b, src = BOUNDS, "own (software in the loop)"
    bias_err = float(np.linalg.norm(r.gyro_bias[:2] - np.asarray(GYRO_BIAS[:2])))
    return (
        Claim("holds hover on the estimate through turbulence", f"within {b['position']:g} m",
              f"max {err.max():.3f} m (on the truth: {err_truth.max():.3f} m)", float(err.max()),
              err.max() < b["position"], source=src),
        Claim("estimated position vs the truth", f"< {b['estimate'] * 1000:g} mm",
              f"max {est_err.max() * 1000:.1f} mm", float(est_err.max()), est_err.max() < b["estimate"], source=src),
        Claim("estimated tilt vs the truth, second half", f"< {b['tilt_deg']:g} deg", f"max {tilt[late].max():.2f} deg",
              float(tilt[late].max()), tilt[late].max() < b["tilt_deg"], source=src),
        Claim("gyro bias about x_B, y_B found in flight", f"within {b['bias']:g} rad/s",
              f"({r.gyro_bias[0]:+.4f}, {r.gyro_bias[1]:+.4f}) for (+0.01, -0.01)", bias_err, bias_err < b["bias"],
              source=src),
        Claim("heading held by the magnetometer despite a z gyro bias, second half", f"within {b['heading_deg']:g} deg",
              f"max {heading[late].max():.2f} deg ({heading.max():.2f} over the flight); z bias "
              f"{r.gyro_bias[2]:+.4f} for +0.005 rad/s", float(heading[late].max()), heading[late].max() < b["heading_deg"],
              source=src),
    )


def plot(r: SilRun, path=None):
    """Position error on the estimate and on the truth, the estimator's position and tilt errors, the
    wind; returns the matplotlib Figure (saved as PNG at 150 dpi to ``path`` if given)."""
    from matplotlib.figure import Figure

    err, err_truth, est_err, tilt, heading = _errors(r)
    fig = Figure(figsize=(8, 9), constrained_layout=True)
    ax = fig.subplots(3, 1, sharex=True)
    ax[0].plot(r.sensed.t, err * 100, label="flown on the estimate")
    ax[0].plot(r.truth.t, err_truth * 100, label="flown on the truth", alpha=0.8)
    ax[0].set_ylabel("distance from set point [cm]")
    ax[1].plot(r.t_est, est_err * 1000, label="position estimate error [mm]")
    ax[1].plot(r.t_est, tilt, label="tilt estimate error [deg]")
    ax[1].plot(r.t_est, heading, label="heading (set point 0) [deg]")
    ax[1].set_ylabel("estimator error")
    for i, n in enumerate(("u (x_W)", "v (y_W)", "w (z_W)")):
        ax[2].plot(r.sensed.t, r.wind_velocity[:, i], label=n)
    ax[2].set_ylabel("Dryden wind [m/s]")
    ax[2].set_xlabel("t [s]")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(loc="best", fontsize="small", ncol=3)
    fig.suptitle(textwrap.fill(DESCRIPTION, 60))
    if path is not None:
        fig.savefig(path, dpi=150)
    return fig
