"""Names kept for one release after they moved: each warns once, naming the new place."""
from __future__ import annotations

import importlib
import sys
import warnings

#: Old module -> its new place (``quadcopter.papers``: the papers' reproduction left the library).
MOVED_MODULES = {
    "quadcopter.claims": "quadcopter.papers.claims",
    "quadcopter.scenarios": "quadcopter.papers.scenarios",
    "quadcopter.sil": "quadcopter.papers.sil",
}

#: Old public name -> its new name (same object): the names that said the wrong thing.
RENAMED = {
    "WindyNewtonEuler": "NewtonEulerInWindField",  # a position-dependent force field, not WithWind's wind velocity
}


def _caller_stacklevel() -> int:
    """The stacklevel of the first frame that is neither the import machinery nor this package's
    forwarding code, so the warning names the user's line (and is shown when it is ``__main__``)."""
    internal = {"importlib", "quadcopter", "quadcopter.plotting", __name__, *MOVED_MODULES}
    frame, level = sys._getframe(2), 2  # 2: warn_moved's caller
    while frame is not None:
        code = frame.f_code.co_filename
        if "importlib" in code and "_bootstrap" in code:
            frame = frame.f_back  # warnings.warn skips these frames itself: not counted
            continue
        if frame.f_globals.get("__name__") not in internal:
            break
        frame, level = frame.f_back, level + 1
    return level


def warn_moved(old: str, new: str) -> None:
    """A DeprecationWarning: ``old`` is now ``new``."""
    warnings.warn(f"{old} is deprecated and will be removed in the next release: use {new}", DeprecationWarning,
                  stacklevel=_caller_stacklevel())


def moved_module(old: str):
    """Warn that module ``old`` moved and return the module at its new place (a shim installs it as
    ``sys.modules[old]``, so ``from old import name`` and pickles that name ``old`` keep working)."""
    new = MOVED_MODULES[old]
    warn_moved(old, new)
    return importlib.import_module(new)
