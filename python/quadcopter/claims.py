"""Deprecated: moved to :mod:`quadcopter.papers.claims` (this alias is kept for one release)."""
import sys

from ._compat import moved_module

sys.modules[__name__] = moved_module(__name__)
