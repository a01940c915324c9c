"""FMI 2.0 FMUs of the engine's models: the C++ model compiled with the FMI functions into a shared
object, zipped with its modelDescription.xml (docs/export.md, "FMI 2.0 FMU").

>>> import quadcopter.fmu
>>> quadcopter.fmu.build("NewtonEuler", kind="cs", solver="rk4", out="quad.fmu")  # doctest: +SKIP

A co-simulation FMU (``kind="cs"``) integrates ``fmi2DoStep(t, h)`` itself, with fixed-step RK4
sub-steps that end on ``t + h`` (``solver="rk4"``) or CVODE (``solver="cvode"``, SUNDIALS >= 6);
a model-exchange FMU (``kind="me"``) gives ``fmi2GetDerivatives`` (the model's own derivative) and one
event indicator, the height above the ground plane, to the importer's integrator. Every Params field
is a parameter, the rotor commands are the inputs, the state and the IMU's truths are the outputs.

Building needs a C++ compiler, Eigen, the engine's headers (shipped with the package) and fmpy (its
FMI 2.0 headers): ``pip install 'quadcopter[fmu]'``. It is Linux-only (binaries/linux64).
"""
from __future__ import annotations

import hashlib
import math
import shutil
import tempfile
import uuid
import zipfile
from pathlib import Path
from typing import Optional, Sequence, Union

from ._toolchain import HERE, ToolchainError, compile_fmu
from ._variables import ROOTS, Target, resolve, variables
from ._xml import model_description

__all__ = ["KINDS", "ROOTS", "SOLVERS", "Target", "ToolchainError", "build", "resolve"]

#: FMU kinds: co-simulation, model exchange.
KINDS = ("cs", "me")
#: The integrators a co-simulation FMU can carry.
SOLVERS = ("rk4", "cvode")


def build(model: str, *, kind: str = "cs", solver: Optional[str] = None, out: Union[str, Path] = "quad.fmu",
          motors: bool = False, wind: Optional[Sequence[float]] = None, step: float = 1e-3,
          include_dir: Optional[str] = None) -> Path:
    """Builds an FMI 2.0 FMU of a model of the registry.

    Parameters
    ----------
    model : str
        ``"NewtonEuler"`` (the papers' model) or ``"NewtonEulerQuaternion"`` (also ``newton-euler``,
        ``newton-euler-quaternion``).
    kind : {"cs", "me"}
        Co-simulation (the FMU integrates) or model exchange (the importer integrates).
    solver : {"rk4", "cvode"}, optional
        The co-simulation FMU's integrator (default ``"rk4"``); a model-exchange FMU has none.
    out : str or Path
        The ``.fmu`` file to write (replaced if it exists).
    motors : bool
        First-order motors (``WithMotors``): the rotor speeds join the state, the inputs are commands.
    wind : sequence of 3 floats, optional
        A constant wind [m/s], world frame (``WithWind`` with ``wind.Constant``); its components are
        the FMU's parameters ``wind.x``, ``wind.y``, ``wind.z``, starting at these values.
    step : float
        The RK4 FMU's internal step [s] (its parameter ``solver.step``; the start value).
    include_dir : str, optional
        The engine's C++ headers (default: the package's, ``$QUADCOPTER_INCLUDE_DIR``, or a checkout's).

    Returns
    -------
    Path
        ``out``.

    Raises
    ------
    ValueError
        An unknown model or kind, a combination the registry does not have, a solver for a model-exchange
        FMU, a step that is not finite and > 0.
    ToolchainError
        No compiler, Eigen, fmpy, or (for ``solver="cvode"``) SUNDIALS; or the compile failed.
    """
    if kind not in KINDS:
        raise ValueError(f"quadcopter.fmu: unknown kind {kind!r}; the kinds are cs (co-simulation), me (model exchange)")
    if kind == "me" and solver is not None:
        raise ValueError("quadcopter.fmu: a model-exchange FMU has no solver inside (the importer integrates "
                         "fmi2GetDerivatives); --solver is for --kind cs")
    solver = "rk4" if solver is None and kind == "cs" else solver
    if kind == "cs" and solver not in SOLVERS:
        raise ValueError(f"quadcopter.fmu: unknown solver {solver!r}; the solvers are {', '.join(SOLVERS)}")
    step = float(step)
    if not (math.isfinite(step) and step > 0):
        raise ValueError(f"quadcopter.fmu: the step must be finite and > 0 [s], got {step}")
    target = resolve(model, motors=motors, wind=wind)
    out = Path(out)
    if not out.parent.is_dir():
        raise ValueError(f"quadcopter.fmu: the directory {out.parent} does not exist")
    cvode = kind == "cs" and solver == "cvode"
    vars_, vr = variables(target, kind, solver, step)
    what = {"cs": f"co-simulation, {'CVODE (BDF)' if cvode else 'RK4'} inside", "me": "model exchange"}[kind]
    summary = (target.cls.__doc__ or target.name).strip().splitlines()[0]
    description = f"quadcopter's {target.name} as an FMI 2.0 FMU ({what}): {summary}"

    def xml(guid: str) -> bytes:
        return model_description(vars_, identifier=target.name, model_name=target.name, description=description,
                                 guid=guid, kind=kind, step=step)

    digest = hashlib.sha256(xml("").replace(b"\n", b" ") + target.cpp_type.encode() + str(cvode).encode())
    for source in ("fmu.cpp", "fmu_instance.hpp"):
        digest.update((HERE / source).read_bytes())
    guid = "{" + str(uuid.UUID(digest.hexdigest()[:32])) + "}"
    n_states = vr["DERIVATIVE"] - vr["STATE"]
    defines = {"QCFMU_MODEL": target.cpp_type, "QCFMU_CVODE": int(cvode), "QCFMU_GUID": f'"{guid}"',
               "QCFMU_N_PARAMS": vr["SOLVER"], "QCFMU_N_STATES": n_states, "QCFMU_STEP": repr(step),
               **{f"QCFMU_VR_{k}": v for k, v in vr.items() if k != "PARAMS"},
               **{f"QCFMU_WIND_{a}": repr(float(w)) for a, w in zip("XYZ", target.wind or (0.0, 0.0, 0.0))}}
    if cvode:
        defines["QUADCOPTER_HAS_CVODE"] = 1  # what the CMake target quadcopter::cvode defines
    with tempfile.TemporaryDirectory(prefix="quadcopter-fmu-") as tmp:
        so = Path(tmp) / f"{target.name}.so"
        compile_fmu(so, defines, cvode=cvode, include_dir=include_dir)
        partial = Path(tmp) / "out.fmu"
        with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("modelDescription.xml", xml(guid))
            z.write(so, f"binaries/linux64/{target.name}.so")
        shutil.move(str(partial), str(out))  # a rename where it can be: no half-written FMU
    return out
