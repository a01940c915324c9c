"""quadcopter: quadrotor dynamics engine (C++ core with Python bindings).

>>> import quadcopter as qc
>>> model = qc.NewtonEuler(qc.Params())
>>> traj = qc.simulate(model, model.hover_state(), model.hover_input(), t_final=1.0, dt=1e-3)
"""
from ._core import (
    NewtonEuler,
    Params,
    ROTOR_SPIN,
    STATE_NAMES,
    Schedule,
    __version__,
    body_to_euler_rates,
    euler_rates_to_body,
    euler_step,
    hover_speed,
    mixer_matrix,
    rk4_step,
    rotation_WB,
    rotor_speeds,
    rotor_wrench,
    squared_rotor_speeds,
)
from ._sim import METHODS, SimulationError, Trajectory, simulate
from . import scenarios

__all__ = [
    "METHODS",
    "NewtonEuler",
    "Params",
    "ROTOR_SPIN",
    "STATE_NAMES",
    "Schedule",
    "SimulationError",
    "Trajectory",
    "__version__",
    "body_to_euler_rates",
    "euler_rates_to_body",
    "euler_step",
    "hover_speed",
    "mixer_matrix",
    "rk4_step",
    "rotation_WB",
    "rotor_speeds",
    "rotor_wrench",
    "scenarios",
    "simulate",
    "squared_rotor_speeds",
]
