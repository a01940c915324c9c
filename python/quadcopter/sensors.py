"""Sensors for software-in-the-loop tests: ``Imu`` (accelerometer: specific force, gyroscope: body
rates, both body frame), ``Position`` (position and velocity, world frame, with latency) and
``Magnetometer`` (the Earth's field in the body frame: the heading), seeded and reproducible. The C++
classes are ``quadcopter::sensors::Imu``, ``PositionSensor`` and ``Magnetometer``
(include/quadcopter/sensors/sensors.hpp); docs/sensors.md has the noise models and their tests.

Each sensor reads a run at its own rate: ``imu.sample(model, trajectory)``,
``position.sample(trajectory)`` and ``magnetometer.sample(model, trajectory)`` return the readings at
times ``k / rate`` (the trajectory must hold a sample at each: record at a step that divides the
sensor's period). ``measure(...)`` gives the next readings of truths you supply, as flight software
would.

``ComplementaryEstimator`` fuses them (Mahony's attitude filter with gyro-bias estimation, strapdown
translation pulled by the position sensor, the heading by the magnetometer);
``SensedController(model, controller, imu, position, magnetometer=...)`` flies a controller on its
estimate instead of the truth (simulate it with ``control_dt = imu.period``).
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ._core import ComplementaryEstimator, SensedController
from ._core import Imu as _Imu
from ._core import Magnetometer as _Magnetometer
from ._core import PositionSensor as _PositionSensor
from ._core import MODEL_REGISTRY, _attitude_truth, _imu_truth

__all__ = ["ComplementaryEstimator", "Imu", "ImuSamples", "Magnetometer", "MagnetometerSamples", "Position",
           "PositionSamples", "SensedController"]


class ImuSamples(NamedTuple):
    """IMU readings at times ``t`` (n,) [s]: ``accel`` (n, 3) [m/s^2] and ``gyro`` (n, 3) [rad/s]."""

    t: np.ndarray
    accel: np.ndarray
    gyro: np.ndarray


class PositionSamples(NamedTuple):
    """Readings at times ``t`` (n,) [s] of the truth of ``t_measured = t - latency``: ``position``
    (n, 3) [m] and ``velocity`` (n, 3) [m/s], world frame (the first readings, before the sensor has
    seen ``t - latency``, are left out)."""

    t: np.ndarray
    t_measured: np.ndarray
    position: np.ndarray
    velocity: np.ndarray


class MagnetometerSamples(NamedTuple):
    """Magnetometer readings at times ``t`` (n,) [s]: ``field`` (n, 3) [gauss], body frame."""

    t: np.ndarray
    field: np.ndarray


def _sample_indices(trajectory, rate: float) -> np.ndarray:
    """The indices of the trajectory's samples at k / rate; ValueError when there are none."""
    t = np.asarray(trajectory.t, dtype=float)
    if t.ndim != 1 or t.size < 1:
        raise ValueError("the trajectory has no samples")
    if not np.isfinite(t).all() or (t.size > 1 and not (np.diff(t) > 0).all()):
        raise ValueError("the trajectory's times must be finite and increasing")
    period = 1.0 / rate
    spacing = np.min(np.diff(t)) if t.size > 1 else np.inf
    if t.size > 1 and period < spacing * (1.0 - 1e-9):
        raise ValueError(
            f"the sensor samples at {rate:g} Hz, above the trajectory's {1.0 / spacing:g} Hz: record the run at "
            f"a step that divides the sensor's period {period:g} s"
        )
    times = np.arange(0, int(np.floor(t[-1] / period + 1e-9)) + 1) * period
    idx = np.clip(np.searchsorted(t, times - 1e-9 * max(1.0, t[-1])), 0, t.size - 1)
    if np.max(np.abs(t[idx] - times)) > 1e-9 * max(1.0, t[-1]):
        raise ValueError(
            f"the trajectory has no sample at some multiple of the sensor's period {period:g} s: record the run "
            "at a step that divides it (dt = period / k, record_every = 1)"
        )
    return idx


# The models the sensors read (C++: a rigid body whose state holds the attitude and the body rates), from
# the model registry.
_READ = tuple(e["cls"] for e in MODEL_REGISTRY if e["sensors"])
_READ_ROOTS = " or ".join(dict.fromkeys(e["root"].__name__ for e in MODEL_REGISTRY if e["sensors"]))


def _truth(fn, model, *args):
    """A sensor's truth from ``model``; ValueError naming the model for one the sensors do not read."""
    if not isinstance(model, _READ):
        why = (": its last three states are Euler-angle rates, not body rates; fly NewtonEuler (the same motion, "
               "to_newton_euler_state converts a state)") if type(model).__name__ == "EulerLagrange" else ""
        raise ValueError(f"the sensors read {_READ_ROOTS} models (with motors or wind), "
                         f"not a {type(model).__name__}{why}")
    return fn(model, *args)


class Imu(_Imu):
    __doc__ = _Imu.__doc__

    def sample(self, model, trajectory) -> ImuSamples:
        """The readings of a run of ``model`` at times ``k / rate`` (continuing this IMU's sequence:
        ``reset()`` first to start it again). The truth is the model's own: ``f_B = R_WB^T (v_W_dot +
        g e3)`` from its derivative at the recorded state and input."""
        idx = _sample_indices(trajectory, self.rate)
        t, x, u = trajectory.t[idx], trajectory.x[idx], trajectory.u[idx]
        f_B, w_B = _truth(_imu_truth, model, t, x, u)
        accel, gyro = self.measure(f_B, w_B)
        return ImuSamples(t, accel, gyro)


class Position(_PositionSensor):
    __doc__ = _PositionSensor.__doc__

    def sample(self, trajectory) -> PositionSamples:
        """The readings of a run at times ``k / rate`` (continuing this sensor's history)."""
        idx = _sample_indices(trajectory, self.rate)
        t, x = trajectory.t[idx], trajectory.x[idx]
        out = self.measure(t, x[:, 0:3], x[:, 3:6])
        ok = ~np.isnan(out[:, 0])
        return PositionSamples(t[ok], out[ok, 0], out[ok, 1:4], out[ok, 4:7])


class Magnetometer(_Magnetometer):
    __doc__ = _Magnetometer.__doc__

    def sample(self, model, trajectory) -> MagnetometerSamples:
        """The readings of a run of ``model`` at times ``k / rate`` (continuing this sensor's sequence),
        at the attitudes of its recorded states."""
        idx = _sample_indices(trajectory, self.rate)
        t = trajectory.t[idx]
        return MagnetometerSamples(t, np.atleast_2d(self.measure(_truth(_attitude_truth, model, trajectory.x[idx]))))
