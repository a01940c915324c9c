"""The named scenarios: the papers' experiments and this engine's own SE(3) flights (``se3-flip``,
``se3-figure-eight``), built from the C++ registry's own objects (``quadcopter::scenario_setup``).

>>> from quadcopter.papers import scenarios
>>> scenarios.names()[:2]
('luukkonen-open-loop', 'luukkonen-pd')
>>> traj = scenarios.get("luukkonen-pd").run()
>>> flip = scenarios.get("se3-flip").run()                                   # 13 states (quaternion)
>>> quat_pd = scenarios.get("luukkonen-pd").on_model("newton-euler-quaternion")  # the same flight, 13 states
"""
from __future__ import annotations

import functools
import warnings
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np

from .. import _core
from .._sim import Trajectory, simulate

__all__ = ["MODELS", "EulerAngleView", "Scenario", "get", "names", "run_in_cpp"]

_SPECS = {s["name"]: s for s in _core.SCENARIO_SPECS}

#: The models a scenario can be moved to (``Scenario.on_model``, the CLI's ``--model``).
MODELS = {"newton-euler": _core.NewtonEuler, "newton-euler-quaternion": _core.NewtonEulerQuaternion}
# Each model a scenario's own can be (one of MODELS, or it with motors) -> that one of MODELS: the registry's.
_BASE_OF = {e["cls"]: e["root"] for e in _core.MODEL_REGISTRY if e["root"] in MODELS.values() and not e["wind"]}
_MODEL_NAME = {cls: name for name, cls in MODELS.items()}


class EulerAngleView:
    """A 12-state (Euler-angle) controller flown on a quaternion-attitude state: it sees the ZYX
    angles of the state's quaternion (``quaternion_to_euler_state`` of the first 13 components),
    evaluated from Python at every call. ``controller`` is the wrapped instance (its memory, such as
    a checkpoint controller's legs, stays readable)."""

    def __init__(self, controller):
        self.controller = controller

    def __call__(self, t, x):
        return self.controller.compute(t, _core.quaternion_to_euler_state(x[:13]))

    def stop_times(self):
        """The wrapped controller's (simulate reads a callable's ``stop_times()`` too)."""
        return self.controller.stop_times()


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

    def on_model(self, model: Optional[str] = None, motors: bool = False) -> "Scenario":
        """The same scenario on another rigid-body model: ``model`` is ``"newton-euler"`` (ZYX Euler
        angles, 12 states), ``"newton-euler-quaternion"`` (unit quaternion, 13 states) or None (the
        scenario's own), ``motors``
        adds first-order motors (the params' ``tau_m``; the rotors start at the hover speed, the input
        becomes the commanded speeds). The initial state is converted (``euler_to_quaternion_state`` /
        ``quaternion_to_euler_state``). Schedules and constant speeds are kept; a controller that
        accepts the quaternion state (``Se3Controller``) reads it directly; an Euler-angle controller
        on the quaternion model sees the ZYX angles of its quaternion (``EulerAngleView``, a Python
        callable: slower). ValueError for a scenario whose model is not NewtonEuler or
        NewtonEulerQuaternion (wind, the printed linear model) or an unknown model name."""
        if model is not None and model not in MODELS:
            raise ValueError(f"unknown model {model!r}; valid models: {', '.join(MODELS)}")
        base = _BASE_OF.get(type(self.model))
        if base is None:
            raise ValueError(f"scenario {self.name!r} flies {type(self.model).__name__}, which --model/--motors cannot "
                             f"replace; they apply to the scenarios on NewtonEuler or NewtonEulerQuaternion")
        target = base if model is None else MODELS[model]
        params = self.model.params.replace()
        new_model = target(params, motors=motors)
        x = np.asarray(self.x0, dtype=float)[:13 if base is _core.NewtonEulerQuaternion else 12]
        if target is not base:
            x = (_core.euler_to_quaternion_state(x) if target is _core.NewtonEulerQuaternion
                 else _core.quaternion_to_euler_state(x))
        if motors:
            x = np.concatenate([x, np.full(4, _core.hover_speed(params))])
        make_input = self.make_input
        if target is _core.NewtonEulerQuaternion:
            probe = make_input()
            if isinstance(probe, _core.Controller) and not probe.accepts_quaternion_state():
                make_input = functools.partial(_euler_view, self.make_input)
        suffix = f" [on {_MODEL_NAME[target]}{' with motors' if motors else ''}]"
        return Scenario(name=self.name, description=self.description + suffix, model=new_model, x0=np.asarray(x),
                        make_input=make_input, t_final=self.t_final, dt=self.dt, method=self.method,
                        control=self.control, record_every=self.record_every)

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


def _euler_view(make_input):
    return EulerAngleView(make_input())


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
    """Deprecated: ``get(name).run(...)``, which gives the same trajectory. The extension no longer
    compiles C++'s ``run_scenario`` (eight more simulate() instantiations, a third of its build time,
    for the trajectories the bound simulate gives); C++ programs still have it (sim/scenarios.hpp)."""
    warnings.warn("quadcopter.papers.scenarios.run_in_cpp is deprecated: use "
                  "quadcopter.papers.scenarios.get(name).run(...)", DeprecationWarning, stacklevel=2)
    return get(name).run(method=method, dt=dt, t_final=t_final, record_every=record_every, control=control)
