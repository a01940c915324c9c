"""quadcopter: quadrotor dynamics engine (C++ core with Python bindings).

>>> import quadcopter as qc
>>> model = qc.NewtonEuler(qc.Params())
>>> traj = qc.simulate(model, model.hover_state(), model.hover_input(), t_final=1.0, dt=1e-3)
"""
from ._core import (
    Allocation,
    CheckpointController,
    ControllerCommand,
    FrozenParams,
    Controller,
    FeedforwardController,
    IntegratedPdController,
    IntegratedPdGains,
    JounceAxis,
    JounceTrajectory,
    LinearModel,
    PdController,
    PdGains,
    FlatReference,
    HoverReference,
    LemniscateReference,
    FlipReference,
    Se3Controller,
    Se3Gains,
    WindField,
    NewtonEulerInWindField,
    allocate,
    rate_control,
    tilt_thrust,
    tang_phelps_printed_model,
    tang_phelps_lqr_controller,
    luukkonen_pd_initial_state,
    luukkonen_feedforward_plan,
    luukkonen_integrated_pd_plan,
    luukkonen_checkpoints,
    luukkonen_checkpoint_wind,
    EulerLagrange,
    LqrController,
    NewtonEuler,
    NewtonEulerWithMotors,
    NewtonEulerQuaternionWithMotors,
    NewtonEulerQuaternion,
    NewtonEulerWithWind,
    NewtonEulerQuaternionWithWind,
    NewtonEulerQuaternionWithMotorsWithWind,
    TangPhelps,
    Params,
    ROTOR_SPIN,
    STATE_NAMES,
    Schedule,
    SimulateOptions,
    SolverStats,
    StabilityReport,
    EigenvalueInfo,
    __version__,
    body_to_euler_rates,
    controllability_matrix,
    design_hover_lqr,
    euler_rates_to_body,
    euler_step,
    euler_to_quaternion_state,
    hover_speed,
    linear_response,
    lqr,
    matrix_rank,
    mixer_matrix,
    quaternion_rotation_WB,
    quaternion_to_euler_state,
    rk4_step,
    rotation_WB,
    rotor_speeds,
    rotor_wrench,
    squared_rotor_speeds,
    stability,
    tang_phelps_printed_linearization,
    to_euler_lagrange_state,
    to_newton_euler_state,
)
from ._sim import *  # noqa: F401,F403  (its __all__: simulate, Trajectory, the method lists, ...)
from ._batch import *  # noqa: F401,F403  (its __all__: rollout and the batch ISA)
from ._linearization import *  # noqa: F401,F403  (its __all__: linearize, Linearization)
from . import export, sensors, sweep, wind  # sweep imports Dask and pandas only when run; export CasADi, JAX, SymPy
from ._compat import MOVED_MODULES as _MOVED, RENAMED as _RENAMED, warn_moved as _warn_moved

_LAZY = ("papers", "logs", "sysid", "fmu")  # submodules imported on first use (PEP 562 below)

# Every public name above, listed once: the imports are the list.
__all__ = sorted(name for name in globals() if not name.startswith("_")) + ["__version__"]


def __getattr__(name):
    """``quadcopter.papers``, ``quadcopter.logs``, ``quadcopter.sysid`` and ``quadcopter.fmu`` loaded on first
    use (SciPy and pyulog only then), and the papers' modules at their old names for one
    release (``qc.claims`` warns and gives ``quadcopter.papers.claims``), and the renamed classes at
    their old names (``RENAMED``); PEP 562."""
    import importlib

    if name in _LAZY or f"{__name__}.{name}" in _MOVED:
        return importlib.import_module(f"{__name__}.{name}")
    if name in _RENAMED:
        _warn_moved(f"{__name__}.{name}", f"{__name__}.{_RENAMED[name]}")
        return globals()[_RENAMED[name]]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted({*globals(), *_LAZY, *(m.rsplit(".", 1)[1] for m in _MOVED), *_RENAMED})

