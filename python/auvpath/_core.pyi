"""Type stubs of the compiled core ``auvpath._core`` (binding contract: 2-D and 3-D).

All numbers are SI floats, angles in radians. Sequences may be tuples, lists
or numpy arrays. Bad values raise :class:`auvpath.errors.ConfigError` whose
``key`` is the bare field name (``"k1"``, ``"radius"``, ``"q3"``); step-level
trouble raises :class:`auvpath.errors.SimulationError`.
"""

from collections.abc import Mapping, Sequence
from typing import Any, ClassVar, Self, TypeAlias, final

import numpy as np
from numpy.typing import NDArray
from typing_extensions import disjoint_base

_Vec2: TypeAlias = tuple[float, float]
_State: TypeAlias = tuple[float, float, float, float, float, float]

__all__ = [
    "CHANNELS_3D",
    "COLUMNS_2D",
    "COLUMNS_3D",
    "COLUMNS_6DOF",
    "COLUMNS_6DOF_ACTUATED",
    "COLUMNS_STEERED",
    "COLUMNS_STEERED3",
    "METRICS_2D",
    "METRIC_FLAGS_2D",
    "ActuatorDynamics",
    "Circle",
    "Current",
    "Disturbance",
    "DoPan",
    "DoPanPlant",
    "DynamicController",
    "FsmcController",
    "FuzzyController",
    "Helix",
    "Infante",
    "InfanteRich",
    "KinematicController",
    "Line",
    "Line3",
    "Los3Controller",
    "LosController",
    "OpenLoop",
    "Path",
    "Path3",
    "Polyline3",
    "Polynomial",
    "Remus100",
    "RobustController",
    "SupervisedController",
    "Waypoints",
    "Waypoints3",
    "batch_threads",
    "metrics_2d",
    "presets",
    "remus100_design_params",
    "remus100_do_pan_params",
    "simulate_2d",
    "simulate_3d",
    "simulate_3d_realistic",
    "simulate_6dof",
    "simulate_6dof_actuated",
    "simulate_batch_2d",
    "simulate_steered",
    "simulate_steered3",
]

#: Names of the arrays ``simulate_2d`` returns, in order.
COLUMNS_2D: list[str]
#: Names of the 1-D arrays ``simulate_3d`` returns, in order.
COLUMNS_3D: list[str]
#: Names of the arrays ``simulate_6dof`` returns, in order.
COLUMNS_6DOF: list[str]
#: Names of the arrays ``simulate_6dof_actuated`` returns: :data:`COLUMNS_6DOF` and the applied
#: propeller and fin forces tau_X, tau_Y, tau_Z (N), tau_K, tau_M, tau_N (N m), body axes.
COLUMNS_6DOF_ACTUATED: list[str]
#: Names of the arrays ``simulate_steered`` returns, in order.
COLUMNS_STEERED: list[str]
#: Names of the arrays ``simulate_steered3`` returns, in order.
COLUMNS_STEERED3: list[str]
#: The actuated channels of the 3-D vehicle (columns; ``<name>_applied`` after saturation).
CHANNELS_3D: list[str]

