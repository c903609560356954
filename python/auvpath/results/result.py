"""The result of a run: named time series, the run's status and a metrics summary."""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvpath import _core
from auvpath.scenario import PARAMETER_GROUPS, Scenario

if TYPE_CHECKING:
    from matplotlib.figure import Figure


__all__ = ["Result"]

#: Keys of the simulator's output that are not time series.
_META_KEYS = ("status", "message", "fail_step")
#: The Z21 sudden disturbance acts on t0 <= t <= t1 (Z21 Case 2: 100-105 s; the
#: core's ``model::disturbance::Z21_SUDDEN_WINDOW``).
Z21_SUDDEN_WINDOW: tuple[float, float] = tuple(_core.presets()["disturbance"]["z21_sudden_window"])  # type: ignore[assignment]
#: Default error bands of the settling time, m: 2-D (LS07/LJ08) and 3-D (Z21 issue numbers).
DEFAULT_THRESHOLD = {2: 0.1, 3: 0.5}
#: Share of the run (its end) over which the 3-D steady-state RMS is taken.
TAIL_3D = 0.4
#: The three actuated channels of the 3-D vehicle (the binding's).
CHANNELS_3D: tuple[str, ...] = tuple(_core.CHANNELS_3D)
#: The order of the Rust-computed 2-D metrics in :meth:`Result.metrics` (the
#: first 12 come before ``switches``).
METRIC_ORDER_2D: tuple[str, ...] = (
    "settling_time",
    "final_s1",
    "final_y1",
    "final_u_error",
    "rms_y1_last_half",
    "rms_u_error_last_half",
    "peak_F",
    "peak_Gamma",
    "tv_F",
    "tv_Gamma",
    "tv_F_last_half",
    "tv_Gamma_last_half",
    "steady_y1",
    "crab_angle",
    "crab_estimate",
    "min_vt",
    "min_denominator",
    "vt_positive",
    "denominators_positive",
)
#: Name of the JSON metadata entry in an ``.npz`` file.
_NPZ_META = "__meta__"
_NPZ_FORMAT = 1


