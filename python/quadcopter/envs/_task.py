"""The task and the reward of ``quadcopter.envs`` (``Task``, ``Reward``): what an environment asks of
the drone. Their defaults are C++'s (include/quadcopter/batch/env.hpp: EnvSpec), which steps the
environments."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import finite as _finite, finite_vector as _finite_vector
from .._core import _ENV_DEFAULTS

REFERENCES = ("hover", "waypoint", "figure-eight", "random")
_D = _ENV_DEFAULTS
#: Sinusoids per axis of a reference: pos = c + sum_k A_k sin(w_k t + phi_k).
TERMS = _D["terms"]


@dataclass(frozen=True)
class Task:
    """What an environment asks of the drone; the registered ids differ only in this.

    Attributes
    ----------
    reference : {'hover', 'waypoint', 'figure-eight', 'random'}
        Hover holds ``home``; waypoint flies to a goal drawn uniformly in ``goal_low``..``goal_high``;
        figure-eight tracks ``LemniscateReference(home, a, b, period)``'s curve; random tracks a
        smooth random curve (per axis two sinusoids, any smooth curve being differentially flat).
    episode_seconds : float
        Time limit: the episode is truncated after ``episode_seconds * control_hz`` actions.
    home : tuple of 3 floats
        Hover point, centre of the figure-eight and of the random curves [m].
    start_noise : tuple of 4 floats
        Half-widths of the uniform start perturbation: position [m], velocity [m/s], roll, pitch
        and yaw [rad], body rates [rad/s]. Hover and waypoint start at rest at ``home``, the
        tracking tasks on the reference at t = 0 with its velocity.
    arena_low, arena_high : tuple of 3 floats
        The flight box [m]; leaving it terminates the episode (below ``arena_low[2]``: a crash).
    """

    reference: str = "hover"
    episode_seconds: float = 5.0
    home: tuple = (0.0, 0.0, 1.0)
    start_noise: tuple = (0.3, 0.2, 0.2, 0.2)
    arena_low: tuple = _D["arena_low"]
    arena_high: tuple = _D["arena_high"]
    goal_low: tuple = (-2.0, -2.0, 0.5)
    goal_high: tuple = (2.0, 2.0, 3.0)
    figure_eight: tuple = (1.5, 1.0, 8.0)  # a [m], b [m], period [s] of LemniscateReference
    random_amplitude: tuple = (1.0, 1.0, 0.3)  # per-axis bound of each sinusoid's amplitude [m]
    random_frequency: tuple = (0.05, 0.2)  # [Hz]

    def __post_init__(self):
        if self.reference not in REFERENCES:
            raise ValueError(f"reference must be one of {REFERENCES}, got {self.reference!r}")
        if not _finite("Task.episode_seconds", self.episode_seconds) > 0:
            raise ValueError(f"episode_seconds = {self.episode_seconds!r} must be finite and > 0")
        sizes = {"home": 3, "start_noise": 4, "arena_low": 3, "arena_high": 3, "goal_low": 3, "goal_high": 3,
                 "figure_eight": 3, "random_amplitude": 3, "random_frequency": 2}
        v = {name: _finite_vector(f"Task.{name}", getattr(self, name), n) for name, n in sizes.items()}
        for name, vec in v.items():
            object.__setattr__(self, name, vec)  # tuples of floats, whatever sequence was given
        lo, hi = np.array(v["arena_low"]), np.array(v["arena_high"])
        if not (lo < hi).all():
            raise ValueError(f"Task.arena_low {v['arena_low']} must be below arena_high {v['arena_high']} on "
                             f"every axis (an empty arena ends every episode at its first step)")
        home = np.array(v["home"])
        if not ((lo < home) & (home < hi)).all():
            raise ValueError(f"Task.home {v['home']} must be inside the arena {v['arena_low']}..{v['arena_high']}")
        if min(v["start_noise"]) < 0:
            raise ValueError(f"Task.start_noise must be >= 0, got {v['start_noise']}")
        glo, ghi = np.array(v["goal_low"]), np.array(v["goal_high"])
        if not ((lo < glo) & (glo <= ghi) & (ghi < hi)).all():
            raise ValueError(f"Task.goal_low..goal_high {v['goal_low']}..{v['goal_high']} must be a box "
                             f"(low <= high) inside the arena {v['arena_low']}..{v['arena_high']}")
        a, b, period = v["figure_eight"]
        if not (a >= 0 and b >= 0 and period > 0):
            raise ValueError(f"Task.figure_eight (a, b, period) must have a, b >= 0 [m] and period > 0 [s], "
                             f"got {v['figure_eight']}")
        f_lo, f_hi = v["random_frequency"]
        if not 0 < f_lo <= f_hi:
            raise ValueError(f"Task.random_frequency (low, high) must have 0 < low <= high [Hz], got "
                             f"{v['random_frequency']}")
        if min(v["random_amplitude"]) < 0:
            raise ValueError(f"Task.random_amplitude must be >= 0, got {v['random_amplitude']}")
        reach = {"figure-eight": np.array([a, b, 0.0]), "random": TERMS * np.array(v["random_amplitude"])}
        if self.reference in reach and not ((lo < home - reach[self.reference]) &
                                            (home + reach[self.reference] < hi)).all():
            raise ValueError(f"Task: the {self.reference} reference around home {v['home']} (up to "
                             f"{tuple(reach[self.reference])} away) leaves the arena {v['arena_low']}..{v['arena_high']}")


@dataclass(frozen=True)
class Reward:
    """Reward per action: ``exp(-|e_p| / position_scale) - velocity_weight |e_v| - rate_weight |w_B|``,
    and ``-crash_penalty`` instead on a terminating step (crash, out of bounds, diverged).

    ``e_p``, ``e_v`` are the reference's position and velocity minus the drone's, ``w_B`` the body
    rates. The first term is in (0, 1], so staying alive pays and ending an episode early never does.
    """

    position_scale: float = _D["position_scale"]
    velocity_weight: float = _D["velocity_weight"]
    rate_weight: float = _D["rate_weight"]
    crash_penalty: float = _D["crash_penalty"]

    def __post_init__(self):
        if not _finite("Reward.position_scale", self.position_scale) > 0:
            raise ValueError(f"Reward.position_scale must be > 0 [m], got {self.position_scale!r}")
        for name in ("velocity_weight", "rate_weight", "crash_penalty"):
            if not _finite(f"Reward.{name}", getattr(self, name)) >= 0:
                raise ValueError(f"Reward.{name} must be >= 0, got {getattr(self, name)!r}")
