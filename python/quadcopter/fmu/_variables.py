"""What an FMU is of (``Target``: a model of the registry, its C++ type) and its variables in the order of
modelDescription.xml (``variables``): the Params fields from the engine's one field list, the solver's
parameters, the constant wind, the state and its derivative, the inputs and the IMU's truths."""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Optional

from .. import _core
from .._sim import input_names

#: The models an FMU can be built of: the rigid-body roots of the registry (their variants with motors
#: and a constant wind are the registry's own entries). C++ type: quadcopter::ROOT<double>.
ROOTS = ("NewtonEuler", "NewtonEulerQuaternion")

# Units and descriptions of the states, by name (the engine's state names; README "Conventions").
# A state of a new model must be added here: the FMU refuses a name it cannot describe.
_STATE = {
    "x": ("m", "m/s", "Position along x_W (world frame, z up)"),
    "y": ("m", "m/s", "Position along y_W"),
    "z": ("m", "m/s", "Position along z_W (height)"),
    "vx": ("m/s", "m/s^2", "Velocity along x_W"),
    "vy": ("m/s", "m/s^2", "Velocity along y_W"),
    "vz": ("m/s", "m/s^2", "Velocity along z_W"),
    "phi": ("rad", "rad/s", "Roll, ZYX Euler angle"),
    "theta": ("rad", "rad/s", "Pitch, ZYX Euler angle"),
    "psi": ("rad", "rad/s", "Yaw, ZYX Euler angle"),
    "qw": ("1", "1/s", "Attitude quaternion (Hamilton, of R_WB), scalar part"),
    "qx": ("1", "1/s", "Attitude quaternion, x part"),
    "qy": ("1", "1/s", "Attitude quaternion, y part"),
    "qz": ("1", "1/s", "Attitude quaternion, z part"),
    "p": ("rad/s", "rad/s^2", "Body rate about x_B"),
    "q": ("rad/s", "rad/s^2", "Body rate about y_B"),
    "r": ("rad/s", "rad/s^2", "Body rate about z_B"),
    "w1": ("rad/s", "rad/s^2", "Rotor 1 speed (first-order motor)"),
    "w2": ("rad/s", "rad/s^2", "Rotor 2 speed (first-order motor)"),
    "w3": ("rad/s", "rad/s^2", "Rotor 3 speed (first-order motor)"),
    "w4": ("rad/s", "rad/s^2", "Rotor 4 speed (first-order motor)"),
}
# The IMU's truths (sensors::imu_truth: ImuReading.accel, .gyro), body frame.
_IMU = [(f"imu.accel_{a}", "m/s^2", f"Specific force f_B = R_WB^T (v_W_dot + g e3) along {a}_B: the accelerometer's "
                                    "truth") for a in "xyz"]
_IMU += [(f"imu.gyro_{a}", "rad/s", f"Body rate about {a}_B: the gyroscope's truth") for a in "xyz"]


@dataclass(frozen=True)
class Target:
    """A model of the registry that an FMU is built of.

    Attributes
    ----------
    name : str
        The registry's name, e.g. ``"NewtonEulerQuaternionWithMotors"`` (also the modelIdentifier).
    cls : type
        Its Python class.
    cpp_type : str
        Its C++ type, composed as ``src/bindings/model_list.hpp`` composes the registry's.
    wind : tuple of float or None
        The constant wind [m/s] (world frame) of a ``WithWind`` model, None without one.
    """

    name: str
    cls: type
    cpp_type: str
    wind: Optional[tuple]

    def model(self, params=None):
        """The Python model (``qc.<root>(params, motors=..., wind=...)``) that the FMU's C++ model equals."""
        from .. import wind as qc_wind

        entry = _entry(self.name)
        w = None if self.wind is None else qc_wind.Constant(list(self.wind))
        return entry["root"](_core.Params() if params is None else params, motors=entry["motors"], wind=w)


def _entry(name: str) -> dict:
    return next(e for e in _core.MODEL_REGISTRY if e["name"] == name)


def _root_name(model: str) -> str:
    """``NewtonEuler`` from ``NewtonEuler`` or the CLI's ``newton-euler``."""
    if "-" in model or model.islower():
        return "".join(part.capitalize() for part in model.split("-"))
    return model


def resolve(model: str, motors: bool = False, wind=None) -> Target:
    """The registry's model ``model`` (a root of ``ROOTS``) with motors and / or a constant wind.

    Raises
    ------
    ValueError
        An unknown model, one the FMU cannot be built of, a combination the registry does not have, or
        a wind that is not three finite numbers.
    """
    root = _root_name(str(model))
    if root not in ROOTS:
        known = ", ".join(ROOTS)
        raise ValueError(f"quadcopter.fmu: cannot build an FMU of model {model!r}; the models are {known} "
                         "(with --motors and / or --wind where the registry has the variant)")
    w = None
    if wind is not None:
        w = tuple(float(v) for v in wind)
        if len(w) != 3 or not all(math.isfinite(v) for v in w):
            raise ValueError(f"quadcopter.fmu: the wind must be three finite numbers [m/s], got {wind!r}")
    for e in _core.MODEL_REGISTRY:
        if e["root"].__name__ == root and e["motors"] == bool(motors) and e["wind"] == (w is not None):
            cpp = f"quadcopter::{root}<double>"
            if e["motors"]:
                cpp = f"quadcopter::WithMotors<{cpp}>"
            if e["wind"]:
                cpp = f"quadcopter::WithWind<{cpp}, quadcopter::wind::Sum>"
            return Target(e["name"], e["cls"], cpp, w)
    have = [e["name"] for e in _core.MODEL_REGISTRY if e["root"].__name__ == root]
    what = " with motors" * bool(motors) + " with a wind" * (w is not None)
    raise ValueError(f"quadcopter.fmu: the registry has no {root}{what}; its {root} models are {', '.join(have)}")


