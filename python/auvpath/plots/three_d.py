"""Figures of a 3-D run (Z21 Fig. 3-14): trajectory with the path, its x-y
and x-z projections, the path-frame errors, velocities against their virtual
inputs, commanded and applied forces with the saturation limits, and the
adaptive states."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from auvpath import _core
from auvpath.plots._common import THIN, _axes, _AxesArg, _finish, _title

#: The [t0, t1] s of the Z21 sudden disturbance (the core's).
_Z21_SUDDEN = tuple(_core.presets()["disturbance"]["z21_sudden_window"])

if TYPE_CHECKING:
    from auvpath.results import Result


# ---------------------------------------------------------------------- 3-D
#
# The figures of a 3-D run (Z21 Fig. 3-14): trajectory with the path, its x-y
# and x-z projections, the path-frame errors, velocities against their
# virtual inputs, commanded and applied forces with the saturation limits,
# and the adaptive states. NED: z is depth (positive down), so every z axis is
# inverted and depth reads downwards.

#: The channels of the 3-D vehicle: (array name, label, unit).
_CHANNEL_LABELS = (("tau_u", "τ_u (surge)", "N"), ("tau_q", "τ_q (pitch)", "N·m"), ("tau_r", "τ_r (yaw)", "N·m"))
#: Commanded values beyond this multiple of the limit are clipped from view.
_CLIP = 1.6


def _limits3(result: Result) -> tuple[float, float, float] | None:
    sc = result.scenario
    if sc is None or sc.dimension != 3:
        return None
    return (sc["vehicle.tau_u_max"], sc["vehicle.tau_q_max"], sc["vehicle.tau_r_max"])


def _mark_sudden(ax: Axes, result: Result) -> None:
    """Shade the 100-105 s window of the Z21 sudden disturbance, when it is on."""
    if result._sudden_disturbance() and len(result) and result.t[-1] >= _Z21_SUDDEN[0]:
        ax.axvspan(*_Z21_SUDDEN, color="0.85", zorder=0, label="sudden disturbance")


def _note_failure(ax: Axes, result: Result) -> None:
    """Write a failed run's message into the panel (the run ends there)."""
    if not result.ok:
        ax.text(
            0.02,
            0.96,
            f"run ended: {result.status}: {result.message}",
            transform=ax.transAxes,
            fontsize="small",
            color="tab:red",
            va="top",
            bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.8},
        )


def _path3(result: Result, margin: float = 0.05, n: int = 1000) -> np.ndarray | None:
    """(n, 3) points of the scenario's path over the run's varpi range plus a margin."""
    if result.scenario is None or not len(result):
        return None
    varpi = result.varpi[np.isfinite(result.varpi)]
    if not varpi.size:
        return None
    lo, hi = float(varpi.min()), float(varpi.max())
    pad = margin * (hi - lo) if hi > lo else 1.0
    path = result.scenario.build().path
    return path.sample(np.linspace(lo - pad, hi + pad, n))


def _require_3d(result: Result, what: str) -> None:
    if result.dimension != 3:
        raise ValueError(f"{what}: a 3-D plot, for runs of the 3-D vehicle (vehicle.model = 'do_pan')")


def _axes3d(ax: Any, what: str) -> Any:
    """A new 3-D Axes (mplot3d), or ``ax`` if it is one."""
    if ax is None:
        fig = plt.figure(figsize=(8, 7), layout="constrained")
        return fig.add_subplot(projection="3d")
    if getattr(ax, "name", "") != "3d":
        raise ValueError(f"{what}: ax must be a 3-D Axes (fig.add_subplot(projection='3d'))")
    return ax


