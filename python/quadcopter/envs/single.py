"""``QuadcopterEnv``: one drone as a ``gymnasium.Env`` (the shared core at N = 1)."""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import fields, replace
from typing import Any, Optional

import gymnasium as gym
import numpy as np

from ._common import EnvConfig, Randomization, Reward, Task, EnvCore, checked_seed, observation_bounds



def make_config(task: Task, *, randomization: Optional[Randomization] = None, reward: Optional[Reward] = None,
                episode_seconds: Optional[float] = None, reference: Optional[str] = None,
                **settings: Any) -> EnvConfig:
    """The EnvConfig of the environments' keywords (shared by the single and the vector env): the
    task's episode_seconds and reference, and any EnvConfig field (action, rotation, control_hz,
    physics_hz, params, thrust_to_weight, max_rates, rate_gains, physics_dtype, motors)."""
    if isinstance(task, Mapping):
        task = Task(**task)
    elif not isinstance(task, Task):
        raise TypeError(f"task must be a Task or a mapping of its fields, got {type(task).__name__}")
    if episode_seconds is not None:
        task = replace(task, episode_seconds=episode_seconds)
    if reference is not None:
        task = replace(task, reference=reference)
    known = {f.name for f in fields(EnvConfig)} - {"task", "randomization", "reward"}
    unknown = sorted(set(settings) - known)
    if unknown:
        raise TypeError(f"unknown keyword {unknown[0]!r}; the keywords are {sorted(known)}, task, randomization, "
                        "reward, episode_seconds, reference")
    # EnvConfig converts and checks every value, naming the keyword.
    return EnvConfig(task=task, randomization=Randomization() if randomization is None else randomization,
                     reward=Reward() if reward is None else reward, **settings)


def spaces(config: EnvConfig):
    """(observation_space, action_space) of one environment: Box(-high, high, (D,)) float32
    (``observation_bounds``) and Box(-1, 1, (4,)) float32."""
    high = observation_bounds(config)
    obs = gym.spaces.Box(-high, high, dtype=np.float32)
    act = gym.spaces.Box(-1.0, 1.0, (4,), dtype=np.float32)
    return obs, act