def presets() -> dict[str, dict[str, dict[str, Any]]]:
    """Every default and preset of the core, keyed by scenario section and key.

    ``{"vehicle": {"infante", "infante_rich", "do_pan"}, "controller": {"ls07",
    "robust", "fuzzy": {config: ...}, "fsmc": {config: ...}}}``; the scenario
    schema builds its defaults from it.
    """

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
        u_d: float = ...,
        k1: float = ...,
        k2: float = ...,
        k_delta: float = ...,
        psi_a: float = ...,
        mu0: float = 0.0,
        velocity: str = "water",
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
        u_d: float = ...,
        k1: float = ...,
        k2: float = ...,
        k3: float = ...,
        k4: float = ...,
        k5: float = ...,
        k_delta: float = ...,
        psi_a: float = ...,
        mu0: float = 0.0,
        velocity: str = "water",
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
class LosController:
    """Line-of-sight guidance (SPEC section 12) with a yaw autopilot and the
    LS07 surge law: ``step(state, dt) -> (F, Gamma)``.

    ``guidance`` "plos", "ilos" or "alos"; ``form`` "heading" or "course"
    (PLOS); ``lookahead`` Delta (m); ``kappa`` (ILOS); ``gamma`` (1/m^2),
    ``beta_max`` (rad, ALOS); yaw autopilot ``k_psi``, ``k_r``, ``k_i``;
    ``rate_filter`` T_f (s) of the r_d-dot filter; ``u_d``, ``k4`` (surge);
    ``k2`` (virtual target).
    """

    def __new__(
        cls,
        model: Infante,
        path: Path,
        *,
        guidance: str = "alos",
        form: str = "heading",
        lookahead: float = ...,
        kappa: float = ...,
        gamma: float = ...,
        beta_max: float = ...,
        k_psi: float = ...,
        k_r: float = ...,
        k_i: float = ...,
        rate_filter: float = ...,
        u_d: float = ...,
        k4: float = ...,
        k2: float = ...,
        mu0: float = 0.0,
    ) -> Self: ...
    def step(self, state: Sequence[float], dt: float) -> tuple[float, float]: ...
    @property
    def diagnostics(self) -> dict[str, float]:
        """Of the last tick: those of the other 2-D controllers (delta =
        ssa(psi_d - psi_F), eps = r - r_d) plus psi_d, r_d, rdot_d, psi_tilde,
        estimate."""
    @property
    def mu(self) -> float:
        """The current virtual-target parameter."""
    @property
    def estimate(self) -> float:
        """y_int (ILOS, m), beta_hat (ALOS, rad), 0 for PLOS."""
    def reset(self) -> None:
        """Restore mu0 and zero the estimate, the yaw integral and the filter."""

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
    (3 x [lo, hi]), given together, project the estimates; ``anti_windup``
    (default on) freezes the estimates of a saturated input (when the loop
    reports the applied command, e.g. ``simulate_2d(limits=...)``);
    ``velocity`` "water" or "ground" (the kinematic layer's velocity, as for
    the dynamic controller).
    """

    def __new__(
        cls,
        model: Infante,
        path: Path,
        *,
        u_d: float = ...,
        k1: float = ...,
        k2: float = ...,
        k3: float = ...,
        k4: float = ...,
        k5: float = ...,
        k_delta: float = ...,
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
        anti_windup: bool = True,
        velocity: str = "water",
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

@final
class Current:
    """An ocean current for the 2-D plants (SPEC section 13), inertial frame, m/s:
    the plants' u, v stay water-relative, the kinematics add the current.
    Build with the static methods."""

    @staticmethod
    def constant(velocity: Sequence[float]) -> Current:
        """A constant current (vx, vy), m/s."""
    @staticmethod
    def series(t: Sequence[float], velocity: Sequence[Sequence[float]]) -> Current:
        """A current sampled at the times ``t`` (increasing), linearly
        interpolated, held outside."""
    def velocity(self, t: float) -> list[float]:
        """V_c(t), m/s."""

def simulate_2d(
    plant: Infante | InfanteRich,
    controller: KinematicController | DynamicController | RobustController | LosController,
    initial: Sequence[float],
    dt: float,
    duration: float,
    substeps: int = 1,
    current: Current | None = None,
    *,
    limits: Sequence[float] | None = None,
    sensors: tuple[Sequence[float], int, float] | None = None,
    faults: tuple[float, float, Sequence[float]] | None = None,
    seed: int = 0,
    outages: Sequence[Sequence[float]] | None = None,
) -> dict[str, Any]:
    """Whole run with the GIL released; in the ``current`` if given (else
    still water).

    Keys: the float64 arrays of :data:`COLUMNS_2D` (t, x, y, psi, u, v, r, mu,
    s1, y1, psi_e, delta, F, Gamma, eps, V, vt, denominator), ``psi_wraps``
    (int), plus ``status`` (str), ``message`` (str) and ``fail_step`` (int or
    None). With a RobustController also ``q_hat`` (N, 3), ``p_hat`` (N, 7),
    ``d_hat`` (N, 3) arrays and ``switches`` (list of 3 ints). With a
    LosController also ``psi_d``, ``r_d`` and ``y_int`` (ILOS) or ``beta_hat``
    (ALOS). The kinematic
    controller needs the Infante plant. A failed run never raises.

    Realistic conditions (SPEC section 13; any of them selects the realistic
    loop): ``limits`` = (F_max, Gamma_max, F_rate_max, Gamma_rate_max), inf for
    none; ``sensors`` = (noise std devs of the 6 states, latency in ticks,
    dropout probability); ``outages`` = scheduled outage windows
    [[start, end], ...] s (at most 8: no measurement while start <= t < end);
    ``faults`` = (timeout, gap_limit, safe_command);
    ``seed`` of the sensors' random stream. Such a run also returns
    ``F_applied``, ``Gamma_applied``, ``fault_status`` (0 ok, 1 hold, 2 stale,
    3 recovered), ``y1_measured`` (NaN where the law did not run) and
    ``faults`` (dict: ok, hold, stale, recovered, dropouts; robust: also
    ``frozen``, ticks of adaptation undone for F, Gamma; LOS: ``frozen`` =
    [0, ticks of integrator updates undone for Gamma]); its s1, y1, psi_e
    are the true state's (psi_e of the ground velocity for a controller in
    ground mode). A ``current`` applies in the realistic loop too (the plant
    moves with it; the sensors report the water-relative u, v of a DVL in
    water-track).
    """

@final
class SupervisedController:
    """A 2-D controller under the fault policy (docs/realistic.md).

    ``step(state or None, dt) -> ((c0, c1), status)``, status ``"ok"``,
    ``"hold"`` (no valid measurement: the last command, states untouched),
    ``"stale"`` (none for longer than ``timeout`` s: ``safe_command``) or
    ``"recovered"`` (a valid one after a gap longer than ``gap_limit`` s: the
    virtual target re-initialised from the position). dt <= 0 or non-finite:
    ConfigError (key ``dt``). The controller is copied. Defaults: timeout
    1 s, gap_limit 0.5 s, safe_command (0, 0).
    """

    def __new__(
        cls,
        controller: KinematicController | DynamicController | RobustController | LosController,
        *,
        timeout: float = ...,
        gap_limit: float = ...,
        safe_command: Sequence[float] = ...,
    ) -> Self: ...
    def step(self, state: Sequence[float] | None, dt: float) -> tuple[tuple[float, float], str]: ...
    def observe_applied(self, commanded: Sequence[float], applied: Sequence[float]) -> None:
        """Anti-windup: the command the actuators applied for the last command."""
    def start_from(self, state: Sequence[float], applied: Sequence[float]) -> None:
        """Bumpless start from ``state`` with the actuators holding ``applied``."""
    def reset(self) -> None: ...
    @property
    def counts(self) -> dict[str, int]:
        """Ticks of each status: ok, hold, stale, recovered."""
    @property
    def mu(self) -> float: ...
    @property
    def p_hat(self) -> list[float] | None: ...
    @property
    def d_hat(self) -> list[float] | None: ...
    @property
    def los_state(self) -> tuple[float, float] | None:
        """The LOS controller's (yaw integral, y_int or beta-hat); None for the others."""

