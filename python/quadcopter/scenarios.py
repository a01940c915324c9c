"""The papers' experiments as named scenarios: the C++ registry's own objects (``run_scenario``).

>>> import quadcopter as qc
>>> qc.scenarios.names()[:2]
('luukkonen-open-loop', 'luukkonen-pd')
>>> traj = qc.scenarios.get("luukkonen-pd").run()
"""
from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np

from . import _core
from ._sim import SimulationError, Trajectory, simulate

__all__ = ["Scenario", "get", "names", "run_in_cpp"]

_SPECS = {s["name"]: s for s in _core.SCENARIO_SPECS}


@dataclass
class Scenario:
    """A named experiment: model, initial state, input (a schedule or a controller) and settings.

    ``omega`` builds a fresh input every time it is read, so a controller with memory (the
    checkpoint flight's) starts afresh on every run.
    """

    name: str
    description: str
    model: object
    x0: np.ndarray
    make_input: Callable[[], object]
    t_final: float
    dt: float
    method: str = "rk4"
    control: str = "sampled"
    record_every: int = 1

    @property
    def omega(self):
        return self.make_input()

    def run(self, method: Optional[str] = None, dt: Optional[float] = None, t_final: Optional[float] = None,
            record_every: Optional[int] = None, *, rtol: Optional[float] = None, atol=None,
            control: Optional[str] = None, **options) -> Trajectory:
        """Run with the scenario's settings, each overridable; ``dt`` is the step of a fixed-step
        method and the output interval of a variable-step one. A scenario whose controller is
        continuous runs continuously with every method (the closed loop inside the right-hand side
        of rk45 and CVODE too); sampling it is explicit: ``control="sampled"``, or a ``control_dt``
        (which implies it). ``rtol``, ``atol`` and ``options`` (max_steps, t_eval, events,
        control_dt, ...) go to :func:`quadcopter.simulate`."""
        method = self.method if method is None else method
        if control is None:
            control = "sampled" if options.get("control_dt") else self.control
        return simulate(self.model, self.x0, self.omega,
                        t_final=self.t_final if t_final is None else t_final,
                        dt=self.dt if dt is None else dt, method=method,
                        record_every=self.record_every if record_every is None else record_every,
                        rtol=rtol, atol=atol, control=control, **options)


def _fresh_input(name: str, params: _core.Params):
    """A new input (schedule or controller) of scenario ``name`` on ``params``."""
    return _core._scenario_setup(name, params)[2]


def _build(name: str, params: _core.Params) -> Scenario:
    """The scenario from its one C++ definition (``quadcopter::scenario_specs``): its model, initial
    state and input come from ``_core._scenario_setup``, its settings from the spec. It pickles (the
    input factory is a ``functools.partial`` of a module function, the model pickles as its Params)."""
    s = _SPECS[name]
    model, x0, _ = _core._scenario_setup(name, params)
    return Scenario(name=name, description=s["description"], model=model, x0=np.asarray(x0, dtype=float),
                    make_input=functools.partial(_fresh_input, name, _core.Params(**params.to_dict())),
                    t_final=s["t_final"],
                    dt=s["dt"], method=s["method"], control=s["control"], record_every=s["record_every"])


def names() -> tuple:
    """The scenario names, in the papers' order."""
    return tuple(_SPECS)


def get(name: str, params: Optional[_core.Params] = None) -> Scenario:
    """The scenario ``name`` on ``params`` (Luukkonen's Table 1 by default); ValueError listing the
    valid names otherwise."""
    if name not in _SPECS:
        raise ValueError(f"unknown scenario {name!r}; valid scenarios: {', '.join(_SPECS)}")
    return _build(name, _core.Params() if params is None else params)


def run_in_cpp(name: str, *, method: Optional[str] = None, dt: Optional[float] = None,
               t_final: Optional[float] = None, record_every: Optional[int] = None,
               control: Optional[str] = None) -> Trajectory:
    """The same scenario run by the C++ ``quadcopter::run_scenario`` (GIL released throughout)."""
    if name not in _SPECS:
        raise ValueError(f"unknown scenario {name!r}; valid scenarios: {', '.join(_SPECS)}")
    t, x, u, status, message, steps, stats, _ = _core._run_scenario(
        name, method=method, dt=dt, t_final=t_final, record_every=record_every, control=control)
    spec = _SPECS[name]
    traj = Trajectory(t=t, x=x, u=u, status=status, message=message, steps=steps,
                      method=method or spec["method"], dt=float(dt or spec["dt"]), stats=stats, events=(),
                      control=control or spec["control"])
    if not traj.ok:
        raise SimulationError(message, traj)
    return traj
