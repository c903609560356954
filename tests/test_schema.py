"""The declarative scenario schema: defaults from the core, all problems in one
error, the JSON Schema (shipped, fresh, valid for every bundled scenario)."""

from __future__ import annotations

import json
import tomllib
from importlib import resources

import auvpath
import jsonschema
import pytest
from auvpath import ConfigError, Scenario, _core, load_scenario
from auvpath.cli import main
from auvpath.scenario import schema
from auvpath.scenario.jsonschema import scenario_schema_text

BUNDLED = sorted(auvpath.bundled_scenarios())
LINE = {"kind": "line", "start": [0.0, 0.0], "heading": 0.0}


def _bundled(name: str) -> dict:
    with auvpath.scenario_path(name).open("rb") as f:
        return tomllib.load(f)


# ------------------------------------------------------------ defaults are the core's


def test_defaults_are_the_cores_presets():
    presets = _core.presets()
    d = Scenario({"path": LINE}).to_dict()
    assert {k: d["controller"][k] for k in presets["controller"]["ls07"]} == presets["controller"]["ls07"]
    assert {k: d["vehicle"][k] for k in presets["vehicle"]["infante"]} == presets["vehicle"]["infante"]
    robust = Scenario({"path": LINE, "controller": {"kind": "robust"}})["controller"]
    assert {k: robust[k] for k in presets["controller"]["robust"]} == presets["controller"]["robust"]
    rich = Scenario({"path": LINE, "vehicle": {"model": "infante_rich"}})["vehicle"]
    assert {k: rich[k] for k in presets["vehicle"]["infante_rich"]} == presets["vehicle"]["infante_rich"]
    line3 = {"kind": "line3d", "start": [0, 0, 0], "direction": [1, 0, 0]}
    for kind in ("fuzzy", "fsmc"):
        for config, preset in presets["controller"][kind].items():
            sc = Scenario(
                {"vehicle": {"model": "do_pan"}, "path": line3, "controller": {"kind": kind, "config": config}}
            )
            ctrl = sc["controller"]
            assert {k: ctrl[k] for k in preset} == preset, (kind, config)
            # velocity: the core's default (VelocityRef::Water), the binding's keyword default
            assert set(ctrl) == {"kind", "config", "model", "model_error", "velocity", *preset}
            assert ctrl["velocity"] == "water"


def test_the_robust_bounds_default_is_the_binding_signature_default():
    """The binding's RobustController and the schema take q bounds from one constant."""
    sc = Scenario({"path": LINE, "controller": {"kind": "robust"}})
    built = sc.build()
    bare = _core.RobustController(built.model, built.path)
    a = _core.simulate_2d(built.plant, built.controller, built.initial, 0.01, 5.0)
    b = _core.simulate_2d(built.plant, bare, built.initial, 0.01, 5.0)
    assert (a["q_hat"] == b["q_hat"]).all() and (a["p_hat"] == b["p_hat"]).all()


# ------------------------------------------------------------ every problem in one error


def test_every_schema_problem_is_listed_with_its_key():
    config = {
        "path": {"kind": "line", "start": [0, True], "heading": 0, "radius": 1.0},
        "controller": {"kind": "robust", "k1": "x", "lambda_p": [1, 2]},
        "initial": {"z": 1.0},
        "simulation": {"dt": -1.0},
    }
    with pytest.raises(ConfigError) as info:
        Scenario(config)
    err = info.value
    keys = [e.key for e in err.errors]
    assert keys == [
        "path.start[1]",
        "path.radius",
        "controller.k1",
        "controller.lambda_p",
        "initial.z",
        "simulation.dt",
    ]
    assert err.key == "path.start[1]" and err.message.startswith("path.start[1] = true")
    for e in err.errors:
        assert e.key in e.message and e.message in err.message
    assert "and 5 more problems" in err.message