def simulate_batch_2d(
    plants: Sequence[Infante | InfanteRich],
    controllers: Sequence[KinematicController | DynamicController | RobustController | LosController],
    initials: Sequence[Sequence[float]],
    dt: Sequence[float],
    duration: Sequence[float],
    substeps: Sequence[int],
    threads: int | None = None,
    currents: Sequence[Current | None] | None = None,
    *,
    u_d: Sequence[float] | None = None,
    ilos: Sequence[tuple[float, float] | None] | None = None,
    threshold: float = 0.1,
    arrays: bool = True,
) -> dict[str, Any]:
    """A chunk of whole 2-D runs (one per entry of every argument) on a rayon
    pool of ``threads`` threads (default ``AUVPATH_NUM_THREADS``, else the
    cores), the GIL released. Each run is the plain loop of :func:`simulate_2d`
    (no actuator limits, sensors or fault policy: those runs take simulate_2d).

    Columnar keys: the float64 arrays of :data:`COLUMNS_2D`, all runs
    concatenated, run i at ``offsets[i]:offsets[i + 1]`` (``offsets``: int64,
    runs + 1); with a RobustController among them also ``q_hat``, ``p_hat``,
    ``d_hat`` (NaN rows for the other runs); with a LosController among them
    also ``psi_d``, ``r_d``, ``los_estimate`` (NaN rows for the others). Each
    run in its entry of ``currents`` (None: still water). Per run (lists):
    ``status``, ``message``, ``fail_step``, ``psi_wraps``, ``switches`` (3
    ints, or None), ``los`` (bool), ``los_estimate_name`` (``"y_int"``,
    ``"beta_hat"`` or None); ``samples`` (int64, the samples of each run).

    With ``u_d`` (each run's desired surge speed) the runs' metrics are
    computed on the pool too (:func:`metrics_2d`'s, settling band
    ``threshold``; ``ilos`` the (kappa, lookahead) of each ILOS run):
    ``metrics`` is a dict of one float64 array per name of
    :data:`METRICS_2D` (NaN where undefined, and for an invalid run) and of
    :data:`METRIC_FLAGS_2D` (1.0, 0.0, or NaN for an invalid run). With
    ``arrays = False`` the per-sample arrays are not returned (``offsets``
    all 0): a metrics-only chunk, whose runs record nothing (their metrics
    accumulated as they go, the same values bit for bit; a run that stops
    early is run again with its record).
    A run that fails, or whose loop settings are out of range
    (``status = "config_error"``), is an entry, never an exception; a wrong
    object type raises TypeError. The pool is rebuilt in a forked child.
    """

def batch_threads(threads: int | None = None) -> int:
    """The threads a batch would use (``threads``, ``AUVPATH_NUM_THREADS``, the cores)."""

#: Names of the real-valued 2-D run metrics of :func:`metrics_2d`, in order.
METRICS_2D: list[str]
#: Names of its two flags (``vt_positive``, ``denominators_positive``).
METRIC_FLAGS_2D: list[str]

def metrics_2d(
    arrays: Mapping[str, Any],
    samples: int,
    completed: bool,
    threshold: float = 0.1,
    u_d: float | None = None,
    ilos: tuple[float, float] | None = None,
) -> dict[str, float | bool | None]:
    """The metrics of a 2-D run (``auv_core::metrics``; ``Result.metrics()``
    and the batch kernel both call it) from its float64 arrays (``t``,
    ``s1``, ``y1``, ``u``, ``psi_e``, ``F``, ``Gamma``, ``vt``,
    ``denominator``, ``beta_hat``, ``y_int``; a missing one makes its
    metrics None) of ``samples`` samples each. ``completed``: the run
    reached its end (else no settling time); ``u_d``: the desired surge
    speed (None: no speed-error metrics); ``ilos``: (kappa, lookahead) of an
    ILOS run. Raises ValueError for an array of another length."""

