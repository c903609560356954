"""Studies of several runs: comparisons (and, to come, sweeps over any scenario key)."""

from __future__ import annotations

from auvpath.study.compare import COLUMNS, COLUMNS_3D, QUANTITIES, QUANTITIES_3D, Comparison, compare

__all__ = ["COLUMNS", "COLUMNS_3D", "QUANTITIES", "QUANTITIES_3D", "Comparison", "compare"]
