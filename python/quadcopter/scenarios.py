"""The papers' experiments as runnable scenarios."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from . import _core
from ._sim import Trajectory, simulate

__all__ = ["Scenario", "luukkonen_open_loop", "get", "names"]


@dataclass
class Scenario:
    """A named experiment: model, initial state, rotor input and integration settings."""

    name: str
    description: str
    model: _core.NewtonEuler
    x0: np.ndarray
    omega: object
    t_final: float
    dt: float
    method: str = "rk4"

    def run(self, method: Optional[str] = None, dt: Optional[float] = None,
            t_final: Optional[float] = None, record_every: int = 1, *, rtol: Optional[float] = None,
            atol=None, **options) -> Trajectory:
        """Run with the scenario's settings, each overridable; ``dt`` is the step of a fixed-step
        method and the output interval of a variable-step one. ``rtol``, ``atol`` and ``options``
        (max_steps, t_eval, events, ...) go to :func:`quadcopter.simulate`."""
        return simulate(self.model, self.x0, self.omega,
                        t_final=self.t_final if t_final is None else t_final,
                        dt=self.dt if dt is None else dt,
                        method=self.method if method is None else method,
                        record_every=record_every, rtol=rtol, atol=atol, **options)


def luukkonen_open_loop(params: Optional[_core.Params] = None) -> Scenario:
    """Luukkonen (2011) section 3: open-loop climb, roll, pitch and yaw from hover, 2 s at 0.1 ms."""
    params = _core.Params() if params is None else params
    model = _core.NewtonEuler(params)
    return Scenario(
        name="luukkonen-open-loop",
        description="Luukkonen (2011) section 3: open-loop manoeuvre from hover (climb, roll, pitch, yaw)",
        model=model,
        x0=np.zeros(12),
        omega=_core.luukkonen_open_loop_schedule(params),
        t_final=2.0,
        dt=1e-4,
    )


_REGISTRY = {"luukkonen-open-loop": luukkonen_open_loop}


def names() -> tuple:
    return tuple(_REGISTRY)


def get(name: str, params: Optional[_core.Params] = None) -> Scenario:
    try:
        factory = _REGISTRY[name]
    except KeyError:
        raise ValueError(f"unknown scenario {name!r}; valid scenarios: {', '.join(_REGISTRY)}") from None
    return factory(params)