# ---------------------------------------------------------------------- 3-D

_Vec3: TypeAlias = tuple[float, float, float]

@final
class DoPan:
    """The 5-DOF Do & Pan AUV of Z21 (SPEC section 7; PARAMETERS.md).

    Keyword arguments override the preset (kg, kg m², kg/s, kg/m, kg s/m², N,
    m, N, N m). GM_L = 0.1 m is a documented placeholder. Rejected: non-finite
    values, masses <= 0, damping < 0, W <= 0, saturation limits <= 0.
    """

    PARAMETER_NAMES: ClassVar[list[str]]
    def __new__(
        cls,
        *,
        m11: float = ...,
        m22: float = ...,
        m33: float = ...,
        m55: float = ...,
        m66: float = ...,
        d11: float = ...,
        d22: float = ...,
        d33: float = ...,
        d55: float = ...,
        d66: float = ...,
        d_u2: float = ...,
        d_v2: float = ...,
        d_v3: float = ...,
        d_w2: float = ...,
        d_w3: float = ...,
        W: float = ...,
        GM_L: float = ...,
        tau_u_max: float = ...,
        tau_q_max: float = ...,
        tau_r_max: float = ...,
    ) -> Self: ...
    @staticmethod
    def defaults() -> dict[str, float]:
        """The preset parameters."""
    @property
    def params(self) -> dict[str, float]:
        """All parameters of this vehicle."""
    @property
    def limits(self) -> _Vec3:
        """Saturation limits (tau_u_max, tau_q_max, tau_r_max): N, N m, N m."""
    def saturate(self, command: Sequence[float]) -> _Vec3:
        """The saturated (applied) forces for a command (tau_u, tau_q, tau_r)."""

@final
class Disturbance:
    """A disturbance of the 5-DOF plant (plant-side; controllers never read
    it). Build with the static methods."""

    @staticmethod
    def none() -> Disturbance:
        """No disturbance."""
    @staticmethod
    def z21(sudden: bool = False) -> Disturbance:
        """Z21 eq. 42, with the 100-105 s sudden extra if ``sudden``."""
    @staticmethod
    def current(velocity: Sequence[float]) -> Disturbance:
        """A constant ocean current, inertial NED velocity (m/s)."""
    @staticmethod
    def series(t: Sequence[float], values: Sequence[Sequence[float]]) -> Disturbance:
        """Generalized forces (tau_du, tau_dv, tau_dw, tau_dq, tau_dr) at the
        times ``t`` (increasing), linearly interpolated, held outside."""
    @staticmethod
    def current_series(t: Sequence[float], velocity: Sequence[Sequence[float]]) -> Disturbance:
        """An ocean current (inertial NED, m/s) sampled at the times ``t``
        (increasing), linearly interpolated, held outside."""
    @property
    def kind(self) -> str:
        """The kind: "none", "z21", "current", "series" or "current_series"."""
    def forces(self, t: float, vehicle: DoPan) -> list[float]:
        """The five generalized disturbance forces at time ``t`` on ``vehicle``."""

@final
class DoPanPlant:
    """The plant a 3-D simulation integrates: vehicle + disturbance, saturating the commands."""

    def __new__(cls, vehicle: DoPan, disturbance: Disturbance | None = None) -> Self: ...
    def derivative(self, state: Sequence[float], command: Sequence[float], t: float = 0.0) -> list[float]:
        """State derivative for state (x, y, z, theta, psi, u, v, w, q, r),
        commanded (tau_u, tau_q, tau_r) and time ``t`` (the disturbance's)."""
    def step(
        self, state: Sequence[float], command: Sequence[float], dt: float, t: float = 0.0, substeps: int = 1
    ) -> list[float]:
        """One control period from time ``t``: ``substeps`` RK4 steps over ``dt``, command held."""
    def applied(self, command: Sequence[float]) -> _Vec3:
        """The forces that act for a command (saturated)."""
    def water_velocity(self, state: Sequence[float], t: float = 0.0) -> _Vec3 | None:
        """In a current, the velocity relative to the water (u_r, v_r, w_r) of
        ``state`` at time ``t`` (the state's ν is over ground); None without one."""

@disjoint_base
class Path3:
    """Base class of the 3-D paths (not constructible). ``varpi`` is the path's own parameter."""

    def point(self, varpi: float) -> tuple[list[float], list[float], list[float], list[float]]:
        """(P, P', P'', P''') at ``varpi``, each [x, y, z]."""
    def frame(self, varpi: float) -> dict[str, float]:
        """Path frame at ``varpi``: keys x, y, z, psi_p, theta_p, c1, c2, speed."""
    def sample(self, varpi: NDArray[np.float64]) -> NDArray[np.float64]:
        """Positions P(varpi) at every varpi of a 1-D float64 array: shape (N, 3)."""

