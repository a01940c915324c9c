"""``QuadcopterVectorEnv``: N drones as one ``gymnasium.vector.VectorEnv``, stepped in one C++ call."""
from __future__ import annotations

from typing import Any, Optional

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from ._common import Task, EnvCore, seeds_for
from .single import make_config, spaces


class QuadcopterVectorEnv(gym.vector.VectorEnv):
    """N independent quadrotor environments; every action is one ``qc.rollout`` of all N drones.

    Made by ``gymnasium.make_vec("quadcopter/Hover-v0", num_envs=N, vectorization_mode=
    "vector_entry_point")``. Each step is one C++ call for all N (physics, observation, reward, ends). Takes the keywords of ``QuadcopterEnv`` (no rendering) and behaves as
    ``gymnasium.vector.SyncVectorEnv`` of N such environments with the same seeds: next-step
    autoreset (the step after an env terminated or was truncated resets it and returns its reset
    observation with reward 0, terminated and truncated False; its action is ignored), env i has its
    own generator (``reset(seed=s)`` seeds it with s + i, a list gives one seed per env), and infos
    carry every key of the single env with its ``_key`` mask.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs: int = 1, task: Optional[Task] = None, *, render_mode: Optional[str] = None,
                 **keywords: Any):
        num_envs = checked_num_envs(num_envs)
        if render_mode is not None:
            raise ValueError("QuadcopterVectorEnv does not render; render a single QuadcopterEnv "
                             "(gymnasium.make(..., render_mode='rgb_array'))")
        self.num_envs = int(num_envs)
        self.config = make_config(task or Task(), **keywords)
        self._core = EnvCore(self.config, self.num_envs)
        self.single_observation_space, self.single_action_space = spaces(self.config)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.render_mode = None
        self._rngs: list = [None] * self.num_envs
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._reset_done = False

    @property
    def np_random(self) -> tuple:
        """The per-env generators (as SyncVectorEnv.np_random)."""
        return tuple(self._rngs)

    def reset(self, *, seed=None, options: Optional[dict] = None):
        """Reset every env (or those of ``options['reset_mask']``, a bool array (num_envs,))."""
        seeds = seeds_for(seed, self.num_envs)
        mask = np.ones(self.num_envs, dtype=bool)
        if options is not None and "reset_mask" in options:
            mask = np.asarray(options["reset_mask"])
            if mask.dtype != np.bool_ or mask.shape != (self.num_envs,):
                raise ValueError(f"options['reset_mask'] must be a bool array of shape ({self.num_envs},)")
        rows = np.flatnonzero(mask)
        reseed(self._rngs, seeds, rows)
        self._core.reset(rows, [self._rngs[i] for i in rows])
        self._autoreset[mask] = False
        self._reset_done = True
        obs, info = self._core.observe()
        return obs, _with_masks(info, mask)

    def step(self, actions):
        """One action for every env; returns (obs, rewards, terminations, truncations, infos)."""
        if not self._reset_done:
            raise gym.error.ResetNeeded("step() called before reset(): call reset() first")
        a = self._core.check_actions(actions, (self.num_envs, 4))
        resetting = self._autoreset
        if resetting.any():
            rows = np.flatnonzero(resetting)
            self._core.reset(rows, [self._rngs[i] for i in rows])
        # Every env in one C++ call; the ones just reset are held: reset observation, reward 0, no flags.
        obs, reward, terminated, truncated, info = self._core.step(a, resetting)
        self._autoreset = terminated | truncated
        return obs, reward, terminated, truncated, _with_masks(info, None)

    @property
    def states(self) -> np.ndarray:
        """Every drone's state, (num_envs, 13) (17 with motors: w1..w4 last), a copy."""
        return self._core.x.copy()


def checked_num_envs(num_envs) -> int:
    """num_envs as an int >= 1 (ValueError otherwise)."""
    if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
        raise ValueError(f"num_envs must be an integer >= 1, got {num_envs!r}")
    return int(num_envs)


def reseed(rngs: list, seeds, rows) -> None:
    """Env i of ``rows`` gets a generator seeded with seeds[i] when that is given or it has none yet
    (Gymnasium's rule: a reset without a seed continues the env's generator)."""
    for i in rows:
        if seeds[i] is not None or rngs[i] is None:
            rngs[i], _ = seeding.np_random(seeds[i])


def _with_masks(info: dict, mask: Optional[np.ndarray]) -> dict:
    """Gymnasium's vector info layout: each key with a ``_key`` bool mask (rows not in `mask` zeroed)."""
    out = {}
    for k, v in info.items():
        out[k] = v if mask is None else np.where(mask, v, np.zeros_like(v))
        out["_" + k] = np.ones(len(v), dtype=bool) if mask is None else mask.copy()
    return out
