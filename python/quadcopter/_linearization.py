"""Linearisations as objects: ``qc.linearize(model)`` (the model's own exact Jacobians, at hover by
default) and their export to python-control (``Linearization.to_control()``)."""
from __future__ import annotations

import importlib
from dataclasses import dataclass, replace
from typing import Optional, Sequence, Union

import numpy as np

from . import _core
from ._sim import input_names

__all__ = ["Linearization", "linearize"]

#: The models whose derivative depends on time (a WithWind model's wind): their ``linearize`` takes ``t``.
_TIME_VARYING = tuple(e["cls"] for e in _core.MODEL_REGISTRY if e["wind"])


def _input_names(model, squared: bool) -> tuple:
    """``input_names`` of the model (``w1_cmd..`` with motors); ``_sq`` appended for squared inputs."""
    names = input_names(model.STATE_NAMES)
    return tuple(f"{w}_sq" for w in names) if squared else names


def _frozen(a) -> np.ndarray:
    out = np.array(a, dtype=float)  # a copy: nobody else can change it
    out.setflags(write=False)
    return out


@dataclass(frozen=True, eq=False)
class Linearization:
    """``x_dot ~ A dx + B du`` about the operating point (``x``, ``omega``) of the model named
    ``model``: the model's own exact (AutoDiff) Jacobians, from :func:`linearize`. Read-only.

    ``state_names`` are the model's ``STATE_NAMES``; ``input_names`` are ``w1..w4`` (``w1_cmd..w4_cmd``
    on a model with motors; ``_sq`` appended when ``squared_inputs``: B is then on the squared speeds).
    ``K`` is None for the open loop; :meth:`closed_loop` gives the loop closed by ``du = -K dx + v``
    (``A`` is then ``A - B K`` and ``K`` the gain, the inputs ``v`` are added to the feedback's command).
    """

    A: np.ndarray
    B: np.ndarray
    x: np.ndarray
    omega: np.ndarray
    state_names: tuple
    input_names: tuple
    squared_inputs: bool
    model: str
    t: float = 0.0
    K: Optional[np.ndarray] = None

    def __post_init__(self):
        for name in ("A", "B", "x", "omega") + (("K",) if self.K is not None else ()):
            object.__setattr__(self, name, _frozen(getattr(self, name)))
        n, m = len(self.state_names), len(self.input_names)
        shapes = {"A": (n, n), "B": (n, m), "x": (n,), "omega": (m,)}
        if self.K is not None:
            shapes["K"] = (m, n)
        for name, shape in shapes.items():
            if getattr(self, name).shape != shape:
                raise ValueError(f"Linearization: {name} must have shape {shape} ({n} states, {m} inputs), "
                                 f"got {getattr(self, name).shape}")

    def closed_loop(self, K) -> "Linearization":
        """The loop closed by ``du = -K dx + v``: ``A - B K``, the same ``B`` (inputs ``v`` added to the
        feedback's command). ``K``: a gain (inputs, states) on this linearisation's inputs, or an LQR
        controller (``design_hover_lqr``, ``tang_phelps_lqr_controller``), whose ``K`` must be on the same
        input kind (``squared_inputs``). On a closed loop, the gains add up."""
        if hasattr(K, "squared_inputs") and hasattr(K, "K"):
            if bool(K.squared_inputs) != self.squared_inputs:
                kind = {True: "squared rotor speeds", False: "rotor speeds"}
                raise ValueError(f"closed_loop: the controller's gain is on {kind[bool(K.squared_inputs)]}, this "
                                 f"linearisation's B on {kind[self.squared_inputs]}: linearize(..., "
                                 f"squared_inputs={bool(K.squared_inputs)})")
            K = K.K
        K = np.asarray(K, dtype=float)
        if K.shape != self.B.shape[::-1]:
            raise ValueError(f"closed_loop: K must have shape {self.B.shape[::-1]} (inputs, states), got {K.shape}")
        total = K if self.K is None else self.K + K
        return replace(self, A=self.A - self.B @ K, K=total)

    def to_control(self, outputs: Union[None, str, Sequence[str]] = None):
        """A ``control.StateSpace(A, B, C, D)`` (python-control, the ``control`` extra) with the states
        and inputs named, the outputs every state (``C = I``) or the states named in ``outputs`` (C the
        rows of I they select), ``D = 0``."""
        control = _import_control()
        names = tuple(self.state_names) if outputs is None else (
            (outputs,) if isinstance(outputs, str) else tuple(outputs))
        unknown = [o for o in names if o not in self.state_names]
        if unknown or not names or len(set(names)) != len(names):
            what = f"unknown {unknown}" if unknown else ("none" if not names else "a name twice")
            raise ValueError(f"to_control: outputs must be distinct state names ({', '.join(self.state_names)}), "
                             f"got {what}")
        C = np.eye(len(self.state_names))[[self.state_names.index(o) for o in names]]
        D = np.zeros((len(names), len(self.input_names)))
        name = f"{self.model} {'closed loop' if self.K is not None else 'linearisation'}".replace(" ", "_")
        return control.ss(np.array(self.A), np.array(self.B), C, D, states=list(self.state_names),
                          inputs=list(self.input_names), outputs=list(names), name=name)

    def __repr__(self) -> str:
        loop = ", closed loop" if self.K is not None else ""
        return (f"Linearization({self.model}, {len(self.state_names)} states, inputs "
                f"{', '.join(self.input_names)}{loop})")


def _import_control():
    try:
        return importlib.import_module("control")
    except ModuleNotFoundError as e:
        if e.name != "control":
            raise  # python-control is there, one of its own dependencies is not
        raise ModuleNotFoundError("Linearization.to_control needs python-control, which is not installed: "
                                  "pip install 'quadcopter[control]' (or pip install control; it needs Python 3.10+)",
                                  name="control") from e


def linearize(model, x=None, omega=None, *, squared_inputs: bool = False, t: float = 0.0) -> Linearization:
    """The exact linearisation of ``model`` at (``x``, ``omega``), by the model's own C++ ``linearize``
    (forward-mode AutoDiff), as a :class:`Linearization`; ``.to_control()`` makes it a python-control
    ``StateSpace``.

    ``x`` defaults to ``model.hover_state()`` (the zero state for the models without one: EulerLagrange,
    TangPhelps, LinearModel, whose hover ``design_hover_lqr`` takes it to be), ``omega`` to
    ``model.hover_input()``. ``squared_inputs``: B on the squared rotor speeds. ``t``: the time, for a
    time-varying model (a ``...WithWind``); a time-invariant model's Jacobians do not depend on it.
    """
    names = getattr(type(model), "STATE_NAMES", None)
    if names is None or not hasattr(model, "linearize") or not hasattr(model, "hover_input"):
        raise TypeError(f"linearize needs one of the engine's models (with STATE_NAMES, linearize and "
                        f"hover_input), got {type(model).__name__}")
    if x is None:
        x = model.hover_state() if hasattr(model, "hover_state") else np.zeros(len(names))
    if omega is None:
        omega = model.hover_input()
    extra = {"t": float(t)} if isinstance(model, _TIME_VARYING) else {}
    A, B = model.linearize(x, omega, bool(squared_inputs), **extra)
    return Linearization(A=A, B=B, x=x, omega=omega, state_names=tuple(names),
                         input_names=_input_names(model, bool(squared_inputs)),
                         squared_inputs=bool(squared_inputs), model=type(model).__name__, t=float(t))