@final
class Line3(Path3):
    """Straight line from ``start`` along ``direction`` (non-zero); varpi = arc length from ``start``."""

    def __new__(cls, start: Sequence[float], direction: Sequence[float]) -> Self: ...

@final
class Helix(Path3):
    """x = cx + R cos(c varpi), y = cy + R sin(c varpi), z = z0 + dz varpi (R > 0, c != 0)."""

    def __new__(cls, radius: float, c: float, z0: float, dz: float, center: Sequence[float] = ...) -> Self: ...

@final
class Waypoints3(Path3):
    """Quintic C4 spline through 3-D waypoints; varpi = cumulative chord length."""

    def __new__(cls, points: Sequence[Sequence[float]]) -> Self: ...
    @property
    def knots(self) -> list[float]:
        """Varpi at each waypoint."""

@final
class Polyline3(Path3):
    """Straight legs between 3-D waypoints; varpi = arc length. The 3-D LOS
    controller moves its target to the next leg when the vehicle is within
    ``switch_radius`` of the next waypoint (MSS's R_switch) or passes the
    leg's end."""

    def __new__(cls, points: Sequence[Sequence[float]], switch_radius: float = 0.0) -> Self: ...
    @property
    def knots(self) -> list[float]:
        """Varpi at each waypoint (the cumulative leg lengths)."""

@final
class FuzzyController:
    """Z21 indirect adaptive fuzzy controller with input saturation (SPEC
    sections 8-9): ``step(state, dt) -> (tau_u, tau_q, tau_r)`` (commanded,
    before saturation). ``config = "practical"`` (the working design: the
    certainty-equivalent law in acceleration units), ``"practical_si"``
    (issue 4's design: the boundary-layer bound law in SI units) or
    ``"paper"`` (Z21 as printed); every keyword left ``None`` takes the
    preset's value (``units``: ``"acceleration"`` for ``"practical"``,
    ``"si"`` otherwise). ``rate_limit`` 0 or inf: no limit. ``boundary`` and
    ``g_max`` belong to the practical laws, ``dead_zone`` to
    ``"practical"``. ``model`` gives the inertia scale of
    ``units = "acceleration"`` (default: the Do & Pan preset). ``velocity``:
    the kinematic layer's velocity in a current, ``"water"`` (the
    water-relative one, as the kinetic layer) or ``"ground"`` (the state's
    ν, over ground)."""

    def __new__(
        cls,
        path: Path3,
        *,
        config: str = "practical",
        varpi0: float = 0.0,
        flow_rates: str | None = None,
        u_d: float | None = None,
        k1: float | None = None,
        k2: float | None = None,
        k3: float | None = None,
        psi_a: float | None = None,
        theta_a: float | None = None,
        k_psi: float | None = None,
        k_theta: float | None = None,
        gamma: float | None = None,
        rate_limit: float | None = None,
        cos_theta_e: bool | None = None,
        t_f: float | None = None,
        pitch_limit: float | None = None,
        k4: float | None = None,
        k5: float | None = None,
        k6: float | None = None,
        zeta_xiu: float | None = None,
        zeta_Du: float | None = None,
        zeta_gu: float | None = None,
        zeta_xiq: float | None = None,
        zeta_Dq: float | None = None,
        zeta_gq: float | None = None,
        zeta_xir: float | None = None,
        zeta_Dr: float | None = None,
        zeta_gr: float | None = None,
        boundary: Sequence[float] | None = None,
        g_max: float | None = None,
        dead_zone: Sequence[float] | None = None,
        g0: Sequence[float] | None = None,
        D0: Sequence[float] | None = None,
        span: Sequence[float] | None = None,
        units: str | None = None,
        model: DoPan | None = None,
        velocity: str = "water",
    ) -> Self: ...
    def step(self, state: Sequence[float], dt: float) -> _Vec3:
        """One tick: the commanded forces at ``state``; adapts and advances varpi by ``dt``."""
    @property
    def diagnostics(self) -> dict[str, Any]:
        """Of the last tick: varpi, xe, ye, ze, psi_e, theta_e, psi_app,
        theta_app, alpha, beta, alphadot, betadot, vt, sdot, u_d, q_d, r_d, V,
        u_e, q_e, r_e (floats) and D_hat, g_hat, fuzzy (3 per channel), xi_hat
        (3 lists of 7 weights)."""
    @property
    def varpi(self) -> float:
        """The current path parameter of the virtual target."""
    @property
    def uses_rates(self) -> bool:
        """Whether the controller reads the IMU (``flow_rates = "imu"``): then
        call ``observe_rates(plant.derivative(state, last_command, t))`` before each step."""
    def observe_rates(self, xdot: Sequence[float]) -> None:
        """Feed the plant's state derivative (IMU reading) for the next step."""
    def observe_water_velocity(self, nu_r: Sequence[float]) -> None:
        """Feed the water-relative velocity (u_r, v_r, w_r) that goes with the
        next step's state (``plant.water_velocity(state, t)`` in a current;
        without it a step uses the state's velocity)."""
    def reset(self) -> None:
        """Back to the initial state."""

