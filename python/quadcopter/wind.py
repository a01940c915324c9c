"""Wind models as deterministic functions of time (and a seed), world frame: ``Constant``, ``Gust``
(MIL-F-8785C's 1 - cosine), ``Dryden`` (MIL-F-8785C turbulence, one seeded realisation) and their
``Sum`` (``a + b``). Each has ``velocity(t)``: (3,) for a number, (n, 3) for an array of n times.
The C++ classes are ``quadcopter::wind`` (include/quadcopter/disturbance/wind.hpp); docs/wind.md
derives the spectra and the realisation.
"""
from ._core import WindConstant as Constant
from ._core import WindDryden as Dryden
from ._core import WindGust as Gust
from ._core import WindSum as Sum

__all__ = ["Constant", "Dryden", "Gust", "Sum"]
