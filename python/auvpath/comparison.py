"""Compatibility: ``auvpath.comparison`` is :mod:`auvpath.study.compare` (the same module object)."""

from __future__ import annotations

import importlib
import sys

sys.modules[__name__] = importlib.import_module("auvpath.study.compare")
