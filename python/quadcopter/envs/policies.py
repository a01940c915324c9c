"""Model-based policies for the environments: baselines, and a check that the tasks can be flown.

They read the observation only (plus the nominal drone the environment was built with), as a
learned policy would, and need ``action='rotor_speeds'`` and ``rotation='quaternion'``.
"""
from __future__ import annotations

from typing import Optional

import numpy as np

from .._core import (FlatReference, NewtonEuler, NewtonEulerQuaternion, Se3Controller, design_hover_lqr,
                     quaternion_to_euler_state)
from ._common import nominal_params


class _ObservationPolicy:
    """Rotor speeds from the observed state and reference, scaled to the normalised action."""

    def __init__(self, env):
        config = env.unwrapped.config
        if config.action != "rotor_speeds" or config.rotation != "quaternion":
            raise ValueError(f"{type(self).__name__} needs action='rotor_speeds' and rotation='quaternion', got "
                             f"action={config.action!r}, rotation={config.rotation!r}")
        self.params = nominal_params(config)
        self.omega_max = self.params.omega_max
        # The action that commands rotor speeds omega: omega / omega_max, or with motors the motors'
        # command of those speeds (the C++ command map, WithMotors::command_for_speeds), which is a
        # normalised command in [0, 1] when the drone has a command map.
        motored = NewtonEulerQuaternion(self.params, motors=True) if config.motors else None
        self._command = None if motored is None else motored.command_for_speeds
        self._scale = 1.0 if motored is not None and motored.commands_normalised else self.omega_max

    def _rotor_speeds(self, x13: np.ndarray, ref_pos: np.ndarray, ref_vel: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def __call__(self, obs, env=None) -> np.ndarray:
        """Action(s) for one observation (D,) or a batch (N, D)."""
        obs = np.asarray(obs, dtype=np.float64)
        batch = obs.reshape(-1, obs.shape[-1])
        out = np.empty((batch.shape[0], 4), dtype=np.float32)
        for i, o in enumerate(batch):
            x13 = o[0:13].copy()  # x y z vx vy vz qw qx qy qz p q r, as the observation's first entries
            x13[6:10] /= np.linalg.norm(x13[6:10])  # float32 rounding of the observed quaternion
            omega = self._rotor_speeds(x13, o[0:3] + o[13:16], o[3:6] + o[16:19])
            command = np.asarray(omega if self._command is None else self._command(omega))
            out[i] = 2.0 * command / self._scale - 1.0
        return out.reshape(obs.shape[:-1] + (4,))


class LqrPolicy(_ObservationPolicy):
    """The hover LQR (``design_hover_lqr`` on the nominal ``NewtonEuler``) as a rotor-speed policy.

    The law ``omega = omega_h - K (x - x_ref)`` (clipped to [0, omega_max]) acts on the state relative
    to the observed reference (position and velocity), so it holds a hover point or follows a slow
    reference (it lags a fast one: no feed-forward).

    Parameters
    ----------
    env : gymnasium.Env or gymnasium.vector.VectorEnv
        A quadcopter environment (wrapped or not).
    Q, R : array_like, optional
        LQR weights (12 x 12, 4 x 4); default ``Q = diag(10, 10, 10, 1, 1, 1, 10, 10, 10, 1, 1, 1)``
        (positions and angles over velocities and rates) and ``R = 1e-3 I`` (rotor speeds in rad/s).
    """

    def __init__(self, env, Q: Optional[np.ndarray] = None, R: Optional[np.ndarray] = None):
        super().__init__(env)
        Q = np.diag([10.0] * 3 + [1.0] * 3 + [10.0] * 3 + [1.0] * 3) if Q is None else Q
        R = 1e-3 * np.eye(4) if R is None else R
        self.controller, _, _ = design_hover_lqr(NewtonEuler(self.params), Q, R)

    def _rotor_speeds(self, x13, ref_pos, ref_vel):
        rel = x13.copy()
        rel[0:3] -= ref_pos
        rel[3:6] -= ref_vel
        return self.controller(0.0, quaternion_to_euler_state(rel))


class _ObservedReference(FlatReference):
    """The reference the observation gives: position and velocity (higher derivatives zero)."""

    def __init__(self):
        super().__init__()
        self.pos = np.zeros(3)
        self.vel = np.zeros(3)

    def at(self, t):
        return {"pos": self.pos, "vel": self.vel}


class Se3Policy(_ObservationPolicy):
    """The SE(3) geometric tracking controller (``Se3Controller``, Lee et al. 2010) as a policy.

    Its reference at every call is the observed reference point and velocity (no acceleration:
    the observation does not carry it), so it tracks the moving tasks better than ``LqrPolicy``.

    Parameters
    ----------
    env : gymnasium.Env or gymnasium.vector.VectorEnv
        A quadcopter environment (wrapped or not).
    gains : Se3Gains, optional
        Default: the controller's (RotorPy's).
    """

    def __init__(self, env, gains=None):
        super().__init__(env)
        self._reference = _ObservedReference()
        args = () if gains is None else (gains,)
        self.controller = Se3Controller(self.params, self._reference, *args)

    def _rotor_speeds(self, x13, ref_pos, ref_vel):
        self._reference.pos, self._reference.vel = ref_pos, ref_vel
        # The bound Se3Controller takes the 12-state from Python (it reads R_WB from it; no
        # singularity is met while tracking).
        return self.controller(0.0, quaternion_to_euler_state(x13))
