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
    "InfanteRich",
    "KinematicController",
    "Line",
    "Path",
    "Polynomial",
    "RobustController",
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

@final
class InfanteRich:
    """The Infante model plus unmodelled terms (LJ08 section III-D): a Munk yaw
    moment ``munk``·u·v (kg), quadratic yaw damping ``N_rr``·r|r| (kg m²), the
    surge Coriolis term m_v v r and sign-correct surge drag. The defaults
    (munk = 150, N_rr = -500) are placeholders (PARAMETERS.md [G])."""

    def __new__(cls, base: Infante, *, munk: float = ..., N_rr: float = ..., surge_coriolis: bool = True) -> Self: ...
    @property
    def params(self) -> dict[str, Any]:
        """The base model's 13 parameters plus munk, N_rr (float) and surge_coriolis (bool)."""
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

@final
class RobustController:
    """LJ08 robust hybrid adaptive/switching controller (SPEC section 6):
    ``step(state, dt) -> (F, Gamma)``.

    The initial p-hat, d-hat come from ``model``; ``q1``, ``q2``, ``q3`` are
    the switching bounds [lo, hi] (q3 hi < 1); ``lambda_p`` (7), ``lambda_d``
    (3) the adaptation gains (>= 0); ``variant`` "paper" or "lyapunov";
    ``q3_rule`` "derived" or "lj08_printed"; ``switching = False`` holds q-hat
    at the model's q; ``dwell_time`` (s) and ``hysteresis`` (one value or
    three) limit the switching; ``p_bounds`` (7 x [lo, hi]) and ``d_bounds``
    (3 x [lo, hi]), given together, project the estimates.
    """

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
        q1: Sequence[float] = ...,
        q2: Sequence[float] = ...,
        q3: Sequence[float] = ...,
        lambda_p: Sequence[float] = ...,
        lambda_d: Sequence[float] = ...,
        variant: str = "paper",
        q3_rule: str = "derived",
        switching: bool = True,
        dwell_time: float = 0.0,
        hysteresis: float | Sequence[float] | None = None,
        p_bounds: Sequence[Sequence[float]] | None = None,
        d_bounds: Sequence[Sequence[float]] | None = None,
    ) -> Self: ...
    def step(self, state: Sequence[float], dt: float) -> tuple[float, float]: ...
    @property
    def diagnostics(self) -> dict[str, Any]:
        """Of the last tick: the keys of DynamicController.diagnostics plus
        q_hat, p_hat, d_hat (lists) and switches (list of 3 ints)."""
    @property
    def q_hat(self) -> list[float]:
        """Current (q-hat1, q-hat2, q-hat3)."""
    @property
    def p_hat(self) -> list[float]:
        """Current estimates of [m_r, m_r q3, m_r q1, m_r q2, N_v, N_v|v|, N_r]."""
    @property
    def d_hat(self) -> list[float]:
        """Current estimates of [m_u, X_uu, X_vv]."""
    @property
    def switches(self) -> list[int]:
        """Switches of each q-hat_i so far."""
    @property
    def mu(self) -> float:
        """The current virtual-target parameter."""
    def reset(self) -> None:
        """Restore the initial state (mu0, estimates from the model)."""
    @staticmethod
    def p_of(model: Infante) -> list[float]:
        """p = [m_r, m_r q3, m_r q1, m_r q2, N_v, N_v|v|, N_r] of a model."""
    @staticmethod
    def d_of(model: Infante) -> list[float]:
        """d = [m_u, X_uu, X_vv] of a model."""

def simulate_2d(
    plant: Infante | InfanteRich,
    controller: KinematicController | DynamicController | RobustController,
    initial: Sequence[float],
    dt: float,
    duration: float,
    substeps: int = 1,
) -> dict[str, Any]:
    """Whole run with the GIL released.

    Keys: the float64 arrays of :data:`COLUMNS_2D` (t, x, y, psi, u, v, r, mu,
    s1, y1, psi_e, delta, F, Gamma, eps, V, vt, denominator), ``psi_wraps``
    (int), plus ``status`` (str), ``message`` (str) and ``fail_step`` (int or
    None). With a RobustController also ``q_hat`` (N, 3), ``p_hat`` (N, 7),
    ``d_hat`` (N, 3) arrays and ``switches`` (list of 3 ints). The kinematic
    controller needs the Infante plant. A failed run never raises.
    """