def plot_trajectory3d(result: Result, ax: Any = None) -> Figure:
    """The vehicle's track and the path in 3-D (mplot3d; the z axis inverted:
    depth increases downwards). ``ax`` must be a 3-D Axes (``projection="3d"``)."""
    _require_3d(result, "plot_trajectory3d")
    ax = _axes3d(ax, "plot_trajectory3d")
    points = _path3(result)
    if points is not None:
        ax.plot(points[:, 0], points[:, 1], points[:, 2], "k--", lw=1.0, label="path", zorder=3)
    ax.plot(result.x, result.y, result.z, lw=1.5, label="vehicle")
    if len(result):
        ax.plot(result.x[:1], result.y[:1], result.z[:1], "o", color="tab:green", label="start")
        ax.plot(result.x[-1:], result.y[-1:], result.z[-1:], "s", color="tab:red", label="end")
    ax.invert_zaxis()
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m] (depth)")
    ax.set_title(_title(result, "3-D trajectory"))
    ax.legend(loc="upper left", fontsize="small")
    return ax.figure  # type: ignore[no-any-return]


def plot_projections(result: Result, ax: _AxesArg = None) -> Figure:
    """The track and the path projected on the x-y plane (plan) and the x-z
    plane (elevation, depth down). Two Axes side by side, or the ones given."""
    _require_3d(result, "plot_projections")
    if ax is None:
        _, grid = plt.subplots(1, 2, figsize=(13, 5.5), layout="constrained")
        axes = list(grid)
    else:
        axes = _axes(ax, 2)
    points = _path3(result)
    for axis, (j, name) in zip(axes, ((1, "y"), (2, "z")), strict=False):
        if points is not None:
            axis.plot(points[:, 0], points[:, j], "k--", lw=1.0, label="path", zorder=3)
        values = result.y if name == "y" else result.z
        axis.plot(result.x, values, lw=1.5, label="vehicle")
        if name == "y" and len(result) and _comparable_ranges(result.x, values):
            axis.set_aspect("equal", adjustable="datalim")
        if len(result):
            axis.plot(result.x[:1], values[:1], "o", color="tab:green", label="start")
            axis.plot(result.x[-1:], values[-1:], "s", color="tab:red", label="end")
        if name == "z":
            axis.invert_yaxis()
        axis.set_xlabel("x [m]")
        what = "x-y projection (plan)" if name == "y" else "x-z projection (elevation)"
        _finish(axis, "y [m]" if name == "y" else "z [m] (depth)", _title(result, what), xlabel=None)
    return axes[0].figure  # type: ignore[return-value]


def _comparable_ranges(a: np.ndarray, b: np.ndarray, ratio: float = 5.0) -> bool:
    """Whether two coordinates span similar ranges (then an equal aspect is readable)."""
    span_a, span_b = float(np.ptp(a)), float(np.ptp(b))
    return span_a > 0 and span_b > 0 and max(span_a, span_b) / min(span_a, span_b) < ratio


def plot_errors3d(result: Result, ax: _AxesArg = None, *, threshold: float = 0.5) -> Figure:
    """The path-frame errors x_e, y_e, z_e (first panel) and, on a log scale,
    |x_e| and the cross-track error sqrt(y_e² + z_e²) with the ``threshold``
    band of the settling metric (second panel). The window of the Z21 sudden
    disturbance is shaded."""
    _require_3d(result, "plot_errors3d")
    stacked = ax is None
    axes = _axes(ax, 2)
    t = result.t
    lin = axes[0]
    _mark_sudden(lin, result)
    for name, label in (("xe", "x_e (along)"), ("ye", "y_e (cross)"), ("ze", "z_e (vertical)")):
        lin.plot(t, getattr(result, name), lw=1.2, label=label)
    lin.axhline(0.0, color="k", lw=0.5)
    _note_failure(lin, result)
    _finish(lin, "error [m]", _title(result, "path-following errors"), xlabel=None if stacked else "t [s]")
    if len(axes) > 1:
        log = axes[1]
        _mark_sudden(log, result)
        for values, label in ((np.abs(result.xe), "|x_e|"), (result.cross_track, "√(y_e² + z_e²) (cross-track)")):
            log.plot(t, np.where(np.isfinite(values) & (values > 0), values, np.nan), lw=1.2, label=label)
        log.axhline(threshold, color="k", ls="--", lw=1.0, label=f"{threshold:g} m")
        log.set_yscale("log")
        _finish(log, "|error| [m]")
    return axes[0].figure  # type: ignore[return-value]


