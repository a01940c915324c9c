"""The papers' reproduction, apart from the library: the named scenarios (:mod:`.scenarios`), what
each paper claims and what the engine measures (:mod:`.claims`), the software-in-the-loop flight
(:mod:`.sil`) and the papers' figures (:mod:`.figures`, matplotlib). ``python -m quadcopter`` and
``make demo`` load it; ``import quadcopter`` does not.

>>> from quadcopter.papers import claims, scenarios
>>> rows = claims.measure("tang-phelps-lqr", scenarios.get("tang-phelps-lqr").run())
>>> rows[0].verdict
'yes'
"""
from . import claims, figures, scenarios, sil  # figures imports matplotlib only when drawing

__all__ = ["claims", "figures", "scenarios", "sil"]
