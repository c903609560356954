"""Compatibility: :mod:`auvpath.results` (the Result of a run)."""

from __future__ import annotations

from auvpath.results.result import CHANNELS_3D, DEFAULT_THRESHOLD, TAIL_3D, Z21_SUDDEN_WINDOW, Result

__all__ = ["CHANNELS_3D", "DEFAULT_THRESHOLD", "TAIL_3D", "Z21_SUDDEN_WINDOW", "Result"]