def plot_velocities3d(result: Result, ax: _AxesArg = None) -> Figure:
    """Surge u with u_d (and, in a current, the surge through the water u_r
    that the surge loop regulates to u_d); sway v and heave w; pitch rate q
    with q_d; yaw rate r with r_d (four panels; given fewer Axes, the first
    ones)."""
    _require_3d(result, "plot_velocities3d")
    axes = _axes(ax, 4, height=2.3)
    t = result.t
    surge: tuple[tuple[str, str, str], ...] = (("u", "u (surge, over ground)", "tab:blue"),)
    water = result.arrays.get("u_r")
    if water is not None and not np.array_equal(water, result.u):
        surge += (("u_r", "u_r (through the water)", "tab:green"),)
    panels = (
        ((*surge, ("u_d", "u_d", "k")), "u [m/s]"),
        ((("v", "v (sway)", "tab:blue"), ("w", "w (heave)", "tab:orange")), "v, w [m/s]"),
        ((("q", "q (pitch rate)", "tab:blue"), ("q_d", "q_d (virtual input)", "k")), "q [rad/s]"),
        ((("r", "r (yaw rate)", "tab:blue"), ("r_d", "r_d (virtual input)", "k")), "r [rad/s]"),
    )
    for i, (axis, (lines, ylabel)) in enumerate(zip(axes, panels, strict=False)):
        _mark_sudden(axis, result)
        for name, label, color in lines:
            desired = name.endswith("_d")
            axis.plot(
                t,
                getattr(result, name),
                color=color,
                ls="--" if desired else "-",
                lw=1.0 if desired else 1.4,
                label=label,
            )
        title = _title(result, "velocities") if i == 0 else None
        _finish(axis, ylabel, title, xlabel="t [s]" if i == len(axes) - 1 else None)
    return axes[0].figure  # type: ignore[return-value]


def plot_controls3d(result: Result, ax: _AxesArg = None) -> Figure:
    """τ_u, τ_q, τ_r as commanded (thin) and as applied after the saturation,
    with the limits ±τ_max dashed (one panel each). Commanded values far
    beyond the limit (the escaping paper law) are clipped from view at
    1.6 × the limit; the legend gives their peak."""
    _require_3d(result, "plot_controls3d")
    axes = _axes(ax, 3, height=2.6)
    t = result.t
    limits = _limits3(result)
    for i, (axis, (name, label, unit)) in enumerate(zip(axes, _CHANNEL_LABELS, strict=False)):
        commanded = getattr(result, name)
        peak = float(np.nanmax(np.abs(commanded))) if len(result) else 0.0
        axis.plot(
            t, commanded, color="tab:orange", lw=THIN, zorder=2, label=f"{label} commanded (peak {peak:.3g} {unit})"
        )
        axis.plot(
            t, getattr(result, f"{name}_applied"), color="tab:blue", lw=1.0, zorder=3, label="applied (saturated)"
        )
        if limits is not None:
            lim = limits[i]
            axis.axhline(lim, color="k", ls="--", lw=1.0, zorder=1, label=f"±{lim:g} {unit} (limit)")
            axis.axhline(-lim, color="k", ls="--", lw=1.0, zorder=1)
            if peak > _CLIP * lim:
                axis.set_ylim(-_CLIP * lim, _CLIP * lim)
        if i == 0:
            _note_failure(axis, result)
        title = _title(result, "forces and moments") if i == 0 else None
        _finish(axis, f"{name} [{unit}]", title, xlabel="t [s]" if i == len(axes) - 1 else None)
    return axes[0].figure  # type: ignore[return-value]


def _adaptive_units(result: Result) -> tuple[str, str, str]:
    sc = result.scenario
    if sc is not None and sc.dimension == 3 and sc["controller.kind"] == "fuzzy" and sc["controller.units"] != "si":
        return ("m/s²", "rad/s²", "rad/s²")
    return ("N", "N·m", "N·m")


