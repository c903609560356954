"""auvpath: nonlinear path-following control of autonomous underwater vehicles.

2-D: the Infante AUV (LS07 kinematic and backstepping, LJ08 robust
controllers). 3-D: the 5-DOF Do & Pan AUV with saturation and disturbances
(Z21 adaptive fuzzy controller, fuzzy sliding-mode baseline); a scenario is
3-D when ``vehicle.model = "do_pan"``.

The mathematics (vehicle models, paths, guidance, controllers, the fixed-rate
simulator) lives in the compiled core :mod:`auvpath._core` (Rust); this package
adds scenarios, results, plots and a command line.

Example
-------
>>> import auvpath
>>> result = auvpath.simulate("ls07_fig3_6", **{"simulation.duration": 5.0})
>>> result.ok, len(result)
(True, 501)
>>> sorted(auvpath.bundled_scenarios())[:2]
['circle_centre', 'lawnmower']

Several runs side by side (metrics table, overlaid plots):

>>> cmp = auvpath.compare(["lj08_fig7_14_misestimated", "lj08_fig7_14_robust"], **{"simulation.duration": 5.0})
>>> [row["controller"] for row in cmp.table()]
['dynamic', 'robust']

``import auvpath`` does not import matplotlib; a figure (:mod:`auvpath.plots`,
:meth:`Result.plot`) does.
"""

from __future__ import annotations

from importlib import metadata as _metadata

# the modules of the old flat layout stay attributes of the package (auvpath.comparison.COLUMNS, ...)
from auvpath import comparison, result  # noqa: F401
from auvpath._core import (
    Circle,
    Disturbance,
    DoPan,
    DoPanPlant,
    DynamicController,
    FsmcController,
    FuzzyController,
    Helix,
    Infante,
    InfanteRich,
    KinematicController,
    Line,
    Line3,
    Polyline3,
    Polynomial,
    RobustController,
    SupervisedController,
    Waypoints,
    Waypoints3,
)
from auvpath.errors import AuvPathError, AuvPathWarning, ConfigError, SimulationError
from auvpath.results import Result
from auvpath.scenario import (
    DEFAULT_SCENARIO,
    PARAMETER_GROUPS,
    Scenario,
    bundled_scenarios,
    load_scenario,
    scenario_path,
    scenario_schema,
)
from auvpath.sim import simulate
from auvpath.study import Comparison, compare

try:
    __version__ = _metadata.version("auvpath")
except _metadata.PackageNotFoundError:  # running from a source tree
    __version__ = "0+unknown"

__all__ = [
    "DEFAULT_SCENARIO",
    "PARAMETER_GROUPS",
    "AuvPathError",
    "AuvPathWarning",
    "Circle",
    "Comparison",
    "ConfigError",
    "Disturbance",
    "DoPan",
    "DoPanPlant",
    "DynamicController",
    "FsmcController",
    "FuzzyController",
    "Helix",
    "Infante",
    "InfanteRich",
    "KinematicController",
    "Line",
    "Line3",
    "Polyline3",
    "Polynomial",
    "Result",
    "RobustController",
    "Scenario",
    "SimulationError",
    "SupervisedController",
    "Waypoints",
    "Waypoints3",
    "__version__",
    "bundled_scenarios",
    "compare",
    "load_scenario",
    "scenario_path",
    "scenario_schema",
    "simulate",
]
