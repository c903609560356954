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

if TYPE_CHECKING:
    from auvpath.comparison import Comparison
    from auvpath.result import Result

__all__ = [
    "plot_all",
    "plot_comparison",
    "plot_controls",
    "plot_d_hat",
    "plot_errors",
    "plot_heading",
    "plot_p_hat",
    "plot_q_hat",
    "plot_trajectory",
    "plot_velocities",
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
        from auvpath.scenario import _q_bounds

        bounds = _q_bounds(result.scenario["controller"], result.scenario.build().model)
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
    and d̂ (each divided by the true values)."""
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


def save_figures(result: Result, out_dir: str | os.PathLike[str], *, dpi: int = 120, **savefig: Any) -> list[Path]:
    """Write one PNG per quantity (trajectory, errors, heading, velocities,
    controls; and p_hat, q_hat, d_hat when the run has them) into ``out_dir``
    (created if needed); returns the paths written. Each figure is closed
    after saving."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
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
    ``"d_hat"`` (the runs that have them, one panel per entry).
    """
    from auvpath.comparison import QUANTITIES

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
