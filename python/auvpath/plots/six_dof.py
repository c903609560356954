"""Figures of a 6-DOF open-loop run (the REMUS 100): the track in the
horizontal plane (north up, east right) and the depth, the velocities and
rates, the attitude, and the actuator commands against the applied
(saturated) values."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from auvpath.plots._common import _axes, _AxesArg, _finish, _title

if TYPE_CHECKING:
    from auvpath.results import Result


def _require_6dof(result: Result, what: str) -> None:
    if result.dimension != 6:
        raise ValueError(f"{what}: a 6-DOF plot, for runs of a 6-DOF vehicle (vehicle.model = 'remus100')")


def plot_track6(result: Result, ax: _AxesArg = None) -> Figure:
    """The plan view (east right, north up, equal axes) and the depth z(t) (down)."""
    _require_6dof(result, "plot_track6")
    if ax is None:
        _, (plan, depth) = plt.subplots(1, 2, figsize=(12, 5), layout="constrained")
    else:
        axes = _axes(ax, 2)
        plan, depth = axes[0], axes[1] if len(axes) > 1 else None  # type: ignore[assignment]
    if "sat_rpm" in result.arrays and result.scenario is not None:
        # a steered run: the path over the run's mu range (east right, north up)
        param = result.arrays["mu" if "mu" in result.arrays else "varpi"]  # 2-D or 3-D steered
        mu = param[np.isfinite(param)]
        if mu.size:
            lo, hi = float(mu.min()), float(mu.max())
            pad = 0.05 * (hi - lo) if hi > lo else 1.0
            points = result.scenario.build().path.sample(np.linspace(lo - pad, hi + pad, 1000))  # type: ignore[union-attr]
            plan.plot(points[:, 1], points[:, 0], "k--", lw=1.0, label="path")
    plan.plot(result.y, result.x, lw=1.5, label="vehicle")
    if len(result):
        plan.plot(result.y[:1], result.x[:1], "o", color="tab:green", label="start")
        plan.plot(result.y[-1:], result.x[-1:], "s", color="tab:red", label="end")
    plan.set_aspect("equal", adjustable="datalim")
    _finish(plan, "north x [m]", _title(result, "track"), xlabel="east y [m]")
    if depth is not None:
        depth.plot(result.t, result.z, lw=1.2)
        depth.invert_yaxis()
        _finish(depth, "depth z [m]", "depth")
    return plan.figure  # type: ignore[return-value]


def plot_velocities6(result: Result, ax: _AxesArg = None) -> Figure:
    """Surge, sway, heave and the speed over ground; the angular rates p, q, r."""
    _require_6dof(result, "plot_velocities6")
    axes = _axes(ax, 2)
    for name in ("u", "v", "w", "speed"):
        axes[0].plot(result.t, result.arrays[name], lw=1.2, label=name)
    _finish(axes[0], "m/s", _title(result, "velocities"))
    if len(axes) > 1:
        for name in ("p", "q", "r"):
            axes[1].plot(result.t, result.arrays[name], lw=1.2, label=name)
        _finish(axes[1], "rad/s")
    return axes[0].figure  # type: ignore[return-value]


def plot_attitude6(result: Result, ax: _AxesArg = None) -> Figure:
    """Roll, pitch (deg) and the unwrapped yaw (deg)."""
    _require_6dof(result, "plot_attitude6")
    axes = _axes(ax, 2)
    axes[0].plot(result.t, np.degrees(result.phi), lw=1.2, label="φ (roll)")
    axes[0].plot(result.t, np.degrees(result.theta), lw=1.2, label="θ (pitch)")
    _finish(axes[0], "deg", _title(result, "attitude"))
    if len(axes) > 1:
        axes[1].plot(result.t, np.degrees(np.unwrap(result.psi)), lw=1.2, label="ψ (yaw, unwrapped)")
        _finish(axes[1], "deg")
    return axes[0].figure  # type: ignore[return-value]


def plot_actuators6(result: Result, ax: _AxesArg = None) -> Figure:
    """The commanded and applied (saturated) propeller speed and fin angles."""
    _require_6dof(result, "plot_actuators6")
    axes = _axes(ax, 2)
    axes[0].plot(result.t, result.rpm, "--", lw=1.0, label="rpm commanded")
    axes[0].plot(result.t, result.rpm_applied, lw=1.4, label="rpm applied")
    _finish(axes[0], "rpm", _title(result, "actuators"))
    if len(axes) > 1:
        for name, label in (("delta_r", "δ_r"), ("delta_s", "δ_s")):
            axes[1].plot(result.t, np.degrees(result.arrays[name]), "--", lw=1.0, label=f"{label} commanded")
            axes[1].plot(result.t, np.degrees(result.arrays[f"{name}_applied"]), lw=1.4, label=f"{label} applied")
        _finish(axes[1], "deg")
    return axes[0].figure  # type: ignore[return-value]


def plot_steering6(result: Result, ax: _AxesArg = None) -> Figure:
    """A steered run (a 2-D controller on the REMUS 100): the cross-track error y1 and
    the depth error, the demanded and achieved (F, Gamma), and the saturation of each
    actuator (the ticks its command was clamped). A 3-D steered run: the path-frame
    errors (x_e, y_e, z_e), the demanded and achieved tau_u, tau_q, tau_r, the saturation."""
    _require_6dof(result, "plot_steering6")
    if "sat_rpm" not in result.arrays:
        raise ValueError("plot_steering6: for a steered run (vehicle.model = 'remus100' with a 2-D controller)")
    if "ze" in result.arrays:
        return _steering3(result, ax)
    axes = _axes(ax, 4)
    axes[0].plot(result.t, result.y1, lw=1.2, label="y1 (cross-track)")
    sc = result.scenario
    if sc is not None and sc["autopilot.enabled"]:
        axes[0].plot(result.t, result.z - sc["autopilot.depth"], lw=1.2, label="z - z_d")
    _finish(axes[0], "m", _title(result, "path and depth errors"))
    if len(axes) > 1:
        axes[1].plot(result.t, result.F, "--", lw=1.0, label="F demanded")
        axes[1].plot(result.t, result.F_achieved, lw=1.2, label="F achieved")
        _finish(axes[1], "N")
    if len(axes) > 2:
        axes[2].plot(result.t, result.Gamma, "--", lw=1.0, label="Γ demanded")
        axes[2].plot(result.t, result.Gamma_achieved, lw=1.2, label="Γ achieved")
        _finish(axes[2], "N m")
    if len(axes) > 3:
        _saturation(result, axes[3])
    return axes[0].figure  # type: ignore[return-value]


def _saturation(result: Result, ax: Axes) -> None:
    for k, (name, label) in enumerate((("sat_rpm", "rpm"), ("sat_delta_r", "δ_r"), ("sat_delta_s", "δ_s"))):
        share = 100.0 * float(np.mean(result.arrays[name])) if len(result) else 0.0
        ax.step(result.t, result.arrays[name] + 1.5 * k, where="post", lw=1.0, label=f"{label} ({share:.1f} %)")
    ax.set_yticks([])
    _finish(ax, "saturated", xlabel="t [s]")


def _steering3(result: Result, ax: _AxesArg) -> Figure:
    """A 3-D steered run: the path-frame errors, each demanded against achieved force, saturation."""
    axes = _axes(ax, 5)
    for name, label in (("xe", "x_e (along)"), ("ye", "y_e (cross)"), ("ze", "z_e (vertical)")):
        axes[0].plot(result.t, result.arrays[name], lw=1.2, label=label)
    _finish(axes[0], "m", _title(result, "path errors"))
    for k, (name, label, unit) in enumerate((("tau_u", "τ_u", "N"), ("tau_q", "τ_q", "N m"), ("tau_r", "τ_r", "N m"))):
        if len(axes) > k + 1:
            axes[k + 1].plot(result.t, result.arrays[name], "--", lw=1.0, label=f"{label} demanded")
            axes[k + 1].plot(result.t, result.arrays[f"{name}_achieved"], lw=1.2, label=f"{label} achieved")
            _finish(axes[k + 1], unit)
    if len(axes) > 4:
        _saturation(result, axes[4])
    return axes[0].figure  # type: ignore[return-value]


#: Figure name -> function, for a 6-DOF run.
FIGURES_6DOF: dict[str, Callable[..., Figure]] = {
    "track": plot_track6,
    "velocities": plot_velocities6,
    "attitude": plot_attitude6,
    "actuators": plot_actuators6,
}


#: Figure name -> function, for a steered run (the 6-DOF figures and the steering).
FIGURES_STEERED: dict[str, Callable[..., Figure]] = {**FIGURES_6DOF, "steering": plot_steering6}


def plot_all6(result: Result) -> Figure:
    """One figure with the track, the velocities, the attitude and the actuators."""
    _require_6dof(result, "plot_all6")
    fig = plt.figure(figsize=(16, 9), layout="constrained")
    grid = fig.add_gridspec(2, 4)
    plot_track6(result, [fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[1, 0])])
    plot_velocities6(result, [fig.add_subplot(grid[0, 1]), fig.add_subplot(grid[1, 1])])
    plot_attitude6(result, [fig.add_subplot(grid[0, 2]), fig.add_subplot(grid[1, 2])])
    plot_actuators6(result, [fig.add_subplot(grid[0, 3]), fig.add_subplot(grid[1, 3])])
    return fig