@dataclass(frozen=True)
class Variable:
    """A ScalarVariable of modelDescription.xml (all Real)."""

    name: str
    vr: int
    causality: str  # parameter, input, output, local
    variability: str  # fixed, continuous
    initial: Optional[str]  # exact, calculated (None: the attribute is left out)
    start: Optional[float]
    unit: str
    description: str
    derivative: Optional[str] = None  # the state's name, for a derivative


def _param_doc(name: str):
    """(description, unit) of a Params field, from the property the field list generated ("Doc. [unit]")."""
    m = re.fullmatch(r"(.*) \[(.+)\]", (getattr(_core.Params, name).__doc__ or "").strip(), flags=re.S)
    if not m:
        raise RuntimeError(f"quadcopter.fmu: Params.{name}'s docstring has no '[unit]' (bind_params.cpp's format)")
    return m.group(1), m.group(2)


def variables(target: Target, kind: str, solver: str, step: float) -> tuple:
    """The variables of the FMU and the value references' offsets (the C++ side's ``QCFMU_VR_*``).

    Returns
    -------
    (list of Variable, dict)
        The variables in modelDescription.xml's order, and ``{"SOLVER": vr, "WIND": ..., "STATE": ...,
        "DERIVATIVE": ..., "INPUT": ..., "IMU": ..., "END": ...}``.
    """
    model = target.model()
    defaults = _core.Params()
    out = []
    for i, name in enumerate(_core.Params.FIELDS):
        doc, unit = _param_doc(name)
        out.append(Variable(name, i, "parameter", "fixed", "exact", float(getattr(defaults, name)), unit, doc))
    vr = {"SOLVER": len(out)}
    if kind == "cs":
        if solver == "rk4":
            out.append(Variable("solver.step", vr["SOLVER"], "parameter", "fixed", "exact", step, "s",
                                "RK4's internal step: fmi2DoStep(t, h) takes ceil(h / step) equal sub-steps ending on t + h"))
        else:
            opts = _core.SimulateOptions(t_final=1.0, method="cvode-bdf", dt=1.0)  # simulate's defaults
            out.append(Variable("solver.rtol", vr["SOLVER"] + 1, "parameter", "fixed", "exact", opts.rtol, "1",
                                "CVODE (BDF) relative tolerance, as simulate's rtol"))
            out.append(Variable("solver.atol", vr["SOLVER"] + 2, "parameter", "fixed", "exact", opts.atol, "1",
                                "CVODE absolute tolerance of every state, as simulate's atol"))
    vr["WIND"] = vr["SOLVER"] + 3
    if target.wind is not None:
        for j, axis in enumerate("xyz"):
            out.append(Variable(f"wind.{axis}", vr["WIND"] + j, "parameter", "fixed", "exact", target.wind[j], "m/s",
                                f"The WithWind model's constant wind along {axis}_W (added to Params' wind_{axis})"))
    names = tuple(model.STATE_NAMES)
    unknown = [n for n in names if n not in _STATE]
    if unknown:
        raise ValueError(f"quadcopter.fmu: no unit known for the state(s) {', '.join(unknown)} of {target.name}")
    n = len(names)
    vr["STATE"] = vr["WIND"] + 3
    vr["DERIVATIVE"] = vr["STATE"] + n
    hover = [float(v) for v in model.hover_state()]
    for j, s in enumerate(names):
        unit, _, doc = _STATE[s]
        out.append(Variable(s, vr["STATE"] + j, "output", "continuous", "exact", hover[j], unit, doc))
    for j, s in enumerate(names):
        _, unit, doc = _STATE[s]
        out.append(Variable(f"der({s})", vr["DERIVATIVE"] + j, "local", "continuous", "calculated", None, unit,
                            f"Time derivative of {s}", derivative=s))
    vr["INPUT"] = vr["DERIVATIVE"] + n
    motors = "w1" in names
    u0 = [float(v) for v in model.hover_input()]
    for j, s in enumerate(input_names(names)):
        what = ("commanded speed of rotor {i} (a normalised command when motor_gain > 0)" if motors
                else "speed of rotor {i}, in [0, omega_max]").format(i=j + 1)
        out.append(Variable(s, vr["INPUT"] + j, "input", "continuous", None, u0[j], "rad/s", what.capitalize()))
    vr["IMU"] = vr["INPUT"] + len(u0)
    for j, (s, unit, doc) in enumerate(_IMU):
        out.append(Variable(s, vr["IMU"] + j, "output", "continuous", "calculated", None, unit, doc))
    vr["END"] = vr["IMU"] + len(_IMU)
    return out, vr