def plot_adaptive(result: Result, ax: Any = None) -> Figure:
    """The adaptive states per channel (u, q, r). Adaptive fuzzy controller:
    the fuzzy approximation ξ̂ᵀS, the bound D̂ and the gain estimate ĝ (a 3 × 3
    grid, rows by quantity; ĝ on a log scale when it grows past 10³, as the
    escaping paper law does). Fuzzy SMC: ρ̂ = ξ̂ᵀS (three panels). ``ax``: the
    Axes to draw into (9 or 3, row-major)."""
    _require_3d(result, "plot_adaptive")
    arrays = result.arrays
    fuzzy = "g_hat" in arrays
    if not fuzzy and "rho" not in arrays:
        raise ValueError("plot_adaptive: the run has neither D_hat/g_hat/fuzzy nor rho histories")
    rows = (("fuzzy", "ξ̂ᵀS"), ("D_hat", "D̂"), ("g_hat", "ĝ")) if fuzzy else (("rho", "ρ̂ = ξ̂ᵀS"),)
    if ax is None:
        _, grid = plt.subplots(
            len(rows), 3, sharex=True, squeeze=False, figsize=(14, 2.8 * len(rows) + 0.6), layout="constrained"
        )
        axes = list(grid.ravel())
    else:
        axes = [ax] if isinstance(ax, Axes) else list(ax)
    units = _adaptive_units(result)
    channel_names = ("u", "q", "r")
    sc = result.scenario
    g_max = sc["controller"].get("g_max") if sc is not None and sc.dimension == 3 else None
    k = 0
    for r, (name, symbol) in enumerate(rows):
        values = arrays[name]
        for c in range(3):
            if k >= len(axes):
                break
            axis = axes[k]
            k += 1
            axis.plot(result.t, values[:, c], lw=1.0, label=f"{symbol}, channel {channel_names[c]}")
            finite = values[:, c][np.isfinite(values[:, c])]
            if name == "g_hat" and finite.size and finite.max() > 1e3 and finite.min() > 0:
                axis.set_yscale("log")
            if name == "g_hat" and g_max is not None:
                axis.axhline(g_max, color="k", ls="--", lw=1.0, label=f"ĝ_max = {g_max:g} (projection)")
            unit = "-" if name == "g_hat" else units[c]
            title = _title(result, "adaptive states" if fuzzy else "fuzzy SMC ρ̂") if k == 1 else None
            _finish(axis, f"{symbol} [{unit}]", title, xlabel="t [s]" if r == len(rows) - 1 else None)
    return axes[0].figure  # type: ignore[return-value]


def plot_los3d(result: Result, ax: _AxesArg = None) -> Figure:
    """The 3-D LOS controller's references and estimates: psi with psi_d, theta
    with theta_d, and the estimates against the crab angles they estimate — ALOS:
    beta-hat_c with beta, alpha-hat_c with alpha (the flow angles of SPEC section 8
    from the over-ground state); ILOS: y_int, z_int (four panels; given fewer
    Axes, the first ones)."""
    _require_3d(result, "plot_los3d")
    a = result.arrays
    if "psi_d" not in a or "theta_d" not in a:
        raise ValueError("plot_los3d: not a run of the 3-D LOS controller (no psi_d, theta_d)")
    axes = _axes(ax, 4, height=2.3)
    t = result.t
    alos = "beta_hat" in a
    panels = [
        ((("psi", "ψ", "tab:blue", "-"), ("psi_d", "ψ_d (LOS)", "k", "--")), "ψ [rad]"),
        ((("theta", "θ", "tab:blue", "-"), ("theta_d", "θ_d (LOS)", "k", "--")), "θ [rad]"),
    ]
    if alos:
        panels += [
            ((("beta", "β (crab angle, from the state)", "tab:blue", "-"), ("beta_hat", "β̂_c", "k", "--")), "β [rad]"),
            ((("alpha", "α (from the state)", "tab:blue", "-"), ("alpha_hat", "α̂_c", "k", "--")), "α [rad]"),
        ]
    else:
        panels += [
            ((("y_int", "y_int (ILOS)", "tab:blue", "-"),), "y_int [m]"),
            ((("z_int", "z_int (ILOS)", "tab:blue", "-"),), "z_int [m]"),
        ]
    series = dict(a)
    if len(result):  # psi is continuous, psi_d wraps with psi_p: draw psi_d on psi's branch
        psi_d = np.unwrap(a["psi_d"])
        series["psi_d"] = psi_d + 2.0 * np.pi * np.round((a["psi"][0] - psi_d[0]) / (2.0 * np.pi))
    for i, (axis, (lines, ylabel)) in enumerate(zip(axes, panels, strict=False)):
        _mark_sudden(axis, result)
        for name, label, color, style in lines:
            axis.plot(t, series[name], color=color, ls=style, lw=1.0 if style == "--" else 1.4, label=label)
        title = _title(result, "LOS references and estimates") if i == 0 else None
        _finish(axis, ylabel, title, xlabel="t [s]" if i == len(axes) - 1 else None)
    return axes[0].figure  # type: ignore[return-value]


