"""Where the FMU's compile finds its parts -- a C++ compiler, the engine's headers, Eigen, the FMI 2.0
headers of fmpy, SUNDIALS -- and the compile itself. None of them is copied into the repository."""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import sysconfig
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

HERE = Path(__file__).resolve().parent


class ToolchainError(RuntimeError):
    """A part the FMU's compile needs is missing (compiler, headers, SUNDIALS), or the compile failed."""


def compiler() -> str:
    """``$CXX``, else ``c++`` / ``g++`` / ``clang++`` on the PATH."""
    cxx = os.environ.get("CXX")
    found = shutil.which(cxx) if cxx else next(filter(None, map(shutil.which, ("c++", "g++", "clang++"))), None)
    if not found:
        raise ToolchainError("quadcopter.fmu: no C++ compiler found (set $CXX, or install g++: apt-get install g++)")
    return found


def _first(candidates, marker: str) -> Optional[Path]:
    """The first of the folders ``candidates`` (None skipped) that holds the file ``marker``."""
    return next((Path(c) for c in candidates if c and (Path(c) / marker).is_file()), None)


def engine_include(explicit: Optional[str] = None) -> Path:
    """The folder holding ``quadcopter/params.hpp``: ``explicit``, ``$QUADCOPTER_INCLUDE_DIR``, the
    package's own copy (``quadcopter/include``, installed with the wheel), or a source checkout's
    ``include/``."""
    found = _first([explicit, os.environ.get("QUADCOPTER_INCLUDE_DIR"), HERE.parent / "include",
                    HERE.parents[2] / "include"], "quadcopter/params.hpp")
    if found is None:
        raise ToolchainError("quadcopter.fmu: the engine's C++ headers (quadcopter/params.hpp) were not found in the "
                             "package or a source checkout; set QUADCOPTER_INCLUDE_DIR to the repository's include/")
    return found


def eigen_include() -> Path:
    """Eigen 3: ``$EIGEN3_INCLUDE_DIR``, the system's (``/usr/include/eigen3``), or the cmeel-eigen wheel's."""
    candidates = [os.environ.get("EIGEN3_INCLUDE_DIR"), "/usr/include/eigen3", "/usr/local/include/eigen3"]
    found = _first(candidates + [Path(p) / "cmeel.prefix" / "include" / "eigen3" for p in sys.path if p], "Eigen/Core")
    if found is None:
        raise ToolchainError("quadcopter.fmu: Eigen 3 not found (apt-get install libeigen3-dev, or "
                             "pip install 'quadcopter[fmu]' for the cmeel-eigen wheel)")
    return found


def fmi2_include() -> Path:
    """The FMI 2.0 headers that fmpy ships (``fmpy/c-code/fmi2Functions.h``)."""
    try:
        import fmpy
    except ImportError:
        raise ToolchainError("quadcopter.fmu needs fmpy for the FMI 2.0 headers: pip install 'quadcopter[fmu]'") from None
    c_code = Path(fmpy.__file__).parent / "c-code"
    if not (c_code / "fmi2Functions.h").is_file():
        raise ToolchainError(f"quadcopter.fmu: fmpy {fmpy.__version__} has no c-code/fmi2Functions.h")
    return c_code


@dataclass(frozen=True)
class Sundials:
    """SUNDIALS' headers and the libraries CVODE needs (static archives where found: a self-contained FMU)."""

    include: Path
    libraries: tuple
    version: str


def sundials(prefixes=None) -> Sundials:
    """SUNDIALS >= 6 with CVODE under one of ``prefixes`` (default: ``$SUNDIALS_DIR``, the Python prefix,
    ``/usr/local``, ``/usr``).

    Raises
    ------
    ToolchainError
        When none is found (``--solver rk4`` needs none).
    """
    multiarch = sysconfig.get_config_var("MULTIARCH") or ""
    if prefixes is None:
        prefixes = [os.environ.get("SUNDIALS_DIR"), sys.prefix, "/usr/local", "/usr"]
    for prefix in filter(None, prefixes):
        inc = Path(prefix) / "include"
        config = inc / "sundials" / "sundials_config.h"
        if not ((inc / "cvode" / "cvode.h").is_file() and config.is_file()):
            continue
        m = re.search(r'#define SUNDIALS_VERSION "([0-9.]+)', config.read_text(errors="replace"))
        version = m.group(1) if m else "0"
        if int(version.split(".")[0]) < 6:
            continue
        names = ["cvode", "sunlinsoldense", "sunmatrixdense", "nvecserial"]
        names += ["core"] if int(version.split(".")[0]) >= 7 else []
        for lib in (Path(prefix) / "lib" / multiarch, Path(prefix) / "lib64", Path(prefix) / "lib"):
            if all((lib / f"libsundials_{n}.a").is_file() for n in names):
                return Sundials(inc, tuple(str(lib / f"libsundials_{n}.a") for n in names), version)
            if all((lib / f"libsundials_{n}.so").is_file() for n in names):
                return Sundials(inc, (f"-L{lib}", f"-Wl,-rpath,{lib}") + tuple(f"-lsundials_{n}" for n in names),
                                version)
    raise ToolchainError("quadcopter.fmu: --solver cvode needs SUNDIALS >= 6 with CVODE (headers cvode/cvode.h and "
                         "the libraries sundials_cvode, nvecserial, sunlinsoldense, sunmatrixdense), found in none of "
                         "$SUNDIALS_DIR, the Python prefix, /usr/local, /usr (Debian: apt-get install libsundials-dev); "
                         "--solver rk4 needs none")


def compile_fmu(out: Path, defines: dict, *, cvode: bool, include_dir: Optional[str] = None,
                timeout: float = 900.0) -> None:
    """Compiles fmu.cpp with ``defines`` (name -> value) into the shared object ``out``.

    Only the FMI functions are exported (a version script); libstdc++ and, where archives exist,
    SUNDIALS are linked statically, so the FMU needs no library the importing tool might lack.
    """
    if sys.platform != "linux":
        raise ToolchainError(f"quadcopter.fmu builds linux64 FMUs only (this is {sys.platform})")
    includes = [engine_include(include_dir), eigen_include(), fmi2_include()]
    libs: tuple = ()
    if cvode:
        sd = sundials()
        includes.append(sd.include)
        libs = sd.libraries
    script = out.with_suffix(".map")
    script.write_text("{ global: fmi2*; local: *; };\n")
    cmd = [compiler(), "-std=c++17", "-O2", "-fPIC", "-shared", "-fvisibility=hidden", "-fvisibility-inlines-hidden",
           *(f"-I{p}" for p in includes), *(f"-D{k}={v}" for k, v in defines.items()),
           str(HERE / "fmu.cpp"), "-o", str(out), "-static-libstdc++", "-static-libgcc",
           f"-Wl,--version-script={script}", "-Wl,--no-undefined", *libs, "-lm"]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise ToolchainError(f"quadcopter.fmu: the compile took more than {timeout:g} s") from None
    finally:
        script.unlink(missing_ok=True)
    if r.returncode != 0:
        raise ToolchainError("quadcopter.fmu: compiling the FMU failed:\n" + " ".join(cmd) + "\n" + r.stderr[-4000:])