@final
class FsmcController:
    """Fuzzy sliding-mode baseline (Z21 eq. 43-44, SPEC section 10) with the
    nominal ``model``: ``step(state, dt) -> (tau_u, tau_q, tau_r)``.
    ``config`` picks the kinematic layer ("practical" or "paper"); other
    keywords override (``None``: the preset's value); ``t_fd`` is the time
    constant of its filtered derivatives of q_d, r_d; ``velocity`` as
    FuzzyController's."""

    def __new__(
        cls,
        model: DoPan,
        path: Path3,
        *,
        config: str = "practical",
        varpi0: float = 0.0,
        flow_rates: str | None = None,
        u_d: float | None = None,
        k1: float | None = None,
        k2: float | None = None,
        k3: float | None = None,
        psi_a: float | None = None,
        theta_a: float | None = None,
        k_psi: float | None = None,
        k_theta: float | None = None,
        gamma: float | None = None,
        rate_limit: float | None = None,
        cos_theta_e: bool | None = None,
        t_f: float | None = None,
        pitch_limit: float | None = None,
        k1f: float | None = None,
        k2f: float | None = None,
        k3f: float | None = None,
        k4f: float | None = None,
        k5f: float | None = None,
        k6f: float | None = None,
        zeta_uf: float | None = None,
        zeta_qf: float | None = None,
        zeta_rf: float | None = None,
        span: Sequence[float] | None = None,
        t_fd: float | None = None,
        velocity: str = "water",
    ) -> Self: ...
    def step(self, state: Sequence[float], dt: float) -> _Vec3:
        """One tick: the commanded forces at ``state``; advances varpi by ``dt``."""
    @property
    def diagnostics(self) -> dict[str, Any]:
        """Of the last tick: the kinematic keys of FuzzyController.diagnostics
        and rho (rho-hat = xi-hat^T S, 3 per channel)."""
    @property
    def varpi(self) -> float:
        """The current path parameter of the virtual target."""
    @property
    def uses_rates(self) -> bool:
        """Whether the controller reads the IMU (see FuzzyController.uses_rates)."""
    def observe_rates(self, xdot: Sequence[float]) -> None:
        """Feed the plant's state derivative (IMU reading) for the next step."""
    def observe_water_velocity(self, nu_r: Sequence[float]) -> None:
        """Feed the water-relative velocity (see FuzzyController.observe_water_velocity)."""
    def reset(self) -> None:
        """Back to the initial state."""

@final
class Los3Controller:
    """3-D line-of-sight guidance (ALOS, ILOS; SPEC section 12, Fossen & Aguiar
    2024) with pitch, yaw and surge autopilots on the nominal ``model``:
    ``step(state, dt) -> (tau_u, tau_q, tau_r)`` (commanded, before saturation).

    ``guidance`` "alos" or "ilos"; lookaheads ``lookahead_h``, ``lookahead_v``
    (m); ALOS gains ``gamma_h``, ``gamma_v`` and projection ``projection_bound``
    M, ``projection_margin`` epsilon (rad); ILOS gains ``kappa_h``, ``kappa_v``;
    yaw ``k_psi``, ``k_r``, ``k_i_psi``, pitch ``k_theta``, ``k_q``,
    ``k_i_theta``; surge ``u_d``, ``k_u``; virtual target ``k_s``;
    ``rate_filter`` T_f (s) of the r_d-dot, q_d-dot filters.
    """

    def __new__(
        cls,
        model: DoPan,
        path: Path3,
        *,
        guidance: str = "alos",
        lookahead_h: float = ...,
        lookahead_v: float = ...,
        gamma_h: float = ...,
        gamma_v: float = ...,
        kappa_h: float = ...,
        kappa_v: float = ...,
        projection_bound: float = ...,
        projection_margin: float = ...,
        k_psi: float = ...,
        k_r: float = ...,
        k_i_psi: float = ...,
        k_theta: float = ...,
        k_q: float = ...,
        k_i_theta: float = ...,
        u_d: float = ...,
        k_u: float = ...,
        k_s: float = ...,
        rate_filter: float = ...,
        varpi0: float = 0.0,
    ) -> Self: ...
    def step(self, state: Sequence[float], dt: float) -> _Vec3:
        """One tick: the commanded forces at ``state``; advances varpi, the estimates and integrals by ``dt``."""
    @property
    def diagnostics(self) -> dict[str, float]:
        """Of the last tick: varpi, xe, ye, ze, psi_e, theta_e, alpha, beta, vt,
        sdot, psi_d, theta_d, psi_d_dot, theta_d_dot, q_d, r_d, q_d_dot, r_d_dot,
        and the estimates used (beta_hat, alpha_hat or y_int, z_int)."""
    @property
    def varpi(self) -> float:
        """The current path parameter of the virtual target."""
    @property
    def estimates(self) -> tuple[float, float]:
        """(beta_hat, alpha_hat) rad (ALOS) or (y_int, z_int) m (ILOS)."""
    @property
    def guidance(self) -> str:
        """The guidance law: "alos" or "ilos"."""
    def observe_water_velocity(self, nu_r: Sequence[float]) -> None:
        """Feed the water-relative velocity (u_r, v_r, w_r) that goes with the
        next step's state (``plant.water_velocity(state, t)`` in a current):
        the autopilots act on it (without it a step uses the state's velocity)."""
    def reset(self) -> None:
        """Back to the initial state."""

