"""Generate the documentation pages that come from the code, so they cannot drift:

- ``docs/scenario-format.md``: every section and key of the scenario format,
  with its type, default and meaning, from the JSON Schema
  (:func:`auvpath.scenario_schema`, itself generated from the pydantic models);
- ``docs/gallery.md`` and ``docs/gallery/<scenario>/*.png``: the figures of
  every bundled scenario, simulated from the scenario files themselves;
- ``docs/study-figures/*.png``: the figures of ``docs/studies.md``, the
  bundled studies run at their small ``docs_n``.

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
    (
        "The scenario",
        [
            ("2-D scenario", "Scenario2D"),
            ("3-D scenario", "Scenario3D"),
            ("6-DOF open-loop scenario", "Scenario6DOF"),
            ("6-DOF steered scenario (a 2-D controller on the REMUS 100)", "ScenarioSteered"),
            ("6-DOF steered scenario (a 3-D controller on the REMUS 100)", "ScenarioSteered3"),
        ],
    ),
    (
        "[vehicle]",
        [
            ('model = "infante"', "InfanteVehicle"),
            ('model = "infante_rich"', "InfanteRichVehicle"),
            ('model = "do_pan" (3-D)', "DoPanVehicle"),
            ('model = "remus100" (6-DOF)', "Remus100Vehicle"),
            ('model = "custom" (6-DOF, your own vehicle)', "CustomVehicle"),
            ("[vehicle.lift_drag] (custom)", "LiftDragCoefficients"),
            ("[vehicle.cross_flow] (custom)", "CrossFlowCoefficients"),
            ("[vehicle.propeller] (custom)", "PropellerCoefficients"),
            ("[vehicle.fins] (custom)", "FinCoefficients"),
            ('model = "remus100" (6-DOF, steered)', "SteeredRemus100Vehicle"),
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
            ('kind = "polyline3d" (3-D)', "Polyline3Path"),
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
    ("[controller] (6-DOF)", [('kind = "open_loop"', "OpenLoopController")]),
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
    ("[autopilot] (6-DOF, steered)", [("", "Autopilot")]),
    ("[initial]", [("2-D", "Initial2"), ("3-D", "Initial3"), ("6-DOF", "Initial6"), ("6-DOF, steered", "InitialSteered"), ("6-DOF, steered in 3-D", "InitialSteered3")]),
    ("[simulation]", [("", "Simulation")]),
    ("[sensors]", [("2-D", "Sensors2"), ("3-D", "Sensors3")]),
    ("[faults]", [("2-D", "Faults"), ("3-D", "Faults3")]),
    ("[actuators] (6-DOF)", [("", "Actuators6")]),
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
                kind, _, config = key.partition("/")
                label = f'kind = "{kind}", config = "{config}"' if config else f'kind = "{kind}"'
                items.append((label, model.__name__))
            items += [("[controller.model]", "DoPanModel"), ("[controller.model_error]", "DoPanModelError")]
    out = [
        "# Scenario format",
        "",
        "<!-- generated by tools/gen_docs.py from auvpath.scenario_schema(); do not edit -->",
        "",
        "A scenario is a TOML file (or the same structure as a dict). All quantities are SI, angles",
        'in radians. `vehicle.model = "do_pan"` makes it 3-D, `"remus100"` or `"custom"` a 6-DOF run (open loop, or for `"remus100"` steered by a 2-D controller); the sections do not mix.',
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


def studies(dpi: int) -> None:
    """The figures of docs/studies.md: each bundled study at its ``docs_n``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from auvpath import sweep

    target = DOCS / "study-figures"
    shutil.rmtree(target, ignore_errors=True)
    target.mkdir(parents=True)

    def docs_run(name: str) -> sweep.SweepResult:
        study = sweep.load_study(name)
        n = study.docs_n or study.n
        design = sweep.sample(study.space, n, method=study.method, seed=study.seed, scenario=study.scenario)
        print(f"studies: {name} ({len(design)} runs)", file=sys.stderr)
        return sweep.run(study.scenario, design, metrics=study.metrics, seed=study.seed, progress=False)

    ls07 = docs_run("ls07_settling_map")
    fig = ls07.plot("settling_time", by=["initial.x", "initial.y"])
    fig.savefig(target / "ls07_settling_map.png", dpi=dpi)
    plt.close(fig)

    fig, axes = plt.subplots(1, 2, figsize=(9, 3.5))
    for name in ("lj08_mc_dynamic", "lj08_mc_robust"):
        res = docs_run(name)
        ok = res.table[res.table["status"] == "ok"]
        rate = 1 - len(ok) / len(res.table)
        for ax, metric in zip(axes, ("rms_y1_last_half", "rms_u_error_last_half"), strict=True):
            v = np.sort(ok[metric].to_numpy(dtype=float))
            ax.step(
                v,
                np.arange(1, len(v) + 1) / len(v),
                where="post",
                label=f"{name.rsplit('_', 1)[-1]} ({rate:.0%} failed)",
            )
            ax.set_xscale("log")
            ax.set_xlabel(metric)
            ax.set_ylabel("ECDF")
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(target / "lj08_mc.png", dpi=dpi)
    plt.close(fig)

    cur = docs_run("z21_current_sweep")
    v = np.array([list(x) for x in cur.table["disturbance.velocity"]])
    # The spec lists the vectors to 6 decimals, so |V| is 0.2 only to about
    # 1e-6 (0.141421 sqrt 2 = 0.199999): the grid's speeds to the mm/s and
    # directions to 0.1 deg, else one speed splits into two half-empty rows.
    speed = np.round(np.hypot(v[:, 0], v[:, 1]), 3)
    direction = np.round(np.degrees(np.arctan2(v[:, 1], v[:, 0])) % 360.0, 1)
    frame = cur.table.assign(speed=speed, direction=direction)
    grid = frame.pivot_table(index="speed", columns="direction", values="rms_cross_track_last_40", dropna=False)
    if grid.shape != (3, 8) or grid.isna().to_numpy().any():
        raise SystemExit(f"z21_current_sweep: the speed x direction grid is {grid.shape} with gaps, not 3 x 8 full")
    fig, ax = plt.subplots(figsize=(6, 3.2))
    mesh = ax.pcolormesh(grid.columns.to_numpy(float), grid.index.to_numpy(float), grid.to_numpy(), shading="nearest")
    fig.colorbar(mesh, ax=ax, label="rms cross-track, last 40 s (m)")
    ax.set_xlabel("current direction (deg, NED)")
    ax.set_ylabel("current speed (m/s)")
    fig.tight_layout()
    fig.savefig(target / "z21_current_sweep.png", dpi=dpi)
    plt.close(fig)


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
    studies(args.dpi)
    return 0


if __name__ == "__main__":
    sys.exit(main())
