"""Checks of plain Python values shared by the package's modules (no NumPy arrays: those are C++'s)."""
from __future__ import annotations

import math

import numpy as np


def number(v, what: str) -> float:
    """``v`` as a float; ValueError naming ``what`` unless it is a finite real number (not a bool)."""
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise ValueError(f"{what} must be a number, got {v!r}")
    v = float(v)
    if not math.isfinite(v):
        raise ValueError(f"{what} must be finite, got {v}")
    return v
