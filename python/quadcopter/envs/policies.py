"""Model-based policies for the environments: baselines, and a check that the tasks can be flown.

They read the observation only (plus the nominal drone the environment was built with), as a
learned policy would.
"""
from __future__ import annotations

from typing import Optional

import numpy as np

from .._core import NewtonEuler, design_hover_lqr, quaternion_to_euler_state
from ._core import nominal_params


class LqrPolicy:
    """The hover LQR (``design_hover_lqr`` on the nominal ``NewtonEuler``) as a rotor-speed policy.

    The observation gives the state relative to the reference (position and velocity errors), so
    the LQR law ``omega = omega_h - K (x - x_ref)`` (clipped to [0, omega_max]) holds a hover point or
    follows a slow reference. Needs ``action='rotor_speeds'`` and ``rotation='quaternion'``.

    Parameters
    ----------
    env : gymnasium.Env or gymnasium.vector.VectorEnv
        A quadcopter environment (wrapped or not).
    Q, R : array_like, optional
        LQR weights (12 x 12, 4 x 4); default ``Q = diag(10, 10, 10, 1, 1, 1, 10, 10, 10, 1, 1, 1)``
        (positions and angles over velocities and rates) and ``R = 1e-3 I`` (rotor speeds in rad/s).
    """

    def __init__(self, env, Q: Optional[np.ndarray] = None, R: Optional[np.ndarray] = None):
        config = env.unwrapped.config
        if config.action != "rotor_speeds" or config.rotation != "quaternion":
            raise ValueError("LqrPolicy needs action='rotor_speeds' and rotation='quaternion', got "
                             f"action={config.action!r}, rotation={config.rotation!r}")
        params = nominal_params(config)
        self.omega_max = params.omega_max
        Q = np.diag([10.0] * 3 + [1.0] * 3 + [10.0] * 3 + [1.0] * 3) if Q is None else Q
        R = 1e-3 * np.eye(4) if R is None else R
        self.controller, _, _ = design_hover_lqr(NewtonEuler(params), Q, R)

    def __call__(self, obs, env=None) -> np.ndarray:
        """Action(s) for one observation (D,) or a batch (N, D)."""
        obs = np.asarray(obs, dtype=np.float64)
        batch = obs.reshape(-1, obs.shape[-1])
        out = np.empty((batch.shape[0], 4), dtype=np.float32)
        for i, o in enumerate(batch):
            x13 = o[0:13].copy()
            x13[0:6] = -o[13:19]  # position and velocity relative to the reference
            x13[6:10] /= np.linalg.norm(x13[6:10])  # float32 rounding of the observed quaternion
            omega = np.asarray(self.controller(0.0, quaternion_to_euler_state(x13)))
            out[i] = 2.0 * omega / self.omega_max - 1.0
        return out.reshape(obs.shape[:-1] + (4,))
