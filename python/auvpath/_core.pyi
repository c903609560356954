"""Type stubs of the compiled core ``auvpath._core`` (binding contract: 2-D).

All numbers are SI floats, angles in radians. Sequences may be tuples, lists
or numpy arrays. Bad values raise :class:`auvpath.errors.ConfigError` whose
``key`` is the bare field name (``"k1"``, ``"radius"``, ``"q3"``); step-level
trouble raises :class:`auvpath.errors.SimulationError`.
"""

from collections.abc import Sequence
from typing import Any, ClassVar, Self, TypeAlias, final

import numpy as np
from numpy.typing import NDArray
from typing_extensions import disjoint_base

_Vec2: TypeAlias = tuple[float, float]
_State: TypeAlias = tuple[float, float, float, float, float, float]

__all__ = [
    "COLUMNS_2D",
    "Circle",
    "DynamicController",
    "Infante",
    "KinematicController",
    "Line",
    "Path",
    "Polynomial",
    "Waypoints",
    "simulate_2d",
]

#: Names of the arrays ``simulate_2d`` returns, in order.
COLUMNS_2D: list[str]

@final
class Infante:
    """Infante AUV, simplified horizontal model (LS07 eq. 3).

    Keyword arguments override the preset parameters (PARAMETERS.md).
    """

    PARAMETER_NAMES: ClassVar[list[str]]
    def __new__(
        cls,
        *,
        m: float = ...,
        Iz: float = ...,
        X_udot: float = ...,
        Y_vdot: float = ...,
        N_rdot: float = ...,
        X_uu: float = ...,
        X_vv: float = ...,
        Y_v: float = ...,
        Y_vv: float = ...,
        Y_r: float = ...,
        N_v: float = ...,
        N_vv: float = ...,
        N_r: float = ...,
    ) -> Self: ...
    @staticmethod
    def defaults() -> dict[str, float]:
        """The preset parameters (PARAMETERS.md, Infante)."""
    @property
    def params(self) -> dict[str, float]:
        """All 13 parameters of this model."""
    @property
    def q1(self) -> float:
        """Y_v / m_v."""
    @property
    def q2(self) -> float:
        """Y_v|v| / m_v."""
    @property
    def q3(self) -> float:
        """m_ur / m_v."""
    @property
    def masses(self) -> tuple[float, float, float, float]:
        """Derived masses (m_u, m_v, m_r, m_ur)."""
    def derivative(self, state: Sequence[float], command: Sequence[float]) -> _State:
        """State derivative for state (x, y, psi, u, v, r) and command (F, Gamma)."""
    def step(self, state: Sequence[float], command: Sequence[float], dt: float, substeps: int = 1) -> _State:
        """One control period: ``substeps`` RK4 steps over ``dt``, command held."""

@disjoint_base
class Path:
    """Base class of the planar paths (not constructible). ``mu`` is the path's own parameter."""

    def point(self, mu: float) -> tuple[_Vec2, _Vec2, _Vec2, _Vec2]:
        """(P, P', P'', P''') at ``mu``, each an (x, y) tuple."""
    def frame(self, mu: float) -> dict[str, float]:
        """Serret-Frenet frame at ``mu``: keys x, y, psi_f, cc, gc, speed."""
    def sample(self, mu: NDArray[np.float64]) -> NDArray[np.float64]:
        """Positions P(mu) at every mu of a 1-D float64 array: shape (N, 2)."""

@final
class Line(Path):
    """Straight line through ``start`` with ``heading`` (rad); mu = arc length from ``start``."""

    def __new__(cls, start: Sequence[float], heading: float) -> Self: ...

@final
class Circle(Path):
    """Circle about ``center`` with ``radius`` (m); mu = arc length from center + R (1, 0)."""

    def __new__(cls, center: Sequence[float], radius: float, clockwise: bool = False) -> Self: ...

@final
class Polynomial(Path):
    """x(mu) = sum x[i] mu^i, y(mu) = sum y[i] mu^i."""

    def __new__(cls, x: Sequence[float], y: Sequence[float]) -> Self: ...

@final
class Waypoints(Path):
    """Quintic C4 spline through waypoints; mu = cumulative chord length."""

    def __new__(cls, points: Sequence[Sequence[float]]) -> Self: ...
    @property
    def knots(self) -> list[float]:
        """mu at each waypoint."""

@final
class KinematicController:
    """LS07 Prop. 1: ``step(state, dt) -> (u_cmd, r_cmd)``."""

    def __new__(
        cls,
        model: Infante,
        path: Path,
        *,
        u_d: float = 1.0,
        k1: float = 1.0,
        k2: float = 1.0,
        k_delta: float = 1.0,
        psi_a: float = ...,
        mu0: float = 0.0,
    ) -> Self: ...
    def step(self, state: Sequence[float], dt: float) -> tuple[float, float]: ...
    @property
    def diagnostics(self) -> dict[str, float]:
        """Of the last tick: mu, s1, y1, psi_e, delta, eps, V, sdot, vt, denominator, psi_wraps."""
    @property
    def mu(self) -> float:
        """The current virtual-target parameter."""
    def reset(self) -> None:
        """Restore mu0."""

@final
class DynamicController:
    """LS07 Prop. 2 (backstepping): ``step(state, dt) -> (F, Gamma)``."""

    def __new__(
        cls,
        model: Infante,
        path: Path,
        *,
        u_d: float = 1.0,
        k1: float = 1.0,
        k2: float = 1.0,
        k3: float = 1.0,
        k4: float = 1.0,
        k5: float = 1.0,
        k_delta: float = 1.0,
        psi_a: float = ...,
        mu0: float = 0.0,
    ) -> Self: ...
    def step(self, state: Sequence[float], dt: float) -> tuple[float, float]: ...
    @property
    def diagnostics(self) -> dict[str, float]:
        """Of the last tick: mu, s1, y1, psi_e, delta, eps, V, sdot, vt, denominator, psi_wraps."""
    @property
    def mu(self) -> float:
        """The current virtual-target parameter."""
    def reset(self) -> None:
        """Restore mu0."""

def simulate_2d(
    plant: Infante,
    controller: KinematicController | DynamicController,
    initial: Sequence[float],
    dt: float,
    duration: float,
    substeps: int = 1,
) -> dict[str, Any]:
    """Whole run with the GIL released.

    Keys: the float64 arrays of :data:`COLUMNS_2D` (t, x, y, psi, u, v, r, mu,
    s1, y1, psi_e, delta, F, Gamma, eps, V, vt, denominator), plus ``status``
    (str), ``message`` (str) and ``fail_step`` (int or None). A failed run
    never raises.
    """
