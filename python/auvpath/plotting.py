"""Compatibility: :mod:`auvpath.plots` (imports matplotlib, as it always did)."""

from __future__ import annotations

from auvpath.plots import *  # every public name, loaded now
from auvpath.plots import __all__  # noqa: F401