class Result:
    """A simulated run: float64 time series of equal length, plus status.

    Each series is an attribute (``result.t``, ``result.y1``, ...) and an entry
    of :attr:`arrays`; it is 1-D, or time-major 2-D ``(N, n)`` for vector
    histories. The simulator (:func:`auvpath.simulate`) returns at least

    =============  ======  =====================================================
    name           unit    meaning
    =============  ======  =====================================================
    t              s       sample time t_k = k dt
    x, y           m       position
    psi            rad     yaw psi_B
    u, v           m/s     surge, sway
    r              rad/s   yaw rate
    mu             --      virtual-target parameter
    s1, y1         m       along-track, cross-track error
    psi_e          rad     velocity-to-tangent angle psi (SPEC section 3)
    delta          rad     approach angle delta(y1)
    F              N       surge force (0 for the kinematic controller)
    Gamma          N m     yaw torque (0 for the kinematic controller)
    eps            rad/s   backstepping error r - zeta (0 for kinematic)
    V              --      Lyapunov value (V1 kinematic, V2 dynamic)
    vt             m/s     total speed
    denominator    --      1 - q3 cos^2(beta) of the solved yaw law
                           (1 - q-hat3 g3 for the robust controller)
    =============  ======  =====================================================

    The robust controller adds its estimates, time-major (columns named in
    :data:`auvpath.scenario.PARAMETER_GROUPS`), the value after each tick's update:

    =============  ======  =====================================================
    q_hat          --      (N, 3) switched q-hat = (Y_v/m_v, Y_v|v|/m_v, m_ur/m_v)
    p_hat          mixed   (N, 7) p-hat = [m_r, m_r q3, m_r q1, m_r q2, N_v, N_v|v|, N_r]
    d_hat          mixed   (N, 3) d-hat = [m_u, X_uu, X_vv]
    =============  ======  =====================================================

    and the number of switches of each q-hat_i (:attr:`switches`). The LOS
    controller (``controller.kind = "los"``) adds

    =============  ======  =====================================================
    psi_d          rad     desired heading of the LOS guidance
    r_d            rad/s   its rate psi_d-dot (analytic)
    y_int          m       the ILOS integral state (``guidance = "ilos"``)
    beta_hat       rad     the ALOS crab-angle estimate (``guidance = "alos"``)
    =============  ======  =====================================================

    (and ``delta`` holds ssa(psi_d - psi_F), ``eps`` r - r_d, ``V``
    psi-tilde^2/2 + (r - r_d)^2/2).

    A 3-D run (``vehicle.model = "do_pan"``, :attr:`dimension` 3) has instead
    the arrays of ``_core.COLUMNS_3D``:

    ==================  ======  ================================================
    t                   s       sample time
    x, y, z             m       position (NED: z is depth, positive down)
    theta, psi          rad     pitch, yaw
    u, v, w             m/s     surge, sway, heave (body axes, over ground)
    u_r, v_r, w_r       m/s     the same through the water: nu - R_IB^T V_c in
                                a current (SPEC section 13), u, v, w without one
    q, r                rad/s   pitch rate, yaw rate
    varpi               --      path parameter of the virtual target
    xe, ye, ze          m       errors in the path frame (along, cross, vertical)
    psi_e, theta_e      rad     velocity direction relative to the path
    psi_app, theta_app  rad     approach angles
    alpha, beta         rad     flow angles; alphadot, betadot their rate estimates
    sdot                m/s     virtual-target speed along the path
    u_d, q_d, r_d       SI      virtual inputs (desired u, q, r)
    V                   --      Lyapunov value V1 of the kinematic layer
    tau_u               N       surge force as commanded (before saturation)
    tau_q, tau_r        N m     pitch, yaw moment as commanded
    tau_*_applied       N, N m  after the plant's saturation (what acts)
    vt                  m/s     total speed
    ==================  ======  ================================================

    plus, time-major (N, 3) over the channels (u, q, r), ``D_hat``, ``g_hat``
    and ``fuzzy`` (the approximation xi-hat^T S) of the adaptive fuzzy
    controller, or ``rho`` (rho-hat = xi-hat^T S) of the fuzzy SMC. The 3-D
    LOS controller (``controller.kind = "los"``) adds

    ==================  ======  ================================================
    psi_d, theta_d      rad     the LOS references (SPEC section 12)
    beta_hat            rad     ALOS horizontal crab-angle estimate
    alpha_hat           rad     ALOS vertical crab-angle estimate
    y_int, z_int        m       the ILOS integral states
    ==================  ======  ================================================

    and its ``psi_app``, ``theta_app``, ``alphadot``, ``betadot``, ``V`` (of the
    Lapierre kinematic layer, which it has not) are NaN.

    A 6-DOF open-loop run (``vehicle.model = "remus100"``, :attr:`dimension` 6)
    has the arrays of ``_core.COLUMNS_6DOF``:

    ==================  ======  ================================================
    t                   s       sample time
    x, y, z             m       position (NED: north, east, depth)
    phi, theta, psi     rad     roll, pitch, yaw
    u, v, w             m/s     surge, sway, heave (body axes, over ground)
    p, q, r             rad/s   roll, pitch, yaw rates
    rpm                 rpm     propeller speed as commanded
    delta_r, delta_s    rad     rudder and stern-plane angles as commanded
    *_applied           —       the same after the plant's limits (what acts)
    speed               m/s     sqrt(u^2 + v^2 + w^2), over ground
    ==================  ======  ================================================

    With ``[actuators]`` (``_core.COLUMNS_6DOF_ACTUATED``) ``*_applied`` are the
    actuator states, and ``tau_X``, ``tau_Y``, ``tau_Z`` (N), ``tau_K``, ``tau_M``,
    ``tau_N`` (N m) the applied propeller and fin forces in body axes.

    A steered 6-DOF run (the REMUS 100 under a 2-D controller, ``controller.kind``
    ``"dynamic"``, ``"robust"`` or ``"los"``) has those of ``_core.COLUMNS_STEERED``:
    the above with ``rpm``, ``delta_r``, ``delta_s`` the allocated commands, plus

    ==================  ======  ================================================
    mu, s1, y1, psi_e   —       virtual-target parameter and path errors (m, rad)
    F, Gamma            N, N m  the controller's demand
    sat_rpm, ...        —       1.0 where the allocation clamped that actuator
                                (``sat_delta_r``, ``sat_delta_s`` likewise)
    F_achieved, ...     N, N m  the (F, Gamma) the clamped commands give
    theta_d             rad     the depth autopilot's pitch reference
    ==================  ======  ================================================

    A failed run is shorter than ``round(duration/dt) + 1`` samples and ends at
    the last sample computed; :attr:`status` and :attr:`message` say why.
    Whatever else the simulator reports that is not a time series (such as
    ``psi_wraps``, the number of times psi crossed +-pi, or ``switches``) is
    in :attr:`info`.

    Parameters
    ----------
    arrays:
        Name -> 1-D array or time-major 2-D array, all with the same number
        of samples (stored read-only, float64).
    status:
        ``"ok"`` or the failure cause (e.g. ``"speed_too_low"``).
    message:
        Human-readable failure description ("" when ok).
    scenario:
        The :class:`~auvpath.Scenario` that produced the run, if known.
    fail_step:
        Control step at which the run failed, or ``None``.
    info:
        Other results of the run (JSON-compatible values).
    """

    __slots__ = ("_arrays", "fail_step", "info", "message", "scenario", "status")

    def __init__(
        self,
        arrays: Mapping[str, ArrayLike],
        *,
        status: str = "ok",
        message: str = "",
        scenario: Scenario | None = None,
        fail_step: int | None = None,
        info: Mapping[str, Any] | None = None,
    ) -> None:
        stored: dict[str, NDArray[np.float64]] = {}
        length = None
        for name, values in arrays.items():
            a = np.array(values, dtype=np.float64, order="C")  # a copy: the Result owns its data
            if a.ndim not in (1, 2):
                raise ValueError(f"Result array {name!r} must be 1-D or time-major 2-D, got shape {a.shape}")
            if length is not None and a.shape[0] != length:
                raise ValueError(f"Result array {name!r} has {a.shape[0]} samples, expected {length}")
            length = a.shape[0]
            a.flags.writeable = False
            stored[name] = a
        self._arrays = stored
        self.status = str(status)
        self.message = str(message)
        self.scenario = scenario
        self.fail_step = None if fail_step is None else int(fail_step)
        self.info = dict(info or {})

    @classmethod
    def from_core(cls, output: Mapping[str, Any], scenario: Scenario | None = None) -> Result:
        """Wrap the dict returned by ``auvpath._core.simulate_2d``: its arrays
        become the time series, its other entries (besides status, message and
        fail_step) go to :attr:`info`."""
        arrays = {k: v for k, v in output.items() if isinstance(v, np.ndarray)}
        info = {k: v for k, v in output.items() if k not in arrays and k not in _META_KEYS}
        return cls(
            arrays,
            status=output.get("status", "ok"),
            message=output.get("message", ""),
            scenario=scenario,
            fail_step=output.get("fail_step"),
            info=info,
        )

    # ---------------------------------------------------------------- access

    @property
    def ok(self) -> bool:
        """``True`` when the run completed (``status == "ok"``)."""
        return self.status == "ok"

    @property
    def dimension(self) -> int:
        """6 for a 6-DOF run (it has ``rpm_applied``), 3 for a 3-D run (it has the
        path-frame errors ``ze``), else 2."""
        if "rpm_applied" in self._arrays:
            return 6
        return 3 if "ze" in self._arrays else 2

    @property
    def cross_track(self) -> NDArray[np.float64]:
        """3-D runs: the cross-track error sqrt(ye² + ze²), m (distance from
        the path's tangent line at the virtual target, normal part)."""
        if self.dimension != 3:
            raise AttributeError("cross_track: a 3-D quantity (sqrt(ye^2 + ze^2)); a 2-D run has y1")
        return np.hypot(self._arrays["ye"], self._arrays["ze"])

    @property
    def switches(self) -> tuple[int, int, int] | None:
        """Switches of (q-hat1, q-hat2, q-hat3) over the run (robust controller),
        else ``None``. The total is ``metrics()["switches"]``."""
        value = self.info.get("switches")
        if value is None:
            return None
        a, b, c = (int(n) for n in value)
        return (a, b, c)

    @property
    def arrays(self) -> dict[str, NDArray[np.float64]]:
        """Name -> read-only float64 array (a new dict; the arrays are shared)."""
        return dict(self._arrays)

    def __getattr__(self, name: str) -> NDArray[np.float64]:
        if name.startswith("_"):  # not an array name; also keeps copy/pickle from recursing
            raise AttributeError(name)
        try:
            return self._arrays[name]
        except KeyError:
            raise AttributeError(f"Result has no array {name!r}; arrays: {', '.join(self._arrays)}") from None

    def __dir__(self) -> list[str]:
        return sorted({*super().__dir__(), *self._arrays})

    def __len__(self) -> int:
        """Number of samples."""
        return next(iter(self._arrays.values())).shape[0] if self._arrays else 0

    def __repr__(self) -> str:
        name = repr(self.scenario.name) if self.scenario is not None else "(no scenario)"
        parts = [f"<Result {name} status={self.status}", f"{len(self)} samples"]
        t = self._arrays.get("t")
        if t is not None and t.size:
            parts.append(f"t = {t[0]:g}..{t[-1]:g} s")
        y1 = self._arrays.get("y1")
        if y1 is not None and y1.size:
            parts.append(f"final y1 = {y1[-1]:.3g} m")
        if self.dimension == 3 and len(self):
            parts.append(f"final cross-track = {self.cross_track[-1]:.3g} m")
        return ", ".join(parts) + ">"

    # --------------------------------------------------------------- metrics

    def metrics(self, threshold: float | None = None) -> dict[str, Any]:
        """Summary statistics of the run (statistics of the arrays, no model).

        The 2-D statistics are computed in Rust (``_core.metrics_2d``, i.e.
        ``auv_core::metrics``), the same function the sweep's batch kernel
        applies to its runs, so a sweep's table and a single run agree.

        A 3-D run has its own set, see :meth:`metrics_3d`, a 6-DOF open-loop
        run too, see :meth:`metrics_6dof`; the 2-D set follows.

        Parameters
        ----------
        threshold:
            Error band for the settling time, m (default 0.1; 0.5 for a 3-D run).

        Returns
        -------
        dict
            ``settling_time`` (s)
                The first sample time t_k such that ``|y1| < threshold`` and
                ``|s1| < threshold`` at t_k and at every later sample; ``None``
                if the last sample is outside the band or the run failed
                (a truncated run has no "every later sample").
            ``final_s1``, ``final_y1`` (m)
                Signed errors at the last sample.
            ``final_u_error`` (m/s)
                ``|u - u_d|`` at the last sample (``u_d`` from the scenario;
                ``None`` without a scenario).
            ``rms_y1_last_half`` (m)
                RMS of y1 over the samples with ``t >= (t_0 + t_end)/2``.
            ``rms_u_error_last_half`` (m/s)
                RMS of ``u - u_d`` over the same samples (``None`` without a scenario).
            ``peak_F`` (N), ``peak_Gamma`` (N m)
                Largest ``|F|``, ``|Gamma|``.
            ``tv_F`` (N), ``tv_Gamma`` (N m)
                Total variation ``sum |F[k+1] - F[k]|`` (and of Gamma) over the
                run: a measure of control activity and chattering.
            ``tv_F_last_half``, ``tv_Gamma_last_half``
                The same over the last half (steady state: the chattering
                without the transient).
            ``switches``
                Total switches of the three q-hat (robust controller), else ``None``.
            ``steady_y1`` (m)
                Mean of y1 over the last 20 % of the run (``t >= t_0 + 0.8 (t_end - t_0)``):
                the steady cross-track offset (a current's, a curvature's).
            ``crab_angle`` (rad)
                ``-mean(psi_e)`` over the same samples: the angle the water-relative
                velocity holds to the path tangent (on a straight line in a
                constant current, the crab angle asin(V_perp / v_t) once the
                vehicle keeps its line; 0 in still water).
            ``crab_estimate`` (rad)
                The LOS controller's final estimate of it: ``beta_hat`` (ALOS),
                ``atan(kappa y_int / lookahead)`` (ILOS); ``None`` otherwise.
            ``min_vt`` (m/s), ``min_denominator``
                Smallest total speed and smallest yaw-law denominator.
            ``vt_positive``, ``denominators_positive``
                Whether those minima are > 0 (``False`` if any is NaN).
            ``psi_wraps``
                Times psi crossed +-pi during the run (then zeta and eps jump
                by 2 pi k1, SPEC section 3); ``None`` if not reported.
            ``status``, ``samples``
                The run's status and number of samples.

            Values are plain Python floats/bools, ``None`` where undefined
            (empty run, missing array).
        """
        if self.dimension == 3:
            return self.metrics_3d(threshold)
        if self.dimension == 6:
            return self.metrics_6dof()
        threshold = _threshold(threshold, 2)
        # The statistics are computed in Rust (auv_core::metrics), the same
        # function the sweep's batch kernel applies to its runs.
        u_d = ilos = None
        if self.scenario is not None:
            u_d = self.scenario["controller.u_d"]
            if "y_int" in self._arrays:
                ilos = (self.scenario["controller.kappa"], self.scenario["controller.lookahead"])
        computed = _core.metrics_2d(self._arrays, len(self), self.ok, threshold, u_d, ilos)
        switches = self.switches
        return {
            "status": self.status,
            "samples": len(self),
            **{k: computed[k] for k in METRIC_ORDER_2D[:12]},
            "switches": None if switches is None else sum(switches),
            **{k: computed[k] for k in METRIC_ORDER_2D[12:]},
            "psi_wraps": self.info.get("psi_wraps"),
        }

    def metrics_6dof(self) -> dict[str, Any]:
        """Manoeuvring metrics of a 6-DOF open-loop run (statistics of the arrays).

        Returns
        -------
        dict
            ``steady_speed`` (m/s)
                Mean of ``speed`` over the last 10 % of the samples (a speed trial's result).
            ``final_u`` (m/s), ``final_r`` (rad/s)
                Surge and yaw rate at the last sample.
            ``turning_diameter`` (m)
                MSS's measure of a turning circle: the mean of the north and east
                extents, ``((max x - min x) + (max y - min y)) / 2``, over the samples
                with ``t >= (t_0 + t_end)/2``; ``None`` unless the yaw turned by at
                least 2 pi over those samples (a complete circle).
            ``max_abs_roll``, ``max_abs_pitch`` (rad), ``depth_change`` (m)
                Largest ``|phi|``, ``|theta|``, and ``z_end - z_0``.
            ``saturated_share``
                Share of the samples where any command differs from its applied value
                (with ``[actuators]``: from the actuator state, so the lag counts too).
                A steered run: the share of samples where the allocation clamped an
                actuator (any of ``sat_rpm``, ``sat_delta_r``, ``sat_delta_s``): it clamps
                before the plant, so command and applied value agree for static
                actuators, and behind ``[actuators]`` the continuously moving commands
                always lead the positions (the lag is not counted).
            ``status``, ``samples``
                The run's status and number of samples.
        """
        if self.dimension != 6:
            raise ValueError("metrics_6dof: for 6-DOF runs (vehicle.model = 'remus100')")
        a = self._arrays
        n = len(self)
        out: dict[str, Any] = {"status": self.status, "samples": n}
        if not n:
            out.update(
                steady_speed=None,
                final_u=None,
                final_r=None,
                turning_diameter=None,
                max_abs_roll=None,
                max_abs_pitch=None,
                depth_change=None,
                saturated_share=None,
            )
            return out
        tail = a["speed"][-max(1, n // 10) :]
        t = a["t"]
        half = t >= 0.5 * (t[0] + t[-1])
        psi = np.unwrap(a["psi"][half])
        diameter = None
        if psi.size and abs(psi[-1] - psi[0]) >= 2 * np.pi:
            x, y = a["x"][half], a["y"][half]
            diameter = float(0.5 * ((x.max() - x.min()) + (y.max() - y.min())))
        saturated = np.zeros(n, dtype=bool)
        steered = "sat_rpm" in a  # the allocation clamps before the plant and reports it
        for name in ("rpm", "delta_r", "delta_s"):
            saturated |= a[f"sat_{name}"] != 0.0 if steered else a[name] != a[f"{name}_applied"]
        out.update(
            steady_speed=float(np.mean(tail)),
            final_u=float(a["u"][-1]),
            final_r=float(a["r"][-1]),
            turning_diameter=diameter,
            max_abs_roll=float(np.max(np.abs(a["phi"]))),
            max_abs_pitch=float(np.max(np.abs(a["theta"]))),
            depth_change=float(a["z"][-1] - a["z"][0]),
            saturated_share=float(np.mean(saturated)),
        )
        return out

    def metrics_3d(self, threshold: float | None = None) -> dict[str, Any]:
        """Summary statistics of a 3-D run (statistics of the arrays, no model).

        Parameters
        ----------
        threshold:
            Error band, m (default 0.5): for the settling time and the
            disturbance recovery.

        Returns
        -------
        dict
            ``settling_time`` (s)
                The first sample time after which the cross-track error
                sqrt(ye² + ze²) and ``|xe|`` stay below ``threshold``;
                ``None`` if the last sample is outside or the run failed.
                With the Z21 sudden disturbance: up to its onset (100 s;
                what follows is ``disturbance_peak`` and ``recovery_time``).
            ``final_xe``, ``final_ye``, ``final_ze``, ``final_cross_track`` (m)
                At the last sample.
            ``rms_cross_track_last_40`` (m)
                RMS of the cross-track error over the samples with
                ``t >= t_0 + 0.6 (t_end - t_0)`` (the last 40 %).
            ``final_u_error`` (m/s)
                ``|u_r - u_d|`` at the last sample: the surge loop's error. Every
                3-D controller regulates the speed through the water (its kinetic
                layer acts on nu_r, SPEC section 13), so in a current this is
                ``u_r``, not the surge over ground ``u``; without a current they
                are equal (``u`` for a file without ``u_r``, written by an
                earlier version).
            ``max_abs_theta`` (rad)
                Largest ``|theta|``.
            ``disturbance_peak`` (m), ``recovery_time`` (s)
                When the scenario has the Z21 sudden disturbance
                (``disturbance.kind = "z21"``, ``sudden = true``): the peak
                cross-track error from its onset (100 s) on, and the time
                from the onset until the cross-track error is below
                ``threshold`` for good (0 if it never leaves the band;
                ``None`` if it never comes back or the run failed). ``None``
                otherwise.
            ``saturation_tau_u``, ``saturation_tau_q``, ``saturation_tau_r``
                Fraction of samples whose commanded value is beyond the
                limit (commanded != applied).
            ``peak_tau_u``, ``peak_tau_q``, ``peak_tau_r`` (N, N m)
                Largest commanded ``|tau|`` (the applied ones never exceed the limits).
            ``tv_tau_u``, ``tv_tau_q``, ``tv_tau_r`` (N, N m)
                Total variation ``sum |tau[k+1] - tau[k]|`` of the commanded
                values (chattering), and ``tv_tau_*_applied`` of the applied ones.
            ``min_vt`` (m/s), ``vt_positive``
                Smallest total speed and whether it is > 0.
            ``steady_ye``, ``steady_ze`` (m)
                Mean of ye, ze over the last 20 % of the run
                (``t >= t_0 + 0.8 (t_end - t_0)``): the steady offsets (a current's).
            ``crab_beta``, ``crab_alpha`` (rad)
                Mean of the flow angles beta, alpha of SPEC section 8 over the same
                samples. The 3-D states are over ground, so once the vehicle holds a
                straight line these are its horizontal and vertical crab angles
                psi_p - psi and theta - theta_p (in a constant current, those the
                current forces). A fuzzy or FSMC run records the flow angles of the
                velocity its kinematic layer uses: with ``controller.velocity =
                "water"`` in a current, those of the velocity through the water
                (the sideslip and angle of attack), not the crab angles.
            ``beta_hat``, ``alpha_hat`` (rad)
                The 3-D LOS controller's final estimates of them: ``beta_hat``,
                ``alpha_hat`` (ALOS); ``atan(kappa_h y_int / lookahead_h)``,
                ``atan(kappa_v z_int / lookahead_v)`` (ILOS, the angles its
                integrators supply at y_e = z_e = 0); ``None`` otherwise.
            ``status``, ``samples``
                The run's status and number of samples.

            Values are plain Python floats/bools, ``None`` where undefined.
        """
        threshold = _threshold(threshold, 3)
        if self.dimension != 3:
            raise ValueError("metrics_3d: not a 3-D run (no ze array); use metrics()")
        n = len(self)
        a = self._arrays
        t = a["t"]
        cross = self.cross_track

        def last(values: NDArray[np.float64]) -> float | None:
            return float(values[-1]) if n else None

        def peak_abs(values: NDArray[np.float64]) -> float | None:
            return float(np.max(np.abs(values))) if n else None

        sudden = self._sudden_disturbance()
        inside = (cross < threshold) & (np.abs(a["xe"]) < threshold)
        if sudden:  # settling before the onset; what follows it is the disturbance's
            inside = inside[t < Z21_SUDDEN_WINDOW[0]]
        settling = _settled_from(t, inside) if self.ok else None

        tail = t >= t[0] + (1.0 - TAIL_3D) * (t[-1] - t[0]) if n else None
        rms = float(np.sqrt(np.mean(np.square(cross[tail])))) if tail is not None else None

        peak = recovery = None
        if sudden:
            after = t >= Z21_SUDDEN_WINDOW[0]
            if np.any(after):
                peak = float(np.max(cross[after]))
                back = _settled_from(t[after], cross[after] < threshold) if self.ok else None
                if back is not None:
                    recovery = max(back - Z21_SUDDEN_WINDOW[0], 0.0)
        out: dict[str, Any] = {
            "status": self.status,
            "samples": n,
            "settling_time": settling,
            "final_xe": last(a["xe"]),
            "final_ye": last(a["ye"]),
            "final_ze": last(a["ze"]),
            "final_cross_track": last(cross),
            "rms_cross_track_last_40": rms,
            "final_u_error": float(abs(a.get("u_r", a["u"])[-1] - a["u_d"][-1])) if n else None,
            "max_abs_theta": peak_abs(a["theta"]),
            "disturbance_peak": peak,
            "recovery_time": recovery,
        }
        for name in CHANNELS_3D:
            out[f"saturation_{name}"] = float(np.mean(a[name] != a[f"{name}_applied"])) if n else None
        for name in CHANNELS_3D:
            out[f"peak_{name}"] = peak_abs(a[name])
        for name in CHANNELS_3D:
            out[f"tv_{name}"] = float(np.sum(np.abs(np.diff(a[name])))) if n else None
        for name in CHANNELS_3D:
            out[f"tv_{name}_applied"] = float(np.sum(np.abs(np.diff(a[f"{name}_applied"])))) if n else None
        min_vt = float(np.min(a["vt"])) if n else None
        out["min_vt"] = min_vt
        out["vt_positive"] = min_vt is not None and min_vt > 0
        steady = t >= t[0] + 0.8 * (t[-1] - t[0]) if n else None
        for key, name in (("steady_ye", "ye"), ("steady_ze", "ze"), ("crab_beta", "beta"), ("crab_alpha", "alpha")):
            out[key] = float(np.mean(a[name][steady])) if steady is not None else None
        out["beta_hat"], out["alpha_hat"] = self._crab_estimates()
        return out

    def _crab_estimates(self) -> tuple[float | None, float | None]:
        """The final crab-angle estimates of a 3-D LOS run (see :meth:`metrics_3d`)."""
        a = self._arrays
        if not len(self):
            return None, None
        if "beta_hat" in a and "alpha_hat" in a:
            return float(a["beta_hat"][-1]), float(a["alpha_hat"][-1])
        sc = self.scenario
        if "y_int" in a and "z_int" in a and sc is not None and sc["controller.kind"] == "los":
            horizontal = np.arctan(sc["controller.kappa_h"] * a["y_int"][-1] / sc["controller.lookahead_h"])
            vertical = np.arctan(sc["controller.kappa_v"] * a["z_int"][-1] / sc["controller.lookahead_v"])
            return float(horizontal), float(vertical)
        return None, None

    def _sudden_disturbance(self) -> bool:
        sc = self.scenario
        return sc is not None and sc.dimension == 3 and sc["disturbance"] == {"kind": "z21", "sudden": True}

    def estimate_errors(self) -> dict[str, dict[str, float | None]] | None:
        """Relative errors of the final estimates against the true values.

        For each group of :data:`auvpath.scenario.PARAMETER_GROUPS` (``"q"``,
        ``"p"``, ``"d"``) and each of its entries, ``estimate / true - 1``
        (``None`` where the true value is 0): the ``e`` of
        ``[controller.model_error]`` for a parameter that is its own group
        entry (X_uu, X_vv, N_v, N_vv, N_r), whatever its sign. The estimate is the last row of
        ``q_hat``, ``p_hat``, ``d_hat`` for the robust controller; for a
        controller without adaptation it is its model's (constant) value, so
        the misestimation itself shows. The true values are the plant's
        (:meth:`Scenario.parameter_groups`; for the richer plant, its
        modelled part, which the estimates need not approach).

        Returns ``None`` without a scenario or samples, and for a 3-D run.
        """
        if self.scenario is None or not len(self) or self.dimension != 2:
            return None
        true = self.scenario.parameter_groups("vehicle")
        fixed = None
        out: dict[str, dict[str, float | None]] = {}
        for group, names in PARAMETER_GROUPS.items():
            array = self._arrays.get(f"{group}_hat")
            if array is not None:
                final = [float(v) for v in array[-1]]
            else:
                fixed = fixed or self.scenario.parameter_groups("controller")
                final = fixed[group]
            out[group] = {
                name: est / ref - 1.0 if ref != 0 else None
                for name, est, ref in zip(names, final, true[group], strict=True)
            }
        return out

    # ------------------------------------------------------------------- I/O

    def to_npz(self, path: str | os.PathLike[str]) -> None:
        """Save to a compressed ``.npz``: one entry per array plus JSON metadata
        (status, message, fail_step and the scenario's :meth:`~auvpath.Scenario.to_dict`)."""
        meta = {
            "format": _NPZ_FORMAT,
            "status": self.status,
            "message": self.message,
            "fail_step": self.fail_step,
            "info": self.info,
            "scenario": None if self.scenario is None else self.scenario.to_dict(),
        }
        if _NPZ_META in self._arrays:
            raise ValueError(f"an array may not be named {_NPZ_META!r}")
        entries: dict[str, Any] = {**self._arrays, _NPZ_META: np.array(json.dumps(meta, default=_to_json))}
        np.savez_compressed(path, **entries)

    @classmethod
    def from_npz(cls, path: str | os.PathLike[str]) -> Result:
        """Load a file written by :meth:`to_npz` (the scenario is re-validated)."""

        with np.load(path, allow_pickle=False) as data:
            if _NPZ_META not in data.files:
                raise ValueError(f"{os.fspath(path)}: not an auvpath result (no {_NPZ_META} entry)")
            meta = json.loads(str(data[_NPZ_META][()]))
            arrays = {k: data[k] for k in data.files if k != _NPZ_META}
        scenario = None if meta.get("scenario") is None else Scenario(meta["scenario"])
        return cls(
            arrays,
            status=meta["status"],
            message=meta["message"],
            scenario=scenario,
            fail_step=meta.get("fail_step"),
            info=meta.get("info"),
        )

    # -------------------------------------------------------------- plotting

    def plot(self, kind: str = "all", ax: Any = None) -> Figure:
        """Plot with :mod:`auvpath.plots` (imports matplotlib).

        ``kind`` is ``"all"``, ``"trajectory"``, ``"errors"``, ``"heading"``,
        ``"velocities"``, ``"controls"`` or, for the robust controller,
        ``"q_hat"``, ``"p_hat"``, ``"d_hat"``; for a 3-D run ``"all"``,
        ``"trajectory3d"``, ``"projections"``, ``"errors3d"``,
        ``"velocities"``, ``"controls"``, ``"adaptive"``
        (:data:`auvpath.plots.FIGURES_3D`); for a 6-DOF run ``"all"``,
        ``"track"``, ``"velocities"``, ``"attitude"``, ``"actuators"``
        (:data:`auvpath.plots.FIGURES_6DOF`), and for a steered run ``"steering"``
        (:data:`auvpath.plots.FIGURES_STEERED`). Returns the figure.
        """
        from auvpath import plots as plotting  # matplotlib: only when a figure is made

        functions: dict[str, Callable[..., Figure]]
        if self.dimension == 6:
            functions = dict(plotting.FIGURES_STEERED if "sat_rpm" in self._arrays else plotting.FIGURES_6DOF)
        elif self.dimension == 3:
            functions = dict(plotting.FIGURES_3D)
        else:
            functions = {
                "trajectory": plotting.plot_trajectory,
                "errors": plotting.plot_errors,
                "heading": plotting.plot_heading,
                "velocities": plotting.plot_velocities,
                "controls": plotting.plot_controls,
                "q_hat": plotting.plot_q_hat,
                "p_hat": plotting.plot_p_hat,
                "d_hat": plotting.plot_d_hat,
            }
        if kind == "all":
            if ax is not None:
                raise ValueError('kind="all" makes its own figure; do not pass ax')
            return plotting.plot_all(self)
        if kind not in functions:
            raise ValueError(f"unknown plot kind {kind!r}; allowed: all, {', '.join(functions)}")
        return functions[kind](self, ax=ax)


def _threshold(threshold: float | None, dimension: int) -> float:
    value = DEFAULT_THRESHOLD[dimension] if threshold is None else threshold
    if not value > 0:
        raise ValueError(f"threshold = {value}: must be > 0")
    return float(value)


def _settled_from(t: NDArray[np.float64], inside: NDArray[np.bool_]) -> float | None:
    """The first time from which ``inside`` holds at every later sample
    (``None`` if it does not hold at the last)."""
    if not inside.size or not inside[-1]:
        return None
    outside = np.flatnonzero(~inside)
    return float(t[int(outside[-1]) + 1 if outside.size else 0])


def _to_json(value: Any) -> Any:
    """numpy scalars and arrays in :attr:`Result.info` as plain Python values."""
    if isinstance(value, (np.generic, np.ndarray)):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")
