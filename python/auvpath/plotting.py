"""Plots of a :class:`~auvpath.Result` (matplotlib, imported by this module only).

Every function takes ``(result, ax=None)`` and returns the
:class:`~matplotlib.figure.Figure` it drew on. With ``ax=None`` it makes a new
figure (through :mod:`matplotlib.pyplot`, so it shows in notebooks and with
``plt.show()``); otherwise it draws into the given Axes. Functions with two
panels accept a pair of Axes; given a single Axes, :func:`plot_velocities` and
:func:`plot_controls` put their second quantity on a twin y axis and
:func:`plot_errors` draws the linear panel only. Library code never calls
``plt.show()``; :func:`save_figures` closes the figures it makes.

Path samples come from the scenario's path object (``path.sample(mu)``), over
the run's range of the virtual-target parameter μ plus a margin.

The estimate plots of the robust controller (:func:`plot_q_hat`,
:func:`plot_p_hat`, :func:`plot_d_hat`) draw the true values (the plant's,
:meth:`Scenario.parameter_groups`) when the scenario is known. Control and
estimate histories are drawn at full resolution with thin lines, so the
chattering of the switching law shows.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from auvpath import _core
from auvpath.result import CHANNELS_3D, Z21_SUDDEN_WINDOW

if TYPE_CHECKING:
    from auvpath.comparison import Comparison
    from auvpath.result import Result

__all__ = [
    "plot_adaptive",
    "plot_all",
    "plot_all3d",
    "plot_comparison",
    "plot_controls",
    "plot_controls3d",
    "plot_d_hat",
    "plot_errors",
    "plot_errors3d",
    "plot_heading",
    "plot_p_hat",
    "plot_projections",
    "plot_q_hat",
    "plot_trajectory",
    "plot_trajectory3d",
    "plot_velocities",
    "plot_velocities3d",
    "save_figures",
]

#: Line width of the control and estimate histories: thin, so that the
#: sample-to-sample chattering of the robust controller stays visible.
THIN = 0.6
#: Position of the steady-state zoom inset (axes fraction): right of the
#: transient, left of the legend.
_INSET = (0.22, 0.45, 0.4, 0.45)
#: Axis labels of the estimated parameter groups (units in brackets).
_LABELS: dict[str, tuple[str, ...]] = {
    "q": ("q̂1 = Y_v/m_v [-]", "q̂2 = Y_v|v|/m_v [1/m]", "q̂3 = m_ur/m_v [-]"),
    "p": ("m_r", "m_r q3", "m_r q1", "m_r q2", "N_v", "N_v|v|", "N_r"),
    "d": ("m̂_u [kg]", "X̂_uu [kg/m]", "X̂_vv [kg/m]"),
}

_AxesArg = Axes | Sequence[Axes] | None


def _title(result: Result, what: str) -> str:
    name = result.scenario.name if result.scenario is not None else "auvpath run"
    status = "" if result.ok else f" [{result.status}]"
    return f"{name}: {what}{status}"


def _axes(ax: _AxesArg, panels: int, height: float = 3.0) -> list[Axes]:
    """The Axes to draw on: a new figure with ``panels`` rows, or those given."""
    if ax is None:
        _, grid = plt.subplots(
            panels, 1, sharex=True, squeeze=False, figsize=(8, height * panels), layout="constrained"
        )
        return list(grid[:, 0])
    if isinstance(ax, Axes):
        return [ax]
    given = list(ax)
    if not 1 <= len(given) <= panels or not all(isinstance(a, Axes) for a in given):
        raise ValueError(f"ax must be None, an Axes or a sequence of up to {panels} Axes")
    return given


def _finish(
    ax: Axes, ylabel: str, title: str | None = None, xlabel: str | None = "t [s]", extra: Axes | None = None
) -> None:
    ax.set_ylabel(ylabel)
    if xlabel:
        ax.set_xlabel(xlabel)
    if title:
        ax.set_title(title)
    ax.grid(True, alpha=0.4)
    handles, labels = ax.get_legend_handles_labels()
    if extra is not None:
        more_h, more_l = extra.get_legend_handles_labels()
        handles, labels = handles + more_h, labels + more_l
    if handles:
        ax.legend(handles, labels, loc="best", fontsize="small")


def _is_kinematic(result: Result) -> bool:
    return result.scenario is not None and result.scenario["controller.kind"] == "kinematic"


def plot_trajectory(result: Result, ax: Axes | None = None, *, arrows: int = 8, margin: float = 0.05) -> Figure:
    """Vehicle track in the x-y plane against the path.

    Parameters
    ----------
    result:
        The run; the path is drawn when ``result.scenario`` is known.
    ax:
        Axes to draw on, or ``None`` for a new figure.
    arrows:
        Number of heading arrows along the track (0 for none).
    margin:
        Path drawn over the run's μ range extended by this fraction on each side.
    """
    (ax,) = _axes(ax, 1, height=6.0)
    x, y, psi = result.x, result.y, result.psi
    if result.scenario is not None:
        mu = result.mu[np.isfinite(result.mu)]
        if mu.size:
            lo, hi = float(mu.min()), float(mu.max())
            pad = margin * (hi - lo) if hi > lo else 1.0
            path = result.scenario.build().path
            points = path.sample(np.linspace(lo - pad, hi + pad, 1000))
            ax.plot(points[:, 0], points[:, 1], "k--", lw=1.0, label="path")
            target = path.sample(np.array([mu[-1]]))
            ax.plot(target[:, 0], target[:, 1], "kx", ms=8, label="virtual target (end)")
    ax.plot(x, y, lw=1.5, label="vehicle")
    if len(result):
        ax.plot(x[:1], y[:1], "o", color="tab:green", label="start")
        ax.plot(x[-1:], y[-1:], "s", color="tab:red", label="end")
        if arrows > 0:
            idx = np.unique(np.linspace(0, len(result) - 1, arrows).astype(int))
            # Drawing a heading arrow from the recorded yaw angle, not a model equation.
            ax.quiver(
                x[idx],
                y[idx],
                np.cos(psi[idx]),
                np.sin(psi[idx]),
                angles="xy",
                pivot="tail",
                width=0.004,
                color="tab:blue",
                alpha=0.8,
            )
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    _finish(ax, "y [m]", _title(result, "trajectory"), xlabel=None)
    return ax.figure  # type: ignore[return-value]


def plot_errors(result: Result, ax: _AxesArg = None) -> Figure:
    """Along-track s1 and cross-track y1 against time, linear and (second panel) log |·|."""
    stacked = ax is None  # a new figure: two rows sharing the time axis
    axes = _axes(ax, 2)
    t = result.t
    lin = axes[0]
    lin.plot(t, result.s1, label="s1 (along-track)")
    lin.plot(t, result.y1, label="y1 (cross-track)")
    lin.axhline(0.0, color="k", lw=0.5)
    _finish(lin, "error [m]", _title(result, "path-following errors"), xlabel=None if stacked else "t [s]")
    if len(axes) > 1:
        log = axes[1]
        drawn = False
        for name, label in (("s1", "|s1|"), ("y1", "|y1|")):
            mag = np.abs(getattr(result, name))
            mag = np.where(np.isfinite(mag) & (mag > 0), mag, np.nan)
            if np.any(np.isfinite(mag)):
                log.plot(t, mag, label=label)
                drawn = True
        if drawn:
            log.set_yscale("log")
        _finish(log, "|error| [m]")
    return axes[0].figure  # type: ignore[return-value]


def plot_heading(result: Result, ax: Axes | None = None) -> Figure:
    """Heading error ψ − δ with its parts ψ (psi_e) and δ (delta)."""
    (ax,) = _axes(ax, 1)
    t = result.t
    ax.plot(t, result.psi_e - result.delta, lw=1.8, label="ψ − δ (heading error)")
    ax.plot(t, result.psi_e, lw=1.0, label="ψ (velocity to tangent)")
    ax.plot(t, result.delta, lw=1.0, ls="--", label="δ (approach angle)")
    ax.axhline(0.0, color="k", lw=0.5)
    _finish(ax, "angle [rad]", _title(result, "heading"))
    return ax.figure  # type: ignore[return-value]


def plot_velocities(result: Result, ax: _AxesArg = None) -> Figure:
    """Surge u and sway v (with the desired u_d), and yaw rate r."""
    stacked = ax is None
    axes = _axes(ax, 2)
    t = result.t
    top = axes[0]
    top.plot(t, result.u, label="u (surge)")
    top.plot(t, result.v, label="v (sway)")
    if result.scenario is not None:
        top.axhline(result.scenario["controller.u_d"], color="k", ls="--", lw=1.0, label="u_d")
    if len(axes) > 1:
        _finish(top, "speed [m/s]", _title(result, "velocities"), xlabel=None if stacked else "t [s]")
        axes[1].plot(t, result.r, color="tab:green", label="r (yaw rate)")
        _finish(axes[1], "yaw rate [rad/s]")
    else:
        twin = top.twinx()
        twin.plot(t, result.r, color="tab:green", lw=1.0, label="r (yaw rate)")
        twin.set_ylabel("yaw rate [rad/s]")
        _finish(top, "speed [m/s]", _title(result, "velocities"), extra=twin)
    return axes[0].figure  # type: ignore[return-value]


def _zoom(ax: Axes, t: np.ndarray, values: np.ndarray, seconds: float, color: str) -> None:
    """An inset with the last ``seconds`` of the run at its own scale (the
    steady-state chattering is tiny against the transient)."""
    if len(t) < 3 or not seconds > 0:
        return
    window = t >= t[-1] - seconds
    part = values[window]
    if not np.all(np.isfinite(part)):
        return
    inset = ax.inset_axes(_INSET)
    inset.plot(t[window], part, color=color, lw=THIN)
    inset.set_title(f"last {seconds:g} s", fontsize="x-small")
    inset.tick_params(labelsize="x-small")
    inset.grid(True, alpha=0.4)


def plot_controls(result: Result, ax: _AxesArg = None, *, zoom: float = 5.0) -> Figure:
    """Surge force F and yaw torque Γ, every sample with thin lines, and an
    inset of the last ``zoom`` seconds at its own scale, where the steady-state
    chattering of the robust controller shows (``zoom = 0``: no inset; on a
    single Axes, the inset shows Γ)."""
    stacked = ax is None
    axes = _axes(ax, 2)
    t = result.t
    top = axes[0]
    top.plot(t, result.F, color="tab:blue", lw=THIN, label="F (surge force)")
    zoom = zoom if not _is_kinematic(result) else 0.0
    if len(axes) > 1:
        _zoom(top, t, result.F, zoom, "tab:blue")
    if _is_kinematic(result):
        top.text(
            0.5,
            0.5,
            "kinematic controller: no forces\n(u and r are commanded directly)",
            transform=top.transAxes,
            ha="center",
            va="center",
            color="0.4",
        )
    if len(axes) > 1:
        _finish(top, "F [N]", _title(result, "controls"), xlabel=None if stacked else "t [s]")
        axes[1].plot(t, result.Gamma, color="tab:orange", lw=THIN, label="Γ (yaw torque)")
        _zoom(axes[1], t, result.Gamma, zoom, "tab:orange")
        _finish(axes[1], "Γ [N·m]")
    else:
        twin = top.twinx()
        twin.plot(t, result.Gamma, color="tab:orange", lw=THIN, label="Γ (yaw torque)")
        _zoom(twin, t, result.Gamma, zoom, "tab:orange")  # one panel: the chattering quantity
        twin.set_ylabel("Γ [N·m]")
        _finish(top, "F [N]", _title(result, "controls"), extra=twin)
    return axes[0].figure  # type: ignore[return-value]


def _true_groups(result: Result) -> dict[str, list[float]] | None:
    return result.scenario.parameter_groups("vehicle") if result.scenario is not None else None


def _estimates(result: Result, group: str) -> np.ndarray:
    name = f"{group}_hat"
    arrays = result.arrays
    if name not in arrays:
        raise ValueError(
            f"the run has no {name} history (only the robust controller estimates); arrays: {', '.join(arrays)}"
        )
    return arrays[name]


def _normalised(ax: Axes, result: Result, group: str, what: str) -> None:
    """All entries of one estimate group in one panel, divided by the true
    values (by the initial estimates when the truth is unknown)."""
    values = _estimates(result, group)
    true = _true_groups(result)
    ref = np.asarray(true[group]) if true is not None else (values[0] if len(values) else np.ones(values.shape[1]))
    ref = np.where(ref != 0, ref, np.nan)
    step = "steps-post" if group == "q" else "default"
    labels = _LABELS[group]
    for i in range(values.shape[1]):
        name = labels[i].split(" [")[0].split(" = ")[0]
        ax.plot(result.t, values[:, i] / ref[i], lw=THIN, drawstyle=step, label=name)
    basis = "true value" if true is not None else "initial value"
    ax.axhline(1.0, color="k", ls="--", lw=1.0, label=basis)
    _finish(ax, f"estimate / {basis} [-]", _title(result, what))


def plot_p_hat(result: Result, ax: Axes | None = None) -> Figure:
    """The seven yaw estimates p̂ = [m_r, m_r q3, m_r q1, m_r q2, N_v, N_v|v|, N_r]
    of the robust controller, each divided by its true value (1 = exact; the
    dashed line), in one panel (LJ08 Fig. 11-12). Without a scenario they are
    divided by their initial values."""
    (ax,) = _axes(ax, 1, height=4.0)
    _normalised(ax, result, "p", "p̂ (yaw adaptation)")
    return ax.figure  # type: ignore[return-value]


def plot_q_hat(result: Result, ax: _AxesArg = None) -> Figure:
    """The switched estimates q̂1, q̂2, q̂3 of the robust controller as step
    plots, one panel each, with the switching bounds (dotted) and the true q
    (dashed) (LJ08 Fig. 13). Given a single Axes, the three are drawn there
    divided by their true values."""
    if isinstance(ax, Axes):
        _normalised(ax, result, "q", "q̂ (switching)")
        return ax.figure  # type: ignore[return-value]
    axes = _axes(ax, 3, height=2.2)
    values = _estimates(result, "q")
    true = _true_groups(result)
    bounds = None
    if result.scenario is not None and result.scenario["controller.kind"] == "robust":
        from auvpath.scenario.build import q_bounds

        model = result.scenario.build().model
        assert isinstance(model, _core.Infante)  # a robust controller is 2-D
        bounds = q_bounds(result.scenario["controller"], model)
    for i, axis in enumerate(axes):
        name = f"q{i + 1}"
        switches = result.switches
        count = f" ({switches[i]} switches)" if switches is not None else ""
        axis.plot(result.t, values[:, i], lw=THIN, drawstyle="steps-post", label=f"q̂{i + 1}{count}")
        if bounds is not None:
            key, (lo, hi) = bounds[name]
            axis.axhline(lo, color="0.4", ls=":", lw=1.0, label=f"bounds ({key})")
            axis.axhline(hi, color="0.4", ls=":", lw=1.0)
        if true is not None:
            axis.axhline(true["q"][i], color="k", ls="--", lw=1.0, label=f"true {name}")
        title = _title(result, "q̂ switching") if i == 0 else None
        _finish(axis, _LABELS["q"][i], title, xlabel="t [s]" if i == len(axes) - 1 else None)
    return axes[0].figure  # type: ignore[return-value]


def plot_d_hat(result: Result, ax: _AxesArg = None) -> Figure:
    """The surge estimates d̂ = [m_u, X_uu, X_vv] of the robust controller, one
    panel each, with the true values (dashed) (LJ08 Fig. 14). Given a single
    Axes, the three are drawn there divided by their true values."""
    if isinstance(ax, Axes):
        _normalised(ax, result, "d", "d̂ (surge adaptation)")
        return ax.figure  # type: ignore[return-value]
    axes = _axes(ax, 3, height=2.2)
    values = _estimates(result, "d")
    true = _true_groups(result)
    for i, axis in enumerate(axes):
        axis.plot(result.t, values[:, i], lw=THIN, label=_LABELS["d"][i].split(" [")[0])
        if true is not None:
            axis.axhline(true["d"][i], color="k", ls="--", lw=1.0, label="true value")
        title = _title(result, "d̂ (surge adaptation)") if i == 0 else None
        _finish(axis, _LABELS["d"][i], title, xlabel="t [s]" if i == len(axes) - 1 else None)
    return axes[0].figure  # type: ignore[return-value]


def _has_estimates(result: Result) -> bool:
    return all(f"{g}_hat" in result.arrays for g in ("q", "p", "d"))


def plot_all(result: Result) -> Figure:
    """One figure with every plot: trajectory, errors (linear and log), heading,
    velocities and controls; for the robust controller a third row with q̂, p̂
    and d̂ (each divided by the true values). A 3-D run: :func:`plot_all3d`."""
    if result.dimension == 3:
        return plot_all3d(result)
    rows = 3 if _has_estimates(result) else 2
    fig = plt.figure(figsize=(16, 4.5 * rows), layout="constrained")
    grid = fig.add_gridspec(rows, 3)
    plot_trajectory(result, fig.add_subplot(grid[0, 0]))
    plot_errors(result, [fig.add_subplot(grid[0, 1]), fig.add_subplot(grid[0, 2])])
    plot_heading(result, fig.add_subplot(grid[1, 0]))
    plot_velocities(result, fig.add_subplot(grid[1, 1]))
    plot_controls(result, fig.add_subplot(grid[1, 2]))
    if rows == 3:
        plot_q_hat(result, fig.add_subplot(grid[2, 0]))
        plot_p_hat(result, fig.add_subplot(grid[2, 1]))
        plot_d_hat(result, fig.add_subplot(grid[2, 2]))
    return fig


#: File name stem -> plot function, for :func:`save_figures`.
FIGURES: dict[str, Callable[[Result], Figure]] = {
    "trajectory": plot_trajectory,
    "errors": plot_errors,
    "heading": plot_heading,
    "velocities": plot_velocities,
    "controls": plot_controls,
}
#: The estimate figures, written when the run has the histories (robust controller).
ESTIMATE_FIGURES: dict[str, Callable[[Result], Figure]] = {
    "p_hat": plot_p_hat,
    "q_hat": plot_q_hat,
    "d_hat": plot_d_hat,
}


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
    if result._sudden_disturbance() and len(result) and result.t[-1] >= Z21_SUDDEN_WINDOW[0]:
        ax.axvspan(*Z21_SUDDEN_WINDOW, color="0.85", zorder=0, label="sudden disturbance")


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
    """Surge u with u_d; sway v and heave w; pitch rate q with q_d; yaw rate r
    with r_d (four panels; given fewer Axes, the first ones)."""
    _require_3d(result, "plot_velocities3d")
    axes = _axes(ax, 4, height=2.3)
    t = result.t
    panels = (
        ((("u", "u (surge)", "tab:blue"), ("u_d", "u_d", "k")), "u [m/s]"),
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


def save_figures(result: Result, out_dir: str | os.PathLike[str], *, dpi: int = 120, **savefig: Any) -> list[Path]:
    """Write one PNG per quantity into ``out_dir`` (created if needed); returns
    the paths written. Each figure is closed after saving.

    2-D runs: trajectory, errors, heading, velocities, controls, and p_hat,
    q_hat, d_hat when the run has them (robust controller). 3-D runs
    (:data:`FIGURES_3D`): trajectory3d, projections, errors3d, velocities,
    controls, adaptive."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    if result.dimension == 3:
        figures = dict(FIGURES_3D)
    else:
        figures = dict(FIGURES)
        if _has_estimates(result):
            figures.update(ESTIMATE_FIGURES)
    for stem, function in figures.items():
        fig = function(result)
        try:
            path = out / f"{stem}.png"
            fig.savefig(path, dpi=dpi, **savefig)
            written.append(path)
        finally:
            plt.close(fig)
    return written