def _waypoints(result: Result) -> np.ndarray | None:
    """The (n, 3) waypoints of a ``polyline3d`` or ``waypoints3d`` path, else None."""
    sc = result.scenario
    if sc is None or sc["path.kind"] not in ("polyline3d", "waypoints3d"):
        return None
    return np.asarray(sc["path.points"], dtype=float)


def plot_mission3d(result: Result, ax: _AxesArg = None) -> Figure:
    """A waypoint mission (``path.kind = "polyline3d"`` or ``"waypoints3d"``): the plan
    (east y across, north x up, the waypoints numbered, the switching circles of a
    polyline), the depth against the path's depth at the target, the cross- and
    vertical-track errors with the times the target passes each waypoint, and the
    actuator commands (delta_r, delta_s when the run has them, else tau_u, tau_q,
    tau_r as fractions of their limits). Four Axes, or the ones given."""
    if result.dimension not in (3, 6) or "ye" not in result.arrays:
        raise ValueError("plot_mission3d: a run of a 3-D controller (the Do & Pan vehicle or the steered REMUS 100)")
    wp = _waypoints(result)
    if wp is None:
        raise ValueError("plot_mission3d: the path is not a waypoint path (path.kind = 'polyline3d' or 'waypoints3d')")
    if ax is None:
        fig = plt.figure(figsize=(13, 9), layout="constrained")
        grid = fig.add_gridspec(3, 2, height_ratios=(1.3, 1.0, 1.0))
        axes = [fig.add_subplot(grid[0, :]), fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[1, 1])]
        axes.append(fig.add_subplot(grid[2, :], sharex=axes[1]))
    else:
        axes = _axes(ax, 4)
    sc = result.scenario
    assert sc is not None
    path = sc.build().path
    t = result.t
    plan = axes[0]
    points = _path3(result)
    if points is not None:
        plan.plot(points[:, 1], points[:, 0], "k--", lw=1.0, label="path", zorder=3)
    plan.plot(result.y, result.x, lw=1.5, label="vehicle")
    plan.plot(wp[:, 1], wp[:, 0], "o", color="tab:red", ms=5, label="waypoints", zorder=4)
    radius = sc["path.switch_radius"] if sc["path.kind"] == "polyline3d" else 0.0
    for i, w in enumerate(wp):
        plan.annotate(
            f"{i} (z = {w[2]:g} m)", (w[1], w[0]), textcoords="offset points", xytext=(4, 6), fontsize="small"
        )
        if radius > 0.0:
            plan.add_patch(plt.Circle((w[1], w[0]), radius, fill=False, color="tab:red", lw=0.8))
    plan.set_aspect("equal", adjustable="datalim")
    plan.set_xlabel("east y [m]")
    _finish(plan, "north x [m]", _title(result, "waypoint mission (plan)"), xlabel=None)
    # Depth: the vehicle's and the path's at the target P(varpi).
    depth = axes[1] if len(axes) > 1 else None
    passes = t[1:][np.diff(np.searchsorted(np.asarray(path.knots), result.varpi, side="right")) != 0]
    if depth is not None:
        target = path.sample(result.varpi)[:, 2] if len(result) else np.empty(0)
        depth.plot(t, result.z, lw=1.4, label="z (vehicle)")
        depth.plot(t, target, "k--", lw=1.0, label="z of P(ϖ) (path)")
        depth.invert_yaxis()
        _finish(depth, "z [m] (depth)", "depth", xlabel="t [s]")
    if len(axes) > 2:
        err = axes[2]
        err.plot(t, result.ye, lw=1.2, label="y_e (cross-track)")
        err.plot(t, result.ze, lw=1.2, label="z_e (vertical-track)")
        for k, tp in enumerate(passes):
            err.axvline(tp, color="0.6", lw=0.8, ls=":", label="target passes a waypoint" if k == 0 else None)
        _finish(err, "error [m]", "path errors", xlabel="t [s]")
    if len(axes) > 3:
        act = axes[3]
        a = result.arrays
        if "delta_r" in a and "delta_s" in a:
            for name, label in (("delta_r", "δ_r (rudder)"), ("delta_s", "δ_s (stern planes)")):
                act.plot(t, np.degrees(a[name]), lw=1.0, label=label)
            extra = None
            if "rpm" in a:
                extra = act.twinx()
                extra.plot(t, a["rpm"], color="0.5", lw=0.8, label="n (propeller, right axis)")
                extra.set_ylabel("n [rpm]")
            _finish(act, "fin command [deg]", "actuator commands", xlabel="t [s]", extra=extra)
        else:
            limits = _limits3(result) or (1.0, 1.0, 1.0)
            for (name, label, _), lim in zip(_CHANNEL_LABELS, limits, strict=True):
                act.plot(t, getattr(result, f"{name}_applied") / lim, lw=1.0, label=f"{label} / {lim:g}")
            _finish(act, "applied / limit [-]", "actuator commands (fractions of the limits)", xlabel="t [s]")
    return axes[0].figure  # type: ignore[return-value]


