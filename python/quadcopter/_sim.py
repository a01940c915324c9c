"""Fixed-step simulation with rotor speeds from a constant, a Schedule or a callable u(t, x)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Union

import numpy as np

from . import _core

__all__ = ["Trajectory", "SimulationError", "simulate", "METHODS"]

METHODS = ("euler", "rk4")

RotorInput = Union[np.ndarray, "list[float]", _core.Schedule, Callable[[float, np.ndarray], np.ndarray]]


@dataclass(frozen=True)
class Trajectory:
    """Samples of a simulation.

    Attributes
    ----------
    t : numpy.ndarray, shape (n,)
        Sample times [s].
    x : numpy.ndarray, shape (n, 12)
        States (columns as in ``STATE_NAMES``).
    u : numpy.ndarray, shape (n, 4)
        Rotor speeds [rad/s] applied from each sample time on.
    status : str
        ``"success"`` or why the run stopped early.
    message : str
        Human-readable reason when ``status`` is not ``"success"``.
    steps : int
        Integration steps taken.
    """

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    status: str = "success"
    message: str = ""
    steps: int = 0
    method: str = "rk4"
    dt: float = field(default=float("nan"))

    @property
    def ok(self) -> bool:
        return self.status == "success"

    def column(self, name: str) -> np.ndarray:
        """One state component by name, e.g. ``traj.column("theta")``."""
        try:
            return self.x[:, _core.STATE_NAMES.index(name)]
        except ValueError:
            raise ValueError(f"unknown state name {name!r}; valid: {', '.join(_core.STATE_NAMES)}") from None

    def to_csv(self, path) -> None:
        """Write ``t, 12 states, w1..w4`` with a header row."""
        header = ",".join(("t",) + tuple(_core.STATE_NAMES) + ("w1", "w2", "w3", "w4"))
        data = np.column_stack([self.t, self.x, self.u])
        np.savetxt(path, data, delimiter=",", header=header, comments="", fmt="%.10g")


class SimulationError(RuntimeError):
    """A run stopped early (infeasible rotor command, non-finite state, Euler singularity).

    The samples up to the failure are in ``.trajectory``.
    """

    def __init__(self, message: str, trajectory: Trajectory):
        super().__init__(message)
        self.trajectory = trajectory


def simulate(
    model: _core.NewtonEuler,
    x0,
    omega: RotorInput,
    t_final: float,
    dt: float,
    method: str = "rk4",
    record_every: int = 1,
) -> Trajectory:
    """Integrate ``model`` from ``x0`` over ``[0, t_final]`` with a fixed step.

    Parameters
    ----------
    model : NewtonEuler
        The model to integrate.
    x0 : array_like, shape (12,)
        Initial state.
    omega : array_like (4,), Schedule or callable
        Rotor speeds [rad/s]: a constant, a piecewise-constant ``Schedule``, or a callable
        ``omega(t, x) -> (4,)`` sampled at the start of every step and held over it (zero-order hold).
    t_final : float
        End time [s], >= 0. The last step is shortened so the run ends exactly there.
    dt : float
        Step [s], > 0.
    method : {"euler", "rk4"}
        Integration method.
    record_every : int
        Keep every k-th step (first and last samples always kept).

    Returns
    -------
    Trajectory

    Raises
    ------
    ValueError
        Bad shapes, non-finite values, a non-positive step, an unknown method.
    SimulationError
        The run stopped early; the partial trajectory is attached.
    """
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; valid methods: {', '.join(METHODS)}")
    if not isinstance(record_every, (int, np.integer)) or isinstance(record_every, bool) or record_every < 1:
        raise ValueError(f"record_every must be an integer >= 1, got {record_every!r}")
    t, x, u, status, message, steps = _core._simulate(
        model, x0, omega, float(t_final), float(dt), method, int(record_every)
    )
    traj = Trajectory(t=t, x=x, u=u, status=status, message=message, steps=steps, method=method, dt=float(dt))
    if status != "success":
        raise SimulationError(message, traj)
    return traj
