"""Figures of a 2-D run (LS07, LJ08): trajectory, errors, heading, velocities, controls, estimates."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from auvpath import _core
from auvpath.plots._common import _INSET, _LABELS, THIN, _axes, _AxesArg, _finish, _is_kinematic, _title

if TYPE_CHECKING:
    from auvpath.results import Result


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
    applied = "F_applied" in result.arrays  # a run with actuator limits (SPEC section 13)
    if len(axes) > 1:
        if applied:
            top.plot(t, result.F_applied, color="k", lw=THIN, ls="--", label="F applied")
        _finish(top, "F [N]", _title(result, "controls"), xlabel=None if stacked else "t [s]")
        axes[1].plot(t, result.Gamma, color="tab:orange", lw=THIN, label="Γ (yaw torque)")
        if applied:
            axes[1].plot(t, result.Gamma_applied, color="k", lw=THIN, ls="--", label="Γ applied")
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
        from auvpath.plots.three_d import plot_all3d

        return plot_all3d(result)
    if result.dimension == 6:
        from auvpath.plots.six_dof import plot_all6

        return plot_all6(result)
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