def simulate_3d(
    plant: DoPanPlant,
    controller: FuzzyController | FsmcController | Los3Controller,
    initial: Sequence[float],
    dt: float,
    duration: float,
    substeps: int = 1,
) -> dict[str, Any]:
    """Whole 3-D run with the GIL released; the plant and controller are not modified.

    ``initial`` = (x, y, z, theta, psi, u, v, w, q, r), ``|theta| < pi/2``
    (else ConfigError with key "initial.theta"). Keys: the float64 arrays of
    :data:`COLUMNS_3D`, plus (N, 3) arrays D_hat, g_hat, fuzzy (fuzzy
    controller) or rho (FSMC), or for the LOS controller psi_d, theta_d and
    beta_hat, alpha_hat (ALOS) or y_int, z_int (ILOS) (its psi_app, theta_app,
    alphadot, betadot, V are NaN), and ``status`` ("ok", "pitch_beyond_limit",
    "non_finite_estimate", ...), ``message``, ``fail_step``. A failed run
    never raises; it returns what it computed.
    """

def simulate_3d_realistic(
    plant: DoPanPlant,
    controller: FuzzyController | FsmcController | Los3Controller,
    initial: Sequence[float],
    dt: float,
    duration: float,
    substeps: int = 1,
    *,
    sensors: tuple[Sequence[float], int, float] | None = None,
    faults: tuple[float, float, Sequence[float]] | None = None,
    seed: int = 0,
    outages: Sequence[Sequence[float]] | None = None,
) -> dict[str, Any]:
    """A 3-D run in the realistic loop (SPEC section 13; docs/realistic.md), GIL released.

    ``sensors`` = (noise standard deviations of (x, y, z, theta, psi, u, v, w, q, r),
    latency in ticks, dropout probability) or None (the state itself); ``faults`` =
    (timeout s, gap_limit s, safe_command (tau_u, tau_q, tau_r)) or None (the defaults);
    ``seed``: the sensors' random stream. The controller sees the measurement. Keys: those
    of :func:`simulate_3d` (states and path errors of the true state), plus
    ``fault_status`` (0 ok, 1 hold, 2 stale, 3 recovered), ``xe_measured``,
    ``ye_measured``, ``ze_measured`` (the controller's own errors, NaN where the law did
    not run) and ``faults`` = dict(ok, hold, stale, recovered, dropouts). Bad settings:
    ConfigError naming the key (``noise``, ``latency``, ``dropout``, ``timeout``, ...).
    """

@final
class Remus100:
    """The REMUS 100 of MSS ``remus100.m`` (6-DOF, propeller, rudder, stern planes) in a
    constant NED ``current`` (m/s). State (x, y, z, phi, theta, psi, u, v, w, p, q, r),
    command (rpm, delta_r, delta_s)."""

    def __new__(cls, current: Sequence[float] = ..., params: dict[str, Any] | None = None) -> Self:
        """The MSS preset, or the vehicle of ``params`` (the nested dict of :meth:`params`:
        hull, ``propeller``, ``fins``); a bad entry raises ConfigError keyed by its field."""
    def params(self) -> dict[str, Any]:
        """Every coefficient as a nested dict (the keys of ``[vehicle] model = "custom"``)."""
    def mass_matrix(self) -> list[list[float]]:
        """M = M_RB + M_A, 6x6, row-major."""
    def limits(self) -> tuple[float, float]:
        """(rpm_max, delta_max in rad)."""
    def applied(self, command: Sequence[float]) -> tuple[float, float, float]:
        """The command after the rpm and deflection limits."""
    def derivative(self, state: Sequence[float], command: Sequence[float], t: float = 0.0) -> list[float]:
        """State derivative (NaN beyond the pitch limit of 85 deg)."""
    def step(
        self, state: Sequence[float], command: Sequence[float], dt: float, t: float = 0.0, substeps: int = 1
    ) -> list[float]:
        """One control period: ``substeps`` RK4 steps over ``dt``, command held."""