def test_every_core_range_problem_is_listed_one_per_constructor():
    config = {
        "vehicle": {"Iz": -1.0},
        "path": {"kind": "circle", "center": [0, 0], "radius": -3.0},
        "controller": {"model": {"m": 2000.0}, "k1": -1.0},
    }
    with pytest.raises(ConfigError) as info:
        Scenario(config)
    keys = [e.key for e in info.value.errors]
    # the controller model inherits Iz from the plant: its own constructor rejects it as well
    assert keys == ["vehicle.Iz", "controller.model.Iz", "path.radius"]
    fixed = {**config, "vehicle": {}, "path": {"kind": "circle", "center": [0, 0], "radius": 3.0}}
    with pytest.raises(ConfigError) as info:
        Scenario(fixed)
    assert [e.key for e in info.value.errors] == ["controller.k1"]
    assert "(0, inf)" in info.value.message


def test_a_single_problem_is_its_own_error():
    with pytest.raises(ConfigError) as info:
        Scenario({"path": LINE, "controller": {"k2": 0.0}})
    assert info.value.errors == [info.value] and "\n" not in info.value.message


# ------------------------------------------------------------ the JSON Schema


def test_shipped_schema_is_fresh():
    shipped = resources.files("auvpath").joinpath("scenario.schema.json").read_text(encoding="utf-8")
    assert shipped == scenario_schema_text(), (
        "python/auvpath/scenario.schema.json is stale: regenerate it with "
        "`auvpath schema --out python/auvpath/scenario.schema.json`"
    )


def test_schema_is_a_valid_json_schema():
    jsonschema.Draft202012Validator.check_schema(auvpath.scenario_schema())


@pytest.mark.parametrize("name", BUNDLED)
def test_every_bundled_scenario_and_its_normalised_form_match_the_json_schema(name):
    validator = jsonschema.Draft202012Validator(auvpath.scenario_schema())
    assert not [e.message for e in validator.iter_errors(_bundled(name))]
    assert not [e.message for e in validator.iter_errors(load_scenario(name).to_dict())]


@pytest.mark.parametrize(
    "bad",
    [
        {"path": {**LINE, "radius": 1.0}},  # unknown key
        {"path": {"kind": "spiral"}},  # unknown kind
        {"path": LINE, "controller": {"kind": "robust", "variant": "fast"}},  # unknown choice
        {"path": LINE, "controller": {"k1": "1"}},  # wrong type
        {"path": LINE, "disturbance": {"kind": "z21"}},  # a 3-D section in 2-D
        {"vehicle": {"model": "do_pan"}, "path": LINE},  # a 2-D path in 3-D
        {"path": LINE, "simulation": {"substeps": 0}},  # the format's own range
    ],
)
def test_the_json_schema_rejects_what_the_loader_rejects(bad):
    validator = jsonschema.Draft202012Validator(auvpath.scenario_schema())
    assert list(validator.iter_errors(bad))
    with pytest.raises(ConfigError):
        Scenario(bad)


def test_json_schema_defaults_are_the_cores():
    defs = auvpath.scenario_schema()["$defs"]
    presets = _core.presets()
    assert defs["DynamicController"]["properties"]["psi_a"]["default"] == presets["controller"]["ls07"]["psi_a"]
    assert (
        defs["FuzzyPracticalController"]["properties"]["gamma"]["default"]
        == (presets["controller"]["fuzzy"]["practical"]["gamma"])
    )
    assert defs["DoPanVehicle"]["properties"]["GM_L"]["default"] == presets["vehicle"]["do_pan"]["GM_L"]


def test_cli_schema_writes_the_shipped_text(tmp_path, capsys):
    out = tmp_path / "s.json"
    assert main(["schema", "--out", str(out)]) == 0
    assert out.read_text(encoding="utf-8") == scenario_schema_text()
    assert main(["schema"]) == 0
    assert json.loads(capsys.readouterr().out.split("wrote", 1)[-1].split("\n", 1)[-1]) == auvpath.scenario_schema()


def test_a_schema_directive_is_a_comment(write_toml):
    """The ``#:schema`` line taplo-based editors read is a TOML comment."""
    text = '#:schema ./scenario.schema.json\n[path]\nkind = "line"\nstart = [0, 0]\nheading = 0.0\n'
    assert load_scenario(write_toml(text)).name == "scenario"


def test_union_tags_are_internal():
    """Every tagged section model is reachable from the schema's unions."""
    assert set(schema.TAGGED) >= {f"=path:{k}" for k in (*schema.PATHS_2D, *schema.PATHS_3D)}
    assert {f"=controller:{k}" for k in schema.CONTROLLERS_3D} <= set(schema.TAGGED)
