"""The JSON Schema of the scenario format, generated from the pydantic models.

The package ships it as ``auvpath/scenario.schema.json`` (a test fails when
the shipped file is stale; ``auvpath schema --out FILE`` writes it). An
editor with a TOML language server based on taplo (VS Code's "Even Better
TOML", Helix, Zed, …) validates and completes a scenario that starts with::

    #:schema https://.../scenario.schema.json      (or a local path)
"""

from __future__ import annotations

import json
from typing import Any

from pydantic import TypeAdapter
from pydantic.json_schema import GenerateJsonSchema

from auvpath.scenario import schema

__all__ = ["SCHEMA_ID", "scenario_schema", "scenario_schema_text"]

#: The ``$id`` of the schema (its file name in the package).
SCHEMA_ID = "scenario.schema.json"


class _Generator(GenerateJsonSchema):
    def generate(self, schema_: Any, mode: Any = "validation") -> Any:
        out = super().generate(schema_, mode=mode)
        return {
            "$schema": self.schema_dialect,
            "$id": SCHEMA_ID,
            "title": "auvpath scenario",
            "description": (
                "A path-following scenario of auvpath: 2-D (vehicle.model = 'infante' | 'infante_rich'; "
                "LS07, LJ08) or 3-D (vehicle.model = 'do_pan'; Z21). SI units, angles in radians. "
                "Ranges of the physics are checked by the core when the scenario is loaded."
            ),
            **out,
        }


def scenario_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of the scenario format: every section,
    key, type and default (the core's presets), 2-D and 3-D."""
    return TypeAdapter(schema.Scenario).json_schema(schema_generator=_Generator)


def scenario_schema_text() -> str:
    """:func:`scenario_schema` as the text of the shipped file."""
    return json.dumps(scenario_schema(), indent=2, sort_keys=False, ensure_ascii=False) + "\n"
