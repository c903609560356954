"""Figures of a comparison: one quantity of several runs overlaid."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from auvpath import _core
from auvpath.plots._common import _INSET, _LABELS, THIN, _axes, _AxesArg, _finish
from auvpath.plots.names import QUANTITIES, QUANTITIES_3D
from auvpath.plots.three_d import _CLIP, _axes3d, _comparable_ranges, _limits3, _mark_sudden, _path3
from auvpath.plots.two_d import _true_groups

if TYPE_CHECKING:
    from auvpath.study.compare import Comparison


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
        channel = _core.CHANNELS_3D.index(quantity)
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