# --------------------------------------------------------------- comparisons


def _compare_trajectory(cmp: Comparison, axes: list[Axes]) -> None:
    ax = axes[0]
    drawn: list[Any] = []
    for result in cmp.results:
        if result.scenario is None or result.scenario["path"] in drawn:
            continue
        mu = result.mu[np.isfinite(result.mu)]
        if mu.size:
            drawn.append(result.scenario["path"])
            lo, hi = float(mu.min()), float(mu.max())
            pad = 0.05 * (hi - lo) if hi > lo else 1.0
            points = result.scenario.build().path.sample(np.linspace(lo - pad, hi + pad, 1000))
            ax.plot(points[:, 0], points[:, 1], "k--", lw=1.0, label="path" if len(drawn) == 1 else None)
    for i, (label, result) in enumerate(zip(cmp.labels, cmp.results, strict=True)):
        ax.plot(result.x, result.y, color=f"C{i}", lw=1.2, label=label)
        if len(result):
            ax.plot(result.x[:1], result.y[:1], "o", color=f"C{i}")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    _finish(ax, "y [m]", "trajectories", xlabel=None)


def _compare_series(cmp: Comparison, axes: list[Axes], name: str, ylabel: str, title: str) -> None:
    ax = axes[0]
    for i, (label, result) in enumerate(zip(cmp.labels, cmp.results, strict=True)):
        ax.plot(result.t, getattr(result, name), color=f"C{i}", lw=THIN if name in ("F", "Gamma") else 1.2, label=label)
    if name == "u":
        u_ds = sorted({r.scenario["controller.u_d"] for r in cmp.results if r.scenario is not None})
        for j, u_d in enumerate(u_ds):
            ax.axhline(u_d, color="k", ls="--", lw=1.0, label="u_d" if j == 0 else None)
    if name in ("F", "Gamma"):
        _compare_zoom(cmp, ax, name)
    _finish(ax, ylabel, title)


