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

if TYPE_CHECKING:
    from auvpath.result import Result

__all__ = [
    "plot_all",
    "plot_controls",
    "plot_errors",
    "plot_heading",
    "plot_trajectory",
    "plot_velocities",
    "save_figures",
]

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


def plot_controls(result: Result, ax: _AxesArg = None) -> Figure:
    """Surge force F and yaw torque Γ."""
    stacked = ax is None
    axes = _axes(ax, 2)
    t = result.t
    top = axes[0]
    top.plot(t, result.F, color="tab:blue", label="F (surge force)")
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
        axes[1].plot(t, result.Gamma, color="tab:orange", label="Γ (yaw torque)")
        _finish(axes[1], "Γ [N·m]")
    else:
        twin = top.twinx()
        twin.plot(t, result.Gamma, color="tab:orange", lw=1.0, label="Γ (yaw torque)")
        twin.set_ylabel("Γ [N·m]")
        _finish(top, "F [N]", _title(result, "controls"), extra=twin)
    return axes[0].figure  # type: ignore[return-value]


def plot_all(result: Result) -> Figure:
    """One figure with every plot: trajectory, errors (linear and log), heading,
    velocities and controls."""
    fig = plt.figure(figsize=(16, 9), layout="constrained")
    grid = fig.add_gridspec(2, 3)
    plot_trajectory(result, fig.add_subplot(grid[0, 0]))
    plot_errors(result, [fig.add_subplot(grid[0, 1]), fig.add_subplot(grid[0, 2])])
    plot_heading(result, fig.add_subplot(grid[1, 0]))
    plot_velocities(result, fig.add_subplot(grid[1, 1]))
    plot_controls(result, fig.add_subplot(grid[1, 2]))
    return fig


#: File name stem -> plot function, for :func:`save_figures`.
FIGURES: dict[str, Callable[[Result], Figure]] = {
    "trajectory": plot_trajectory,
    "errors": plot_errors,
    "heading": plot_heading,
    "velocities": plot_velocities,
    "controls": plot_controls,
}


def save_figures(result: Result, out_dir: str | os.PathLike[str], *, dpi: int = 120, **savefig: Any) -> list[Path]:
    """Write one PNG per quantity (trajectory, errors, heading, velocities,
    controls) into ``out_dir`` (created if needed); returns the paths written.
    Each figure is closed after saving."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for stem, function in FIGURES.items():
        fig = function(result)
        try:
            path = out / f"{stem}.png"
            fig.savefig(path, dpi=dpi, **savefig)
            written.append(path)
        finally:
            plt.close(fig)
    return written