class QuadcopterEnv(gym.Env):
    """A quadrotor (``NewtonEulerQuaternion``, RK4) as a Gymnasium environment.

    Made by ``gymnasium.make("quadcopter/Hover-v0")`` (or ``Waypoint-v0``, ``Track-v0``) with the
    keywords below; docs/envs.md describes observations, actions, rewards and episode ends.

    Parameters
    ----------
    task : Task
        What to fly (the registered ids set it).
    action : {'rotor_speeds', 'ctbr'}
        ``rotor_speeds``: a in [-1, 1]^4 -> omega_i = (a_i + 1) / 2 * omega_max. ``ctbr``: collective
        thrust (a_0 + 1) / 2 * 4 k omega_max^2 [N] and body rates a_1..3 * max_rates [rad/s], flown by
        the C++ rate loop at the physics rate (``qc.rollout(ctbr=...)``). Actions outside [-1, 1] are
        clipped; a wrong shape or a non-finite entry is a ValueError. With ``motors``, ``rotor_speeds``
        is the motors' command: u_i = (a_i + 1) / 2 for a drone with a command map (``Params.motor_gain
        > 0``, e.g. ``quadcopter.sysid``'s identified vehicle), else the commanded speed as above.
    rotation : {'quaternion', 'matrix'}
        Attitude in the observation: qw qx qy qz, or the 9 entries of R_WB row by row.
    control_hz, physics_hz : float
        Action rate and RK4 rate (physics_hz / control_hz a whole number; default 100 Hz over 1 kHz).
    params : Params or mapping, optional
        The nominal drone (default ``Params()``; a mapping such as ``{"Ixx": 0.01}`` sets those
        fields of ``Params()``, any other key is a ``TypeError``); an unbounded ``omega_max`` is set so that the
        thrust-to-weight ratio is ``thrust_to_weight``.
    max_rates, rate_gains : 3 floats
        CTBR only: the body rates [rad/s] at |a| = 1 (default 10, 10, 5) and the rate loop's gains
        k_w [1/s] (default: the C++ rate law's, 20, 20, 10).
    randomization : Randomization, optional
        Per-episode spreads of mass, inertia, motor constants, motor lag (``motors`` only) and wind
        (default none).
    reward : Reward, optional
        Reward weights.
    episode_seconds : float, optional
        Time limit (default: the task's).
    reference : str, optional
        Replaces the task's reference (Track-v0: ``'figure-eight'``, the default, or ``'random'``).
    physics_dtype : {'float64', 'float32'}
        Precision of the state and the RK4 steps (float32: 8 drones per SIMD lane vector instead of
        4, about 1.7x faster physics; the observation is float32 either way).
    motors : bool
        First-order motors (``NewtonEulerQuaternion(params, motors=True)``: the lag ``tau_m`` and the
        command map of ``params``; the state gains the rotor speeds w1..w4, at hover at every reset).
        The observation is unchanged. Default False.
    render_mode : {'rgb_array'}, optional
        ``render()`` returns an (H, W, 3) uint8 frame: a matplotlib 3-D view of the drone and its path.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}

    def __init__(self, task: Optional[Task] = None, *, render_mode: Optional[str] = None, **keywords: Any):
        self.config = make_config(task or Task(), **keywords)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}")
        self.render_mode = render_mode
        self._core = EnvCore(self.config, 1)
        self.observation_space, self.action_space = spaces(self.config)
        self._needs_reset = True
        self._path: list = []
        self._renderer = None

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Start an episode; ``seed`` (an integer >= 0) reseeds ``np_random`` (the episode's only source
        of randomness)."""
        super().reset(seed=checked_seed("seed", seed))
        self._core.reset([0], [self.np_random])
        self._needs_reset = False
        self._path = [self._core.x[0, 0:3].copy()]
        obs, info = self._core.observe()
        return obs[0], info_row(info, 0)

    def step(self, action):
        """One action: ``physics_hz / control_hz`` RK4 steps. Returns (obs, reward, terminated,
        truncated, info); after the episode ended, ``gymnasium.error.ResetNeeded`` until reset()."""
        if self._needs_reset:
            raise gym.error.ResetNeeded("step() called before reset() or after the episode ended "
                                        "(terminated or truncated): call reset() first")
        a = self._core.check_actions(action, (4,))[None, :]
        obs, reward, terminated, truncated, info = self._core.step(a)
        self._needs_reset = bool(terminated[0] or truncated[0])
        self._path.append(self._core.x[0, 0:3].copy())
        return (obs[0], float(reward[0]), bool(terminated[0]), bool(truncated[0]),
                info_row(info, 0))

    @property
    def state(self) -> np.ndarray:
        """The drone's state (x y z vx vy vz qw qx qy qz p q r, then w1..w4 with motors), a copy."""
        return self._core.x[0].copy()

    @property
    def drone_params(self):
        """This episode's (randomised) Params."""
        return self._core.drone_params(0)

    def reference(self) -> tuple:
        """The reference position and velocity [m, m/s] at the current time."""
        p, v = self._core.reference()
        return p[0], v[0]

    def render(self):
        """An (H, W, 3) uint8 frame with render_mode='rgb_array'; None otherwise."""
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            from .render import Renderer
            self._renderer = Renderer(self.config.task)
        curve = None
        if self._core.moving:  # the episode's reference curve, env 0 evaluated at 200 times
            t = np.linspace(0.0, self.config.task.episode_seconds, 200)
            curve = self._core.reference(np.zeros(t.size, dtype=np.int64), t)[0]
        return self._renderer.frame(self._core.x[0], np.asarray(self._path), self.reference()[0],
                                    self._core.steps[0] / self.config.control_hz, curve)

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


def info_row(info: dict, i: int) -> dict:
    """Env i's info as a single env gives it: each key's value for that env as a Python bool or float."""
    return {k: bool(v[i]) if isinstance(v[i], (bool, np.bool_)) else float(v[i]) for k, v in info.items()}
