"""Plots of a :class:`~auvpath.Result` and of a comparison (matplotlib, imported by this package only).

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

Modules: :mod:`~auvpath.plots.two_d`, :mod:`~auvpath.plots.three_d`,
:mod:`~auvpath.plots.six_dof`, :mod:`~auvpath.plots.compare` (several runs overlaid), :mod:`~auvpath.plots.save`
(PNG files); they import nothing from :mod:`auvpath` above :mod:`auvpath.scenario`.
matplotlib is imported when a figure function is first looked up (PEP 562),
so :mod:`auvpath.plots.names` is importable without it.
"""

from __future__ import annotations

import importlib
from typing import Any

#: Public name -> the module that defines it.
_WHERE = {
    "ESTIMATE_FIGURES": "two_d",
    "FIGURES": "two_d",
    "FIGURES_3D": "three_d",
    "FIGURES_6DOF": "six_dof",
    "figures3d": "three_d",
    "FIGURES_STEERED": "six_dof",
    "QUANTITIES": "names",
    "QUANTITIES_3D": "names",
    "THIN": "_common",
    "plot_actuators6": "six_dof",
    "plot_adaptive": "three_d",
    "plot_all": "two_d",
    "plot_all3d": "three_d",
    "plot_all6": "six_dof",
    "plot_attitude6": "six_dof",
    "plot_comparison": "compare",
    "plot_controls": "two_d",
    "plot_controls3d": "three_d",
    "plot_d_hat": "two_d",
    "plot_errors": "two_d",
    "plot_errors3d": "three_d",
    "plot_heading": "two_d",
    "plot_los3d": "three_d",
    "plot_mission3d": "three_d",
    "plot_p_hat": "two_d",
    "plot_projections": "three_d",
    "plot_q_hat": "two_d",
    "plot_steering6": "six_dof",
    "plot_trajectory": "two_d",
    "plot_track6": "six_dof",
    "plot_trajectory3d": "three_d",
    "plot_velocities": "two_d",
    "plot_velocities3d": "three_d",
    "plot_velocities6": "six_dof",
    "save_figures": "save",
}


def __getattr__(name: str) -> Any:
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'auvpath.plots' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"auvpath.plots.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_WHERE})


__all__ = [
    "ESTIMATE_FIGURES",
    "FIGURES",
    "FIGURES_3D",
    "FIGURES_6DOF",
    "FIGURES_STEERED",
    "QUANTITIES",
    "QUANTITIES_3D",
    "THIN",
    "figures3d",
    "plot_actuators6",
    "plot_adaptive",
    "plot_all",
    "plot_all3d",
    "plot_all6",
    "plot_attitude6",
    "plot_comparison",
    "plot_controls",
    "plot_controls3d",
    "plot_d_hat",
    "plot_errors",
    "plot_errors3d",
    "plot_heading",
    "plot_los3d",
    "plot_mission3d",
    "plot_p_hat",
    "plot_projections",
    "plot_q_hat",
    "plot_steering6",
    "plot_track6",
    "plot_trajectory",
    "plot_trajectory3d",
    "plot_velocities",
    "plot_velocities3d",
    "plot_velocities6",
    "save_figures",
]