@final
class OpenLoop:
    """Open-loop actuator commands (rpm, delta_r, delta_s): constant or a time series."""

    @staticmethod
    def constant(rpm: float, delta_r: float, delta_s: float) -> OpenLoop: ...
    @staticmethod
    def series(t: Sequence[float], values: Sequence[Sequence[float]]) -> OpenLoop:
        """Samples at increasing times ``t``, rows (rpm, delta_r, delta_s), interpolated linearly."""
    def command(self, t: float) -> tuple[float, float, float]:
        """The command at time ``t``."""

@final
class ActuatorDynamics:
    """First-order lags (s, 0: none) and rate limits (rpm/s, rad/s; inf: none) of the propeller
    and the fins; a rate limit needs its channel's time constant > 0."""

    def __new__(
        cls,
        rpm_time_constant: float = 0.0,
        rpm_rate_limit: float = ...,
        fin_time_constant: float = 0.0,
        fin_rate_limit: float = ...,
    ) -> Self: ...
    def check_step(self, h: float) -> None:
        """ConfigError when the RK4 step ``h`` = dt/substeps exceeds a nonzero time constant."""
    @property
    def is_off(self) -> bool:
        """True when every channel is static."""

def simulate_6dof_actuated(
    plant: Remus100,
    dynamics: ActuatorDynamics,
    controller: OpenLoop,
    initial: Sequence[float],
    actuators: Sequence[float],
    dt: float,
    duration: float,
    substeps: int = 1,
) -> dict[str, Any]:
    """Whole 6-DOF open-loop run with actuator dynamics (GIL released). ``actuators`` = the
    positions (rpm, delta_r, delta_s) at t = 0. Keys: the float64 arrays of
    :data:`COLUMNS_6DOF_ACTUATED` (``*_applied``: the actuator states), ``status``, ``message``,
    ``fail_step``."""

def simulate_6dof(
    plant: Remus100,
    controller: OpenLoop,
    initial: Sequence[float],
    dt: float,
    duration: float,
    substeps: int = 1,
) -> dict[str, Any]:
    """Whole 6-DOF open-loop run with the GIL released. ``initial`` = (x, y, z, phi, theta, psi,
    u, v, w, p, q, r). Keys: the float64 arrays of :data:`COLUMNS_6DOF`, ``status``, ``message``,
    ``fail_step``."""

def simulate_steered(
    vehicle: Remus100,
    controller: DynamicController | RobustController | LosController,
    initial: Sequence[float],
    dt: float,
    duration: float,
    substeps: int = 1,
    *,
    plant: str = "six_dof",
    autopilot: Sequence[float] | None = None,
    dynamics: ActuatorDynamics | None = None,
    actuators: Sequence[float] = ...,
) -> dict[str, Any]:
    """A 2-D controller steering the REMUS 100 at constant depth through the allocation
    (F, Gamma) -> (rpm, delta_r) and the depth autopilot on the stern planes, GIL released.
    ``initial`` = (x, y, z, phi, theta, psi, u, v, w, p, q, r); ``plant`` ``"six_dof"`` (behind
    ``dynamics`` from the positions ``actuators`` if given; ``*_applied`` are then the actuator
    states) or ``"reduced"`` (the Infante-form reduction, same actuators); ``autopilot`` = (z_d, k_z,
    k_zi, theta_max, k_theta, k_q) or None (delta_s = 0). Keys: the float64 arrays of
    :data:`COLUMNS_STEERED` (saturation flags 1.0/0.0), ``status``, ``message``, ``fail_step``."""

def remus100_design_params(vehicle: Remus100, design_speed: float) -> dict[str, float]:
    """The Infante parameters of the REMUS 100's design model (its horizontal-plane reduction
    with the extension folded at ``design_speed``, m/s)."""

def simulate_steered3(
    vehicle: Remus100,
    controller: FuzzyController | FsmcController | Los3Controller,
    initial: Sequence[float],
    dt: float,
    duration: float,
    substeps: int = 1,
    *,
    plant: str = "six_dof",
    dynamics: ActuatorDynamics | None = None,
    actuators: Sequence[float] = ...,
) -> dict[str, Any]:
    """A 3-D controller steering the REMUS 100 through the allocation (tau_u, tau_q, tau_r) ->
    (rpm, delta_s, delta_r), GIL released. ``initial`` = (x, y, z, phi, theta, psi, u, v, w, p,
    q, r); ``plant`` ``"six_dof"`` (behind ``dynamics`` from the positions ``actuators`` if
    given) or ``"reduced"`` (the Do & Pan-form reduction, same actuators). Keys: the float64
    arrays of :data:`COLUMNS_STEERED3` (a LOS run adds ``psi_d``, ``theta_d`` and its two
    estimates), ``status``, ``message``, ``fail_step``."""

def remus100_do_pan_params(vehicle: Remus100, design_speed: float) -> dict[str, float]:
    """The Do & Pan parameters of the REMUS 100's 5-DOF design model at ``design_speed`` (m/s),
    with the actuators' limits at that speed."""