def _compare_zoom(cmp: Comparison, ax: Axes, name: str, seconds: float = 5.0) -> None:
    inset = ax.inset_axes(_INSET)
    for i, result in enumerate(cmp.results):
        if len(result) < 3:
            continue
        window = result.t >= result.t[-1] - seconds
        inset.plot(result.t[window], getattr(result, name)[window], color=f"C{i}", lw=THIN)
    inset.set_title(f"last {seconds:g} s", fontsize="x-small")
    inset.tick_params(labelsize="x-small")
    inset.grid(True, alpha=0.4)


def _compare_y1(cmp: Comparison, axes: list[Axes]) -> None:
    _compare_series(cmp, axes, "y1", "y1 [m]", "cross-track error")
    axes[0].set_xlabel("")
    if len(axes) > 1:
        log = axes[1]
        for i, (label, result) in enumerate(zip(cmp.labels, cmp.results, strict=True)):
            mag = np.abs(result.y1)
            log.plot(result.t, np.where(np.isfinite(mag) & (mag > 0), mag, np.nan), color=f"C{i}", lw=1.0, label=label)
        log.set_yscale("log")
        _finish(log, "|y1| [m]")


def _compare_estimates(cmp: Comparison, axes: list[Axes], group: str) -> None:
    """Each entry of an estimate group in its own panel, runs overlaid; p-hat
    divided by the true values (its seven entries have different units)."""
    names = _LABELS[group]
    normalise = group == "p"
    for i, (label, result) in enumerate(zip(cmp.labels, cmp.results, strict=True)):
        arrays = result.arrays
        if f"{group}_hat" not in arrays or not len(result):
            continue
        values = arrays[f"{group}_hat"]
        true = _true_groups(result)
        for j, axis in enumerate(axes[: values.shape[1]]):
            ref = true[group][j] if (normalise and true is not None and true[group][j] != 0) else 1.0
            axis.plot(
                result.t,
                values[:, j] / ref,
                color=f"C{i}",
                lw=THIN,
                drawstyle="steps-post" if group == "q" else "default",
                label=label,
            )
    truths = [_true_groups(r) for r in cmp.results]
    for j, axis in enumerate(axes[: len(names)]):
        values_true = sorted({t[group][j] for t in truths if t is not None})
        for k, value in enumerate(values_true):
            axis.axhline(
                1.0 if normalise else value, color="k", ls="--", lw=1.0, label="true value" if k == 0 else None
            )
        ylabel = f"{names[j]} / true [-]" if normalise else names[j]
        title = f"{_GROUP_TITLES[group]}, runs overlaid" if j == 0 else None
        _finish(axis, ylabel, title, xlabel="t [s]" if j >= len(names) - (2 if normalise else 1) else None)


