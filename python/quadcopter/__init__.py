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
    WindyNewtonEuler,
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
from ._sim import (
    CONTROL_MODES,
    FIXED_STEP_METHODS,
    HAS_CVODE,
    METHODS,
    VARIABLE_STEP_METHODS,
    Event,
    EventHit,
    SimulationError,
    Trajectory,
    simulate,
)

from ._batch import (
    BATCH_ISA,
    PARAM_FIELDS,
    PD_FIELDS,
    STATUS_NAMES,
    RolloutError,
    RolloutResult,
    batch_isa,
    batch_isa_levels,
    batch_lanes,
    rollout,
    set_batch_isa,
)
from . import sensors, sweep, wind  # sweep imports Dask and pandas only when run
from ._compat import MOVED_MODULES as _MOVED

__all__ = [
    "Allocation",
    "CheckpointController",
    "ControllerCommand",
    "FrozenParams",
    "Controller",
    "FeedforwardController",
    "IntegratedPdController",
    "IntegratedPdGains",
    "JounceAxis",
    "JounceTrajectory",
    "LinearModel",
    "PdController",
    "PdGains",
    "FlatReference",
    "HoverReference",
    "LemniscateReference",
    "FlipReference",
    "Se3Controller",
    "Se3Gains",
    "WindField",
    "WindyNewtonEuler",
    "allocate",
    "rate_control",
    "tilt_thrust",
    "tang_phelps_printed_model",
    "tang_phelps_lqr_controller",
    "luukkonen_pd_initial_state",
    "luukkonen_feedforward_plan",
    "luukkonen_integrated_pd_plan",
    "luukkonen_checkpoints",
    "luukkonen_checkpoint_wind",
    "CONTROL_MODES",
    "EulerLagrange",
    "LqrController",
    "Event",
    "EventHit",
    "FIXED_STEP_METHODS",
    "HAS_CVODE",
    "METHODS",
    "NewtonEuler",
    "NewtonEulerWithMotors",
    "NewtonEulerQuaternionWithMotors",
    "NewtonEulerWithWind",
    "NewtonEulerQuaternionWithWind",
    "NewtonEulerQuaternionWithMotorsWithWind",
    "NewtonEulerQuaternion",
    "TangPhelps",
    "Params",
    "PARAM_FIELDS",
    "PD_FIELDS",
    "ROTOR_SPIN",
    "STATE_NAMES",
    "Schedule",
    "SimulateOptions",
    "SimulationError",
    "Trajectory",
    "VARIABLE_STEP_METHODS",
    "__version__",
    "body_to_euler_rates",
    "controllability_matrix",
    "design_hover_lqr",
    "euler_rates_to_body",
    "euler_step",
    "euler_to_quaternion_state",
    "hover_speed",
    "linear_response",
    "lqr",
    "matrix_rank",
    "mixer_matrix",
    "quaternion_to_euler_state",
    "rk4_step",
    "rollout",
    "BATCH_ISA",
    "batch_isa",
    "batch_isa_levels",
    "batch_lanes",
    "set_batch_isa",
    "RolloutError",
    "RolloutResult",
    "STATUS_NAMES",
    "SolverStats",
    "StabilityReport",
    "EigenvalueInfo",
    "quaternion_rotation_WB",
    "rotation_WB",
    "rotor_speeds",
    "rotor_wrench",
    "sensors",
    "wind",
    "simulate",
    "squared_rotor_speeds",
    "stability",
    "sweep",
    "tang_phelps_printed_linearization",
    "to_euler_lagrange_state",
    "to_newton_euler_state",
]


def __getattr__(name):
    """``quadcopter.papers`` loaded on first use, and the papers' modules at their old names for one
    release (``qc.claims`` warns and gives ``quadcopter.papers.claims``); PEP 562."""
    import importlib

    if name == "papers" or f"{__name__}.{name}" in _MOVED:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted({*globals(), "papers", *(m.rsplit(".", 1)[1] for m in _MOVED)})


def _model_keywords(cls, variants):
    """``cls(params, motors=True)`` builds the model with first-order motors (a different class: its
    state has the four rotor speeds appended) and ``cls(params, wind=w)`` the model flown through the
    time-varying wind ``w`` (``quadcopter.wind``); ``variants[(motors, wind given)]`` is the class."""
    base_new = cls.__new__

    def __new__(klass, *args, motors=False, wind=None, **kwargs):
        if not motors and wind is None:
            return base_new(klass)
        variant = variants.get((bool(motors), wind is not None))
        if variant is None:
            raise ValueError(
                f"{cls.__name__}(motors=True, wind=...) is not available; "
                "NewtonEulerQuaternion(params, motors=True, wind=...) is"
            )
        if wind is None:
            return variant(*args, **kwargs)
        return variant(*args, wind=wind, **kwargs)

    cls.__new__ = staticmethod(__new__)


_model_keywords(NewtonEuler, {(True, False): NewtonEulerWithMotors, (False, True): NewtonEulerWithWind})
_model_keywords(
    NewtonEulerQuaternion,
    {
        (True, False): NewtonEulerQuaternionWithMotors,
        (False, True): NewtonEulerQuaternionWithWind,
        (True, True): NewtonEulerQuaternionWithMotorsWithWind,
    },
)
