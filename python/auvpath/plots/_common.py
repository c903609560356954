"""Shared parts of the figures: axes, titles, legends, line widths."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
from matplotlib.axes import Axes

if TYPE_CHECKING:
    from auvpath.results import Result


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