_GROUP_TITLES = {"q": "q̂ (switching)", "p": "p̂ (yaw adaptation)", "d": "d̂ (surge adaptation)"}


def plot_comparison(cmp: Comparison, quantity: str, ax: _AxesArg = None) -> Figure:
    """One quantity of several runs overlaid (see :meth:`Comparison.plot`).

    ``quantity``: ``"trajectory"``, ``"y1"`` (linear and log |y1|), ``"s1"``,
    ``"u"``, ``"F"``, ``"Gamma"`` (thin full-resolution lines with an inset of
    the last 5 s), or ``"q_hat"``, ``"p_hat"`` (divided by the true values),
    ``"d_hat"`` (the runs that have them, one panel per entry). 3-D runs:
    ``"trajectory3d"``, ``"projections"`` (x-y and x-z), ``"cross_track"``
    (linear and log, with the threshold), ``"xe"``, ``"u"``, ``"theta"``,
    ``"tau_u"``, ``"tau_q"``, ``"tau_r"`` (commanded, thin, with the
    saturation limits dashed).
    """
    from auvpath.comparison import QUANTITIES, QUANTITIES_3D

    if cmp.dimension == 3:
        if quantity not in QUANTITIES_3D:
            raise ValueError(f"unknown quantity {quantity!r} for 3-D runs; allowed: {', '.join(QUANTITIES_3D)}")
        return _plot_comparison3d(cmp, quantity, ax)
    if quantity not in QUANTITIES:
        raise ValueError(f"unknown quantity {quantity!r}; allowed: {', '.join(QUANTITIES)}")
    if quantity.endswith("_hat"):
        group = quantity[0]
        if quantity not in cmp.quantities():
            raise ValueError(f"no run of the comparison has a {quantity} history (robust controller only)")
        panels = len(_LABELS[group])
        if ax is None and group == "p":
            _, grid = plt.subplots(4, 2, sharex=True, figsize=(12, 10), layout="constrained")
            axes = list(grid.ravel())
            axes[-1].set_visible(False)
            axes = axes[:panels]
        else:
            axes = _axes(ax, panels, height=2.2)
        _compare_estimates(cmp, axes, group)
        return axes[0].figure  # type: ignore[return-value]
    if quantity == "trajectory":
        axes = _axes(ax, 1, height=6.0)
        _compare_trajectory(cmp, axes)
    elif quantity == "y1":
        axes = _axes(ax, 2)
        _compare_y1(cmp, axes)
    else:
        ylabel, title = {
            "s1": ("s1 [m]", "along-track error"),
            "u": ("u [m/s]", "surge speed"),
            "F": ("F [N]", "surge force"),
            "Gamma": ("Γ [N·m]", "yaw torque"),
        }[quantity]
        axes = _axes(ax, 1, height=3.5)
        _compare_series(cmp, axes, quantity, ylabel, title)
    return axes[0].figure  # type: ignore[return-value]