def figures3d(result: Result) -> dict[str, Callable[[Result], Figure]]:
    """The figures of a 3-D run: :data:`FIGURES_3D`, ``adaptive`` only when the run has
    adaptive histories (fuzzy, FSMC), ``los`` (:func:`plot_los3d`) for the LOS controller and
    ``mission`` (:func:`plot_mission3d`) on a waypoint path."""
    figures = dict(FIGURES_3D)
    a = result.arrays
    if "g_hat" not in a and "rho" not in a:
        del figures["adaptive"]
    if "psi_d" in a:
        figures["los"] = plot_los3d
    if _waypoints(result) is not None:
        figures["mission"] = plot_mission3d
    return figures


def plot_all3d(result: Result) -> Figure:
    """One figure with the 3-D plots: trajectory, projections, errors, u, q, r
    with their virtual inputs, and the three forces/moments."""
    _require_3d(result, "plot_all3d")
    fig = plt.figure(figsize=(18, 14), layout="constrained")
    grid = fig.add_gridspec(3, 3)
    plot_trajectory3d(result, fig.add_subplot(grid[0, 0], projection="3d"))
    plot_projections(result, [fig.add_subplot(grid[0, 1]), fig.add_subplot(grid[0, 2])])
    plot_errors3d(result, [fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[1, 1])])
    velocities = grid[1, 2].subgridspec(2, 1)
    plot_velocities3d(result, [fig.add_subplot(velocities[0]), fig.add_subplot(velocities[1])])
    plot_controls3d(result, [fig.add_subplot(grid[2, c]) for c in range(3)])
    return fig


#: File name stem -> plot function of a 3-D run, for :func:`save_figures`.
FIGURES_3D: dict[str, Callable[[Result], Figure]] = {
    "trajectory3d": plot_trajectory3d,
    "projections": plot_projections,
    "errors3d": plot_errors3d,
    "velocities": plot_velocities3d,
    "controls": plot_controls3d,
    "adaptive": plot_adaptive,
}
