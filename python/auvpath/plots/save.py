"""Every figure of a run as PNG files."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import matplotlib.pyplot as plt

from auvpath.plots.six_dof import FIGURES_6DOF, FIGURES_STEERED
from auvpath.plots.three_d import _waypoints, figures3d, plot_mission3d
from auvpath.plots.two_d import ESTIMATE_FIGURES, FIGURES, _has_estimates

if TYPE_CHECKING:
    from auvpath.results import Result


def save_figures(result: Result, out_dir: str | os.PathLike[str], *, dpi: int = 120, **savefig: Any) -> list[Path]:
    """Write one PNG per quantity into ``out_dir`` (created if needed); returns
    the paths written. Each figure is closed after saving.

    2-D runs: trajectory, errors, heading, velocities, controls, and p_hat,
    q_hat, d_hat when the run has them (robust controller). 3-D runs
    (:func:`~auvpath.plots.three_d.figures3d`): trajectory3d, projections, errors3d, velocities,
    controls, and adaptive (fuzzy, FSMC) or los (LOS controller). 6-DOF runs (:data:`FIGURES_6DOF`): track, velocities,
    attitude, actuators, and for a steered run (:data:`FIGURES_STEERED`) steering; mission
    (:func:`~auvpath.plots.three_d.plot_mission3d`) on a waypoint path."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    if result.dimension == 6:
        figures = dict(FIGURES_STEERED if "sat_rpm" in result.arrays else FIGURES_6DOF)
        if "ye" in result.arrays and _waypoints(result) is not None:  # a 3-D controller on a waypoint path
            figures["mission"] = plot_mission3d
    elif result.dimension == 3:
        figures = figures3d(result)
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
