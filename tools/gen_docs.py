"""Generate the documentation pages that come from the code, so they cannot drift:

- ``docs/scenario-format.md``: every section and key of the scenario format,
  with its type, default and meaning, from the JSON Schema
  (:func:`auvpath.scenario_schema`, itself generated from the pydantic models);
- ``docs/gallery.md`` and ``docs/gallery/<scenario>/*.png``: the figures of
  every bundled scenario, simulated from the scenario files themselves.

Run: ``python tools/gen_docs.py [--no-gallery]`` (``tools/build-docs`` runs it,
then ``mkdocs build --strict``). The generated files are not committed.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"

#: (heading, [(title, $defs name)]) of the scenario-format page, in reading order.
LAYOUT: list[tuple[str, list[tuple[str, str]]]] = [
    ("The scenario", [("2-D scenario", "Scenario2D"), ("3-D scenario", "Scenario3D")]),
    (
        "[vehicle]",
        [
            ('model = "infante"', "InfanteVehicle"),
            ('model = "infante_rich"', "InfanteRichVehicle"),
            ('model = "do_pan" (3-D)', "DoPanVehicle"),
        ],
    ),
    (
        "[path]",
        [
            ('kind = "line"', "LinePath"),
            ('kind = "circle"', "CirclePath"),
            ('kind = "polynomial"', "PolynomialPath"),
            ('kind = "waypoints"', "WaypointsPath"),
            ('kind = "line3d" (3-D)', "Line3Path"),
            ('kind = "helix" (3-D)', "HelixPath"),
            ('kind = "waypoints3d" (3-D)', "Waypoints3Path"),
        ],
    ),
    (
        "[controller] (2-D)",
        [
            ('kind = "dynamic" (default)', "DynamicController"),
            ('kind = "kinematic"', "KinematicController"),
            ('kind = "robust"', "RobustController"),
            ('kind = "los"', "LosController"),
            ("[controller.model]", "InfanteModel"),
            ("[controller.model_error]", "InfanteModelError"),
        ],
    ),
    ("[controller] (3-D)", []),  # filled from the schema: every kind and config
    (
        "[disturbance] (2-D)",
        [
            ('kind = "none" (default)', "NoDisturbance"),
            ('kind = "current"', "Current2Disturbance"),
            ('kind = "current_series"', "CurrentSeries2Disturbance"),
        ],
    ),
    (
        "[disturbance] (3-D)",
        [
            ('kind = "none" (default)', "NoDisturbance"),
            ('kind = "z21"', "Z21Disturbance"),
            ('kind = "current"', "CurrentDisturbance"),
            ('kind = "series"', "SeriesDisturbance"),
            ('kind = "current_series"', "CurrentSeriesDisturbance"),
        ],
    ),
    ("[initial]", [("2-D", "Initial2"), ("3-D", "Initial3")]),
    ("[simulation]", [("", "Simulation")]),
]


def _type(prop: dict[str, Any], defs: dict[str, Any]) -> str:
    if "$ref" in prop:
        return f"table ({prop['$ref'].rsplit('/', 1)[-1]})"
    if "const" in prop:
        return f"`{json.dumps(prop['const'])}`"
    if "enum" in prop:
        return " \\| ".join(f"`{json.dumps(v)}`" for v in prop["enum"])
    if "anyOf" in prop:
        parts = [_type(p, defs) for p in prop["anyOf"] if p.get("type") != "null"]
        return " or ".join(parts)
    if "oneOf" in prop:
        return "table (by kind)"
    kind = prop.get("type", "any")
    if kind == "array":
        item = _type(prop.get("items", {}), defs)
        n = prop.get("minItems")
        size = f"{n}" if n is not None and n == prop.get("maxItems") else ""
        return f"[{size}{' × ' if size else ''}{item}]"
    bounds = []
    if "exclusiveMinimum" in prop:
        bounds.append(f"> {prop['exclusiveMinimum']:g}")
    if "minimum" in prop:
        bounds.append(f"≥ {prop['minimum']:g}")
    return kind + (f" ({', '.join(bounds)})" if bounds else "")


def _default(prop: dict[str, Any]) -> str:
    if "default" not in prop:
        return "its own defaults" if "$ref" in prop or "oneOf" in prop else "—"
    value = prop["default"]
    if value is None:
        return "—"
    text = json.dumps(value)
    return f"`{text}`" if len(text) < 60 else f"`{text[:57]}…`"


def _table(model: dict[str, Any], defs: dict[str, Any]) -> list[str]:
    lines = ["| key | type | default | meaning |", "|---|---|---|---|"]
    required = set(model.get("required", []))
    for key, prop in model.get("properties", {}).items():
        default = "required" if key in required else _default(prop)
        meaning = prop.get("description", "").replace("|", "\\|")
        lines.append(f"| `{key}` | {_type(prop, defs)} | {default} | {meaning} |")
    return lines


def scenario_format() -> str:
    import auvpath
    from auvpath.scenario import schema as pyschema

    js = auvpath.scenario_schema()
    defs = js["$defs"]
    layout = [(h, list(items)) for h, items in LAYOUT]
    for heading, items in layout:
        if heading == "[controller] (3-D)":
            for key, model in pyschema.CONTROLLERS_3D.items():
                kind, config = key.split("/")
                items.append((f'kind = "{kind}", config = "{config}"', model.__name__))
            items += [("[controller.model]", "DoPanModel"), ("[controller.model_error]", "DoPanModelError")]
    out = [
        "# Scenario format",
        "",
        "<!-- generated by tools/gen_docs.py from auvpath.scenario_schema(); do not edit -->",
        "",
        "A scenario is a TOML file (or the same structure as a dict). All quantities are SI, angles",
        'in radians. `vehicle.model = "do_pan"` makes it 3-D; the 2-D and 3-D sections do not mix.',
        "Defaults are the core's presets (`auvpath._core.presets()`); ranges of the physics are checked",
        "by the core's constructors when the scenario is loaded, and every problem is reported with its",
        "dotted key (`auvpath.ConfigError`). The JSON Schema this page is generated from ships as",
        "`auvpath/scenario.schema.json` (`auvpath schema --out FILE`); a taplo-based TOML editor",
        "validates and completes a file that starts with `#:schema ./scenario.schema.json`.",
        "",
    ]
    seen = set()
    for heading, items in layout:
        out += [f"## {heading}", ""]
        for title, name in items:
            seen.add(name)
            model = defs[name]
            if title:
                out += [f"### {title}", ""]
            if model.get("description"):
                out += [" ".join(model["description"].split()), ""]
            out += [*_table(model, defs), ""]
    missing = sorted(set(defs) - seen)
    if missing:
        raise SystemExit(f"gen_docs: schema models not on the page: {', '.join(missing)} (add them to LAYOUT)")
    return "\n".join(out)


def gallery(dpi: int) -> str:
    import matplotlib

    matplotlib.use("Agg")
    import auvpath
    from auvpath.plots import save_figures

    target = DOCS / "gallery"
    shutil.rmtree(target, ignore_errors=True)
    out = [
        "# Gallery",
        "",
        "<!-- generated by tools/gen_docs.py: every bundled scenario, simulated from its file; do not edit -->",
        "",
        "The figures of every bundled scenario, made by `tools/gen_docs.py` with `auvpath.simulate` and",
        "`auvpath.plots.save_figures` (the same as `auvpath run NAME`).",
        "",
    ]
    for name, description in auvpath.bundled_scenarios().items():
        result = auvpath.simulate(name)
        paths = save_figures(result, target / name, dpi=dpi)
        metrics = result.metrics()
        settling = metrics.get("settling_time")
        out += [f"## {name}", "", " ".join(description.split()), ""]
        out += [f"status `{result.status}`" + (f", settling time {settling:.2f} s" if settling else ""), ""]
        out += [f'![{name} {p.stem}](gallery/{name}/{p.name}){{ width="45%" }}' for p in paths]
        out += [""]
        print(f"gallery: {name} ({len(paths)} figures)", file=sys.stderr)
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-gallery", action="store_true", help="skip the gallery (a placeholder page)")
    parser.add_argument("--dpi", type=int, default=60)
    args = parser.parse_args(argv)
    (DOCS / "scenario-format.md").write_text(scenario_format() + "\n", encoding="utf-8")
    if args.no_gallery:
        text = "# Gallery\n\nBuilt with `python tools/gen_docs.py` (skipped here).\n"
    else:
        text = gallery(args.dpi) + "\n"
    (DOCS / "gallery.md").write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