def _plot_comparison3d(cmp: Comparison, quantity: str, ax: Any) -> Figure:
    runs = list(zip(cmp.labels, cmp.results, strict=True))
    if quantity == "trajectory3d":
        ax = _axes3d(ax, "trajectory3d")
        for k, p in enumerate(_paths3(cmp)):
            ax.plot(p[:, 0], p[:, 1], p[:, 2], "k--", lw=1.0, zorder=3, label="path" if k == 0 else None)
        for i, (label, result) in enumerate(runs):
            ax.plot(result.x, result.y, result.z, color=f"C{i}", lw=1.2, label=label)
        ax.invert_zaxis()
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("z [m] (depth)")
        ax.set_title("3-D trajectories")
        ax.legend(loc="upper left", fontsize="small")
        return ax.figure  # type: ignore[no-any-return]
    if quantity == "projections":
        if ax is None:
            _, grid = plt.subplots(1, 2, figsize=(13, 5.5), layout="constrained")
            axes = list(grid)
        else:
            axes = _axes(ax, 2)
        for axis, (j, name) in zip(axes, ((1, "y"), (2, "z")), strict=False):
            for k, p in enumerate(_paths3(cmp)):
                axis.plot(p[:, 0], p[:, j], "k--", lw=1.0, zorder=3, label="path" if k == 0 else None)
            for i, (label, result) in enumerate(runs):
                axis.plot(result.x, getattr(result, name), color=f"C{i}", lw=1.2, label=label)
            first = cmp.results[0]
            if name == "y" and len(first) and _comparable_ranges(first.x, first.y):
                axis.set_aspect("equal", adjustable="datalim")
            if name == "z":
                axis.invert_yaxis()
            axis.set_xlabel("x [m]")
            what = "x-y projection (plan)" if name == "y" else "x-z projection (elevation)"
            _finish(axis, "y [m]" if name == "y" else "z [m] (depth)", what, xlabel=None)
        return axes[0].figure  # type: ignore[return-value]
    if quantity == "cross_track":
        axes = _axes(ax, 2)
        for k, axis in enumerate(axes):
            _mark_sudden(axis, cmp.results[0])
            for i, (label, result) in enumerate(runs):
                values = result.cross_track
                if k == 1:
                    values = np.where(np.isfinite(values) & (values > 0), values, np.nan)
                axis.plot(result.t, values, color=f"C{i}", lw=1.2, label=label)
            axis.axhline(cmp.threshold, color="k", ls="--", lw=1.0, label=f"{cmp.threshold:g} m")
            if k == 1:
                axis.set_yscale("log")
            heading = "cross-track error √(y_e² + z_e²), runs overlaid" if k == 0 else None
            _finish(axis, "cross-track [m]", heading, xlabel="t [s]" if k == len(axes) - 1 else None)
        return axes[0].figure  # type: ignore[return-value]
    ylabel, title = {
        "xe": ("x_e [m]", "along-track error"),
        "u": ("u [m/s]", "surge speed"),
        "theta": ("θ [rad]", "pitch"),
        "tau_u": ("tau_u [N]", "surge force τ_u (commanded)"),
        "tau_q": ("tau_q [N·m]", "pitch moment τ_q (commanded)"),
        "tau_r": ("tau_r [N·m]", "yaw moment τ_r (commanded)"),
    }[quantity]
    control = quantity.startswith("tau_")
    if control and ax is None:  # the full run and its last seconds, each on its own time axis
        _, grid = plt.subplots(2, 1, figsize=(8, 6.8), layout="constrained")
        axes = list(grid)
    else:
        axes = _axes(ax, 2 if control else 1, height=3.4)
    axis = axes[0]
    _mark_sudden(axis, cmp.results[0])
    n = len(runs)
    for i, (label, result) in enumerate(runs):
        # the first run on top: a chattering later run would hide it
        axis.plot(
            result.t,
            getattr(result, quantity),
            color=f"C{i}",
            lw=THIN if control else 1.2,
            zorder=2 + n - i,
            label=label,
        )
    if quantity == "u":
        for j, u_d in enumerate(sorted({float(r.u_d[0]) for r in cmp.results if len(r)})):
            axis.axhline(u_d, color="k", ls="--", lw=1.0, label="u_d" if j == 0 else None)
    if control:
        channel = CHANNELS_3D.index(quantity)
        limits = sorted({three[channel] for r in cmp.results if (three := _limits3(r)) is not None})
        for j, limit in enumerate(limits):
            axis.axhline(limit, color="k", ls="--", lw=1.0, label="limit" if j == 0 else None)
            axis.axhline(-limit, color="k", ls="--", lw=1.0)
        peak = max((float(np.nanmax(np.abs(getattr(r, quantity)))) for r in cmp.results if len(r)), default=0.0)
        if limits and peak > _CLIP * max(limits):
            axis.set_ylim(-_CLIP * max(limits), _CLIP * max(limits))
    _finish(axis, ylabel, f"{title}, runs overlaid", xlabel=None if control and len(axes) > 1 else "t [s]")
    if control and len(axes) > 1:
        zoom, seconds = axes[1], 5.0
        for i, (label, result) in enumerate(runs):
            if len(result) < 3:
                continue
            window = result.t >= result.t[-1] - seconds
            values = getattr(result, quantity)[window]
            zoom.plot(result.t[window], values, color=f"C{i}", lw=THIN, zorder=2 + n - i, label=label)
        zoom.set_title(f"last {seconds:g} s of each run (steady state: chattering)", fontsize="small")
        _finish(zoom, ylabel)
    return axis.figure  # type: ignore[return-value]


def _paths3(cmp: Comparison) -> list[np.ndarray]:
    """(n, 3) points of each distinct path of the runs (over the run's varpi range)."""
    drawn: list[Any] = []
    out = []
    for result in cmp.results:
        if result.scenario is None or result.scenario["path"] in drawn:
            continue
        points = _path3(result)
        if points is not None:
            drawn.append(result.scenario["path"])
            out.append(points)
    return out
