"""How a sweep's swept quantities are written and read: a number (fixed) or one of the
distributions, parsed into a canonical ``(kind, args)`` form with every malformed, empty or inverted
range refused (``quadcopter.sweep.spec`` builds on it)."""
from __future__ import annotations

from typing import Dict, Mapping, Sequence, Tuple

import numpy as np

from .._checks import number as _number

#: How a swept quantity is given: ``{uniform = [low, high]}``, ``{normal = [mean, std]}``, ``{grid =
#: [v1, v2, ...]}`` or ``{linspace = [start, stop, num]}``; a plain number keeps it fixed.
DISTRIBUTIONS = ("uniform", "normal", "grid", "linspace")
#: Points of one grid dimension at most (each is held in the spec; more is a typo, not a sweep).
_MAX_GRID = 10**6


def _dimension(name: str, v) -> Tuple[str, tuple]:
    """A swept quantity in canonical form: ("fixed", (v,)), ("uniform", (lo, hi)), ("normal", (mu, sd))
    or ("grid", (v1, ...)); ValueError on a malformed, empty or inverted range."""
    if not isinstance(v, Mapping):
        return "fixed", (_number(v, name),)
    if len(v) != 1 or next(iter(v)) not in DISTRIBUTIONS:
        raise ValueError(f"{name}: give a number or exactly one of {{{', '.join(DISTRIBUTIONS)}}} = [...], "
                         f"got {dict(v)!r}")
    kind, args = next(iter(v.items()))
    if not isinstance(args, (list, tuple)):
        raise ValueError(f"{name}: {kind} takes a list, got {args!r}")
    if kind == "grid":
        if len(args) == 0:
            raise ValueError(f"{name}: grid is empty")
        if len(args) > _MAX_GRID:
            raise ValueError(f"{name}: grid has {len(args)} values, at most {_MAX_GRID}")
        return "grid", tuple(_number(a, f"{name}: grid value") for a in args)
    if kind == "linspace":
        if len(args) != 3:
            raise ValueError(f"{name}: linspace = [start, stop, num], got {list(args)!r}")
        start, stop = _number(args[0], f"{name}: start"), _number(args[1], f"{name}: stop")
        num = args[2]
        if isinstance(num, bool) or not isinstance(num, int) or not 1 <= num <= _MAX_GRID:
            raise ValueError(f"{name}: linspace num must be an integer in [1, {_MAX_GRID}], got {num!r}")
        if num > 1 and not start < stop:
            raise ValueError(f"{name}: linspace range [{start:g}, {stop:g}] is "
                             f"{'empty' if start == stop else 'inverted'} (need start < stop)")
        return "grid", tuple(float(a) for a in np.linspace(start, stop, num))
    if len(args) != 2:
        raise ValueError(f"{name}: {kind} = [{'low, high' if kind == 'uniform' else 'mean, std'}], got {list(args)!r}")
    a, b = _number(args[0], f"{name}: {kind}[0]"), _number(args[1], f"{name}: {kind}[1]")
    if kind == "uniform" and not a < b:
        raise ValueError(f"{name}: uniform range [{a:g}, {b:g}] is {'empty' if a == b else 'inverted'} "
                         f"(need low < high)")
    if kind == "normal" and not b > 0:
        raise ValueError(f"{name}: normal std must be > 0, got {b:g}")
    return kind, (a, b)


def parse_dimensions(section: str, given, names: Sequence[str]) -> Dict[str, Tuple[str, tuple]]:
    """The ``[section]`` table (name = number or distribution) as name -> ``(kind, args)``, in the order
    of ``names``; ValueError on an unknown name or a malformed value."""
    if given is None:
        return {}
    if not isinstance(given, Mapping):
        raise ValueError(f"[{section}] must be a table of name = value, got {given!r}")
    unknown = sorted(set(given) - set(names))
    if unknown:
        raise ValueError(f"[{section}]: unknown name(s) {unknown}; valid: {', '.join(names)}")
    # Canonical order (the list's): the draws and the grid do not depend on the order of the file.
    return {n: _dimension(f"{section}.{n}", given[n]) for n in names if n in given}
