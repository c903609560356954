"""Scenarios: the format (a pydantic schema), loading and validation, and
the core objects of a run.

Modules, each importing only the ones before it: :mod:`~auvpath.scenario.fields`
(the value types), :mod:`~auvpath.scenario.schema` (one model per section,
defaults from the core), :mod:`~auvpath.scenario.issues` (validation errors
as one :class:`~auvpath.errors.ConfigError`), :mod:`~auvpath.scenario.build`
(the :mod:`auvpath._core` objects), :mod:`~auvpath.scenario.load` (TOML,
bundled scenarios, overrides, :class:`Scenario`), :mod:`~auvpath.scenario.jsonschema`
(the JSON Schema).
"""

from __future__ import annotations

from auvpath.scenario.build import PARAMETER_GROUPS, Built
from auvpath.scenario.jsonschema import scenario_schema
from auvpath.scenario.load import DEFAULT_SCENARIO, Scenario, bundled_scenarios, load_scenario, scenario_path

__all__ = [
    "DEFAULT_SCENARIO",
    "PARAMETER_GROUPS",
    "Built",
    "Scenario",
    "bundled_scenarios",
    "load_scenario",
    "scenario_path",
    "scenario_schema",
]
