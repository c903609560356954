"""The names of the figures (no matplotlib: :mod:`auvpath.study` lists them
without drawing)."""

from __future__ import annotations

__all__ = ["QUANTITIES", "QUANTITIES_3D"]

#: Quantities :meth:`Comparison.plot` draws (the estimates only when a run has them).
QUANTITIES = ("trajectory", "y1", "s1", "u", "F", "Gamma", "q_hat", "p_hat", "d_hat")
#: Quantities :meth:`Comparison.plot` draws for 3-D runs.
QUANTITIES_3D = ("trajectory3d", "projections", "cross_track", "xe", "u", "theta", "tau_u", "tau_q", "tau_r")
