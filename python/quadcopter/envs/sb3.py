"""Stable-Baselines3's ``VecEnv`` over the C++ vector environment: N drones, one C++ call a step.

>>> import quadcopter.envs.sb3 as qsb3                                  # doctest: +SKIP
>>> venv = qsb3.VecEnv("quadcopter/Hover-v0", num_envs=64, seed=0)      # doctest: +SKIP
>>> model = stable_baselines3.PPO("MlpPolicy", venv).learn(100_000)     # doctest: +SKIP

SB3 accepts a ``gymnasium.Env`` (wrapped into its ``DummyVecEnv``, one Python env per drone) or its own
``VecEnv``; this is the second, with SB3's semantics: ``reset()`` returns the observations only,
``step`` resets a finished env at once and returns its new episode's first observation, the last one in
``infos[i]["terminal_observation"]`` and ``infos[i]["TimeLimit.truncated"]`` (every step: truncated, not
terminated). It equals ``DummyVecEnv`` over single ``QuadcopterEnv`` s with the same seeds (env i
seeded ``seed + i``), step for step (tests/python/test_envs_sb3.py). Needs stable-baselines3 (and so
torch): ``pip install stable-baselines3``; not imported by ``quadcopter.envs``.
"""
from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np

try:
    from stable_baselines3.common.vec_env.base_vec_env import VecEnv as _SB3VecEnv
except ImportError as e:  # pragma: no cover - the tests skip without stable-baselines3
    raise ImportError("quadcopter.envs.sb3 needs stable-baselines3 (pip install stable-baselines3)") from e

from ._common import EnvCore, Task, seeds_for
from .single import info_row, make_config, spaces
from .vector import checked_num_envs, reseed

__all__ = ["VecEnv"]


class VecEnv(_SB3VecEnv):
    """``num_envs`` quadrotor environments as one SB3 ``VecEnv``.

    Parameters
    ----------
    env_id : str, optional
        A registered id (``quadcopter/Hover-v0``, ``Waypoint-v0``, ``Track-v0``): its task. Or pass ``task``.
    num_envs : int
        Environments, >= 1.
    task : quadcopter.envs.Task, optional
        The task (instead of ``env_id``).
    seed : int, optional
        Env i's generator is seeded with ``seed + i`` at the first reset (SB3's ``seed()`` does the same
        for the next reset).
    **keywords
        The keywords of ``QuadcopterEnv`` (``action="ctbr"``, ``randomization=...``, ...); no rendering.
    """

    def __init__(self, env_id: Optional[str] = None, num_envs: int = 1, *, task: Optional[Task] = None,
                 seed: Optional[int] = None, **keywords: Any):
        num_envs = checked_num_envs(num_envs)
        if (env_id is None) == (task is None):
            raise ValueError("give one of env_id (a registered quadcopter/... id) and task")
        if env_id is not None:
            from . import TASKS  # the registered tasks (quadcopter.envs imports this module only on request)

            if env_id not in TASKS:
                raise ValueError(f"unknown env_id {env_id!r}; the registered ones: {', '.join(TASKS)}")
            task = TASKS[env_id]
        if "render_mode" in keywords:
            raise ValueError("quadcopter.envs.sb3.VecEnv does not render; render a single QuadcopterEnv")
        self.config = make_config(task, **keywords)
        self._core = EnvCore(self.config, num_envs)
        observation_space, action_space = spaces(self.config)
        self.render_mode = None  # SB3's __init__ asks every env's (get_attr)
        super().__init__(num_envs, observation_space, action_space)
        self._rngs: list = [None] * self.num_envs
        self._actions: Optional[np.ndarray] = None
        if seed is not None:
            self.seed(seed)

    # ---- SB3's VecEnv interface ----
    def reset(self) -> np.ndarray:
        """Every env's new episode (the seeds of ``seed()``, then each env's own generator): observations."""
        reseed(self._rngs, self._seeds, range(self.num_envs))
        self._core.reset(np.arange(self.num_envs), self._rngs)
        self._reset_seeds()
        self._reset_options()
        obs, info = self._core.observe()
        self.reset_infos = [info_row(info, i) for i in range(self.num_envs)]
        return obs.copy()

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = self._core.check_actions(actions, (self.num_envs, 4))

    def step_wait(self):
        """(obs, rewards, dones, infos): a finished env is reset at once (SB3's convention)."""
        if self._actions is None:
            raise RuntimeError("step_wait() without step_async(actions)")
        a, self._actions = self._actions, None
        obs, reward, terminated, truncated, info = self._core.step(a)
        obs, dones = obs.copy(), terminated | truncated
        infos = [info_row(info, i) for i in range(self.num_envs)]
        for i in range(self.num_envs):  # every env every step, as DummyVecEnv
            infos[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
        rows = np.flatnonzero(dones)
        if rows.size:
            for i in rows:
                infos[i]["terminal_observation"] = obs[i].copy()
            self._core.reset(rows, [self._rngs[i] for i in rows])
            first, first_info = self._core.observe()
            obs[rows] = first[rows]
            for i in rows:
                self.reset_infos[i] = info_row(first_info, i)
        return obs, reward.astype(np.float32), dones, infos

    def close(self) -> None:
        pass

    def seed(self, seed: Optional[int] = None) -> Sequence[Optional[int]]:
        """Seeds for the next ``reset()``: env i gets ``seed + i`` (None: fresh entropy)."""
        seeds = seeds_for(seed, self.num_envs)
        self._seeds = list(seeds)
        return self._seeds

    def get_attr(self, attr_name: str, indices=None) -> list:
        return [getattr(self, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        raise AttributeError(f"quadcopter.envs.sb3.VecEnv: the envs share one configuration; {attr_name!r} "
                             "cannot be set per env (make a new VecEnv)")

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list:
        fn = getattr(self, method_name)
        return [fn(*method_args, **method_kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class: type, indices=None) -> list:
        return [False for _ in self._get_indices(indices)]  # no gymnasium wrappers inside

    def get_images(self) -> Sequence[Optional[np.ndarray]]:
        return [None] * self.num_envs

    @property
    def states(self) -> np.ndarray:
        """Every drone's state, (num_envs, 13) (17 with motors: w1..w4 last), a copy."""
        return self._core.x.copy()
