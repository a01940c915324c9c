"""The papers' reproduction, apart from the library: the named scenarios (:mod:`.scenarios`), what
each paper claims and what the engine measures (:mod:`.claims`) and the software-in-the-loop flight
(:mod:`.sil`).

>>> from quadcopter.papers import claims, scenarios
>>> rows = claims.measure("tang-phelps-lqr", scenarios.get("tang-phelps-lqr").run())
>>> rows[0].verdict
'yes'
"""
from . import claims, scenarios, sil

__all__ = ["claims", "scenarios", "sil"]
