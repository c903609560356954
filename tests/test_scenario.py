"""Scenario loading and validation: every rejection is a ConfigError with a
section-qualified key and a message naming the key and what is allowed."""

from __future__ import annotations

import itertools
import math
import tomllib
from pathlib import Path

import auvpath
import helpers
import numpy as np
import pytest
from auvpath import ConfigError, Scenario, load_scenario

BUNDLED = sorted(auvpath.bundled_scenarios())
BUNDLED_2D = [
    n for n in BUNDLED if not n.startswith(("z21_", "remus100_"))
]  # 3-D: test_z21.py, 6-DOF: test_vehicles.py
LINE = {"kind": "line", "start": [0.0, 0.0], "heading": 0.0}
TABLE_I = {"x": [0.0, 0.866, -0.02, 1e-5, 1.5e-6], "y": [0.0, 0.5, -5e-4, 1e-5, 1e-7]}


def minimal(**sections):
    """A minimal valid scenario dict (a line path) with sections replaced."""
    config = {"path": dict(LINE)}
    config.update(sections)
    return config


def rejects(config, key, *fragments):
    """Assert that ``config`` is rejected naming ``key`` and every fragment."""
    err = helpers.rejects(config, key, *fragments)
    assert isinstance(err, ValueError)  # ConfigError is also a ValueError
    return err


# ----------------------------------------------------------------- bundled


def test_bundled_set():
    assert set(BUNDLED) >= {
        "ls07_fig3_6",
        "ls07_kinematic",
        "lj08_fig3_6_a",
        "lj08_fig3_6_b",
        "circle_centre",
        "lawnmower",
    }
    assert auvpath.DEFAULT_SCENARIO == "ls07_fig3_6"


@pytest.mark.parametrize("name", BUNDLED)
def test_every_bundled_scenario_loads(name):
    sc = load_scenario(name)
    assert sc.name == name
    assert sc.description == auvpath.bundled_scenarios()[name]
    assert len(sc.description) > 40
    assert sc.source == f"bundled:{name}"
    # a bundled file loaded by path or as its parsed dict is the same scenario
    path = auvpath.scenario_path(name)
    assert path.name == f"{name}.toml"
    assert load_scenario(path) == sc
    with path.open("rb") as f:
        assert Scenario(tomllib.load(f)) == sc


def test_ls07_fig3_6_contents():
    d = load_scenario("ls07_fig3_6").to_dict()
    assert d["path"] == {"kind": "polynomial", **TABLE_I}
    assert d["controller"]["kind"] == "dynamic"
    assert {k: d["controller"][k] for k in ("u_d", "k1", "k2", "k3", "k4", "k5", "k_delta")} == dict.fromkeys(
        ("u_d", "k1", "k2", "k3", "k4", "k5", "k_delta"), 1.0
    )
    assert d["controller"]["psi_a"] == pytest.approx(math.pi / 4, abs=1e-15)
    assert d["initial"] == {"x": -20.0, "y": 30.0, "psi": 0.0, "u": 0.5, "v": 0.0, "r": 0.0, "mu": 0.0}
    assert d["simulation"] == {"dt": 0.01, "duration": 150.0, "substeps": 1, "seed": 0}


def test_lj08_and_circle_contents():
    a, b = load_scenario("lj08_fig3_6_a"), load_scenario("lj08_fig3_6_b")
    assert a["controller.u_d"] == b["controller.u_d"] == 2.0
    assert a["path"] == b["path"] == {"kind": "polynomial", **TABLE_I}
    assert (b["initial.x"], b["initial.y"], b["initial.psi"], b["initial.u"]) == (60.0, -40.0, math.pi, 1.0)
    c = load_scenario("circle_centre")
    assert c["path"] == {"kind": "circle", "center": [0.0, 0.0], "radius": 20.0, "clockwise": False}
    assert (c["initial.x"], c["initial.y"], c["initial.psi"], c["initial.u"]) == (0.0, 0.0, 0.0, 1.0)
    assert load_scenario("ls07_kinematic")["controller.kind"] == "kinematic"


def test_lawnmower_waypoints():
    sc = load_scenario("lawnmower")
    points = sc["path.points"]
    assert sc["path.kind"] == "waypoints"
    assert sc["controller.u_d"] == 1.5
    legs = {y: sorted(p[0] for p in points if p[1] == y) for y in (0.0, 30.0, 60.0, 90.0)}
    for xs in legs.values():
        assert xs[0] == 0.0 and xs[-1] == 150.0  # four 150 m legs, 30 m apart
        assert max(b - a for a, b in itertools.pairwise(xs)) <= 30.0
    path = sc.build().path
    assert len(path.knots) == len(points)
    assert path.knots[-1] > 700.0
    # the run is long enough to cover the survey at u_d
    assert sc["simulation.duration"] * sc["controller.u_d"] > path.knots[-1]


# ----------------------------------------------------------------- defaults


def test_defaults_filled():
    d = Scenario(minimal()).to_dict()
    assert d["name"] == "scenario" and d["description"] == ""
    assert d["vehicle"] == {"model": "infante", **auvpath.Infante.defaults()}
    assert d["path"] == LINE
    ctrl = d["controller"]
    assert ctrl["kind"] == "dynamic"
    assert all(ctrl[k] == 1.0 for k in ("u_d", "k1", "k2", "k3", "k4", "k5", "k_delta"))
    assert ctrl["psi_a"] == math.pi / 4
    assert ctrl["model"] == d["vehicle"]
    assert d["initial"] == {"x": 0.0, "y": 0.0, "psi": 0.0, "u": 1.0, "v": 0.0, "r": 0.0, "mu": 0.0}
    assert d["simulation"] == {"dt": 0.01, "duration": 100.0, "substeps": 1, "seed": 0}
    assert Scenario({"path": {"kind": "circle", "center": [1, 2], "radius": 3}})["path.clockwise"] is False


def test_initial_u_defaults_to_u_d():
    assert Scenario(minimal(controller={"u_d": 2.5}))["initial.u"] == 2.5
    assert Scenario(minimal(controller={"u_d": 2.5}, initial={"u": 0.3}))["initial.u"] == 0.3


def test_kinematic_defaults_have_only_its_gains():
    ctrl = Scenario(minimal(controller={"kind": "kinematic"}))["controller"]
    assert set(ctrl) == {"kind", "u_d", "k1", "k2", "k_delta", "psi_a", "velocity", "model", "model_error"}


def test_controller_model_overrides_apply_on_top_of_the_plant():
    sc = Scenario(minimal(vehicle={"m": 2500.0, "Y_v": -300.0}, controller={"model": {"Y_v": -200.0}}))
    assert sc["vehicle.m"] == 2500.0 and sc["vehicle.Y_v"] == -300.0
    assert sc["controller.model.m"] == 2500.0
    assert sc["controller.model.Y_v"] == -200.0
    assert sc["controller.model.N_r"] == auvpath.Infante.defaults()["N_r"]
    built = sc.build()
    assert built.plant.params["Y_v"] == -300.0


def test_integers_accepted_as_numbers_and_normalised():
    sc = Scenario({"path": {"kind": "line", "start": [0, 0], "heading": 0}, "controller": {"k1": 2}})
    assert sc["controller.k1"] == 2.0 and isinstance(sc["controller.k1"], float)
    assert sc["path.start"] == [0.0, 0.0]


# --------------------------------------------------- unknown sections/keys


def test_unknown_section():
    rejects(minimal(guidance={"k": 1.0}), "guidance", "unknown section", "vehicle, path, controller")


def test_unknown_top_level_key():
    rejects(minimal(author="me"), "author", "unknown")


@pytest.mark.parametrize(
    ("section", "key"),
    [
        ("vehicle", "mass"),
        ("controller", "gain"),
        ("initial", "z"),
        ("simulation", "method"),
    ],
)
def test_unknown_key(section, key):
    rejects(minimal(**{section: {key: 1.0}}), f"{section}.{key}", "unknown key", "allowed keys")


def test_unknown_path_key_for_kind():
    rejects({"path": {**LINE, "radius": 3.0}}, "path.radius", "unknown key", "line")


def test_unknown_controller_model_key():
    rejects(minimal(controller={"model": {"q3": 0.5}}), "controller.model.q3", "unknown key")


def test_unknown_kinds():
    rejects({"path": {"kind": "helix"}}, "path.kind", "'line'", "'waypoints'")
    rejects(minimal(controller={"kind": "fuzzy"}), "controller.kind", "'dynamic'", "'kinematic'")
    rejects(minimal(vehicle={"model": "remus"}), "vehicle.model", "'infante'")


def test_missing_path():
    rejects({}, "path", "required")
    rejects({"path": {"start": [0, 0]}}, "path.kind", "required")
    rejects({"path": {"kind": "circle", "center": [0, 0]}}, "path.radius", "missing", "circle")


def test_gains_unused_by_the_kinematic_controller():
    for gain in ("k3", "k4", "k5"):
        rejects(minimal(controller={"kind": "kinematic", gain: 1.0}), f"controller.{gain}", "not used", "kinematic")


# ---------------------------------------------------------------- types


@pytest.mark.parametrize(
    ("config", "key", "expected"),
    [
        (minimal(controller={"k1": True}), "controller.k1", "number"),  # bool is not a number
        (minimal(vehicle={"m": False}), "vehicle.m", "number"),
        (minimal(initial={"x": True}), "initial.x", "number"),
        (minimal(controller={"k2": "1.0"}), "controller.k2", "number"),
        (minimal(simulation={"substeps": 1.5}), "simulation.substeps", "integer"),
        (minimal(simulation={"substeps": True}), "simulation.substeps", "integer"),
        (minimal(simulation={"dt": [0.01]}), "simulation.dt", "number"),
        ({"path": {"kind": "circle", "center": [0, 0], "radius": 5, "clockwise": 1}}, "path.clockwise", "boolean"),
        ({"path": {**LINE, "start": 0.0}}, "path.start", "[x, y]"),
        ({"path": {**LINE, "heading": True}}, "path.heading", "number"),
        ({"path": {"kind": "waypoints", "points": [[0, 0], [1, True]]}}, "path.points[1][1]", "number"),
        ({"path": {"kind": "waypoints", "points": [[0, 0], 5]}}, "path.points[1]", "[x, y]"),
        ({"path": {"kind": "polynomial", "x": "01", "y": [0, 1]}}, "path.x", "list"),
        (minimal(name=3), "name", "string"),
        (minimal(controller={"kind": 1}), "controller.kind", "string"),
        (minimal(controller={"model": 3.0}), "controller.model", "table"),
        (minimal(initial=[0, 0]), "initial", "table"),
    ],
)
def test_wrong_type(config, key, expected):
    err = rejects(config, key, "wrong type", expected)
    assert "expected" in err.message


@pytest.mark.parametrize(
    ("config", "key", "expected"),
    [
        ({"path": {**LINE, "start": [0, 0, 0]}}, "path.start", "two numbers"),
        ({"path": {"kind": "waypoints", "points": [[0, 0], [1, 2, 3]]}}, "path.points[1]", "two numbers"),
        ({"path": {"kind": "polynomial", "x": [], "y": [0, 1]}}, "path.x", "non-empty"),
    ],
)
def test_wrong_length(config, key, expected):
    rejects(config, key, "entries" if "two" in expected else "empty", expected)


def test_bool_message_says_bool_is_not_a_number():
    err = rejects(minimal(controller={"k1": True}), "controller.k1")
    assert "controller.k1 = true" in err.message
    assert "boolean is not a number" in err.message


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_rejected(value):
    rejects(minimal(controller={"k1": value}), "controller.k1", "finite")
    rejects(minimal(initial={"psi": value}), "initial.psi", "finite")


# --------------------------------------------------------------- ranges


@pytest.mark.parametrize("psi_a", [2.0, 0.0, -0.1, math.pi / 2])
def test_psi_a_out_of_range(psi_a):
    rejects(minimal(controller={"psi_a": psi_a}), "controller.psi_a", "out of range", "(0, pi/2)")


@pytest.mark.parametrize("gain", ["u_d", "k1", "k2", "k3", "k4", "k5", "k_delta"])
@pytest.mark.parametrize("value", [0.0, -1.0])
def test_gains_must_be_positive(gain, value):
    rejects(minimal(controller={gain: value}), f"controller.{gain}", "out of range", "(0, inf)")


def test_kinematic_gains_must_be_positive():
    rejects(minimal(controller={"kind": "kinematic", "k2": -1.0}), "controller.k2", "(0, inf)")


@pytest.mark.parametrize("dt", [0.0, -0.01])
def test_dt_must_be_positive(dt):
    rejects(minimal(simulation={"dt": dt}), "simulation.dt", "out of range", "(0, inf)")


def test_duration_at_least_dt():
    rejects(minimal(simulation={"dt": 0.1, "duration": 0.05}), "simulation.duration", "out of range", "[dt, inf)")
    rejects(minimal(simulation={"duration": -1.0}), "simulation.duration", "out of range")


def test_substeps_at_least_one():
    rejects(minimal(simulation={"substeps": 0}), "simulation.substeps", "out of range", ">= 1")


def test_seed_is_a_non_negative_integer():
    rejects(minimal(simulation={"seed": -1}), "simulation.seed", "out of range", "[0, 2^64)")
    rejects(minimal(simulation={"seed": 2**64}), "simulation.seed", "out of range", "[0, 2^64)")
    rejects(minimal(simulation={"seed": 1.5}), "simulation.seed", "integer")
    rejects(minimal(simulation={"seed": True}), "simulation.seed", "integer")
    assert Scenario(minimal())["simulation.seed"] == 0
    big = 2**63 - 1  # the largest run seed of auvpath.sweep (63 bits)
    assert Scenario(minimal(simulation={"seed": big}))["simulation.seed"] == big


def test_the_seed_does_not_change_a_deterministic_run():
    # Without sensors (the scenario's only random element) the arrays are the
    # same for every seed.
    a = auvpath.simulate(minimal(simulation={"duration": 1.0}))
    b = auvpath.simulate(minimal(simulation={"duration": 1.0, "seed": 12345}))
    assert a.arrays.keys() == b.arrays.keys()
    for k, v in a.arrays.items():
        np.testing.assert_array_equal(v, b.arrays[k])


def test_zero_initial_speed():
    rejects(minimal(initial={"u": 0.0}), "initial.u", "v_t", "initial.v")
    rejects(minimal(controller={"kind": "kinematic"}, initial={"u": 0.0, "v": 0.0}), "initial.u")
    # sway alone is motion
    assert Scenario(minimal(initial={"u": 0.0, "v": 0.2}))["initial.u"] == 0.0


def test_vehicle_parameters_validated_by_the_core_with_section_prefix():
    err = rejects(minimal(vehicle={"m": -1.0}), "vehicle.m", "out of range")
    assert err.message.startswith("vehicle.m")
    err = rejects(minimal(controller={"model": {"Iz": 0.0}}), "controller.model.Iz", "out of range")
    # q3 = (m - Y_r)/(m - Y_vdot) < 1 is a derived condition: reported under the section
    with pytest.raises(ConfigError) as info:
        Scenario(minimal(vehicle={"Y_r": -5000.0}))
    assert info.value.key.startswith("vehicle.")
    assert "q3" in info.value.message and "< 1" in info.value.message


# ------------------------------------------------------- degenerate paths


def test_repeated_waypoints():
    err = rejects({"path": {"kind": "waypoints", "points": [[0, 0], [10, 0], [10, 0], [20, 5]]}}, "path.points")
    assert "degenerate" in err.message or "repeat" in err.message


def test_too_few_waypoints():
    rejects({"path": {"kind": "waypoints", "points": [[0, 0]]}}, "path.points")


@pytest.mark.parametrize("radius", [0.0, -5.0])
def test_zero_radius(radius):
    rejects({"path": {"kind": "circle", "center": [0, 0], "radius": radius}}, "path.radius", "> 0")


def test_constant_polynomial():
    with pytest.raises(ConfigError) as info:
        Scenario({"path": {"kind": "polynomial", "x": [1.0, 0.0], "y": [2.0]}})
    assert info.value.key in ("path.x", "path.y")
    assert "constant" in info.value.message


# ------------------------------------------------------- sources, overrides


def test_dict_equals_toml(write_toml):
    text = """
name = "t"
[path]
kind = "circle"
center = [1.0, 2.0]
radius = 15.0
clockwise = true
[controller]
kind = "kinematic"
u_d = 1.2
[initial]
x = 3
[simulation]
duration = 10.0
"""
    path = write_toml(text)
    from_file = load_scenario(path)
    from_dict = load_scenario(tomllib.loads(text))
    assert from_file == from_dict
    assert from_file.source == str(path) and from_dict.source is None
    assert Scenario(from_file.to_dict()) == from_file  # the filled dict is itself a scenario


def test_name_defaults_to_file_stem(write_toml):
    sc = load_scenario(write_toml('[path]\nkind = "line"\nstart = [0, 0]\nheading = 0\n', "my_mission.toml"))
    assert sc.name == "my_mission"


def test_to_dict_is_a_copy():
    sc = load_scenario("ls07_fig3_6")
    d = sc.to_dict()
    d["controller"]["k1"] = 99.0
    d["path"]["x"].append(1.0)
    assert sc["controller.k1"] == 1.0 and len(sc["path.x"]) == 5


def test_with_overrides_dotted_and_nested():
    base = load_scenario("ls07_fig3_6")
    dotted = base.with_overrides(**{"controller.k1": 2.0, "simulation.duration": 10.0})
    nested = base.with_overrides({"controller": {"k1": 2.0}, "simulation": {"duration": 10.0}})
    kwargs = base.with_overrides(controller={"k1": 2.0}, simulation={"duration": 10.0})
    assert dotted == nested == kwargs
    assert dotted["controller.k1"] == 2.0 and dotted["controller.k2"] == 1.0
    assert dotted.name == "ls07_fig3_6"
    assert base["controller.k1"] == 1.0  # unchanged
    assert load_scenario("ls07_fig3_6", **{"controller.k1": 2.0}) == base.with_overrides(controller={"k1": 2.0})


def test_with_overrides_validates():
    with pytest.raises(ConfigError) as info:
        load_scenario("ls07_fig3_6").with_overrides(**{"controller.psi_a": 2.0})
    assert info.value.key == "controller.psi_a"
    with pytest.raises(ConfigError) as info:
        load_scenario("ls07_fig3_6").with_overrides(**{"controller.gain": 2.0})
    assert info.value.key == "controller.gain"


def test_with_overrides_vehicle_reaches_defaulted_controller_model():
    sc = Scenario(minimal()).with_overrides(**{"vehicle.m": 2500.0})
    assert sc["controller.model.m"] == 2500.0
    sc = Scenario(minimal()).with_overrides(**{"controller.u_d": 2.0})
    assert sc["initial.u"] == 2.0


def test_with_overrides_changing_kind_drops_unused_keys():
    kin = load_scenario("ls07_fig3_6").with_overrides(**{"controller.kind": "kinematic"})
    assert kin["controller.kind"] == "kinematic"
    assert "k3" not in kin["controller"]
    # but a gain the override itself gives is checked
    with pytest.raises(ConfigError) as info:
        load_scenario("ls07_fig3_6").with_overrides(controller={"kind": "kinematic", "k3": 2.0})
    assert info.value.key == "controller.k3"
    circle = load_scenario("ls07_fig3_6").with_overrides(path={"kind": "circle", "center": [0, 0], "radius": 30.0})
    assert circle["path"] == {"kind": "circle", "center": [0.0, 0.0], "radius": 30.0, "clockwise": False}


def test_unknown_bundled_name():
    with pytest.raises(ConfigError, match="unknown scenario 'nope'.*ls07_fig3_6"):
        load_scenario("nope")
    with pytest.raises(ConfigError, match="unknown scenario"):
        auvpath.scenario_path("nope")


def test_missing_file_and_bad_toml(tmp_path, write_toml):
    with pytest.raises(ConfigError, match="not found"):
        load_scenario(tmp_path / "missing.toml")
    with pytest.raises(ConfigError, match="invalid TOML"):
        load_scenario(write_toml("[path\nkind = 1\n"))
    with pytest.raises(TypeError):
        load_scenario(42)  # type: ignore[arg-type]


def test_getitem():
    sc = load_scenario("circle_centre")
    assert sc["path.radius"] == 20.0
    with pytest.raises(KeyError):
        sc["path.nope"]


# ----------------------------------------------------------------- build


def test_build_objects():
    sc = load_scenario("ls07_fig3_6").with_overrides(**{"initial.mu": 2.0})
    built = sc.build()
    assert isinstance(built.plant, auvpath.Infante)
    assert isinstance(built.path, auvpath.Polynomial)
    assert isinstance(built.controller, auvpath.DynamicController)
    assert built.controller.mu == 2.0
    assert built.initial == (-20.0, 30.0, 0.0, 0.5, 0.0, 0.0)
    assert sc.build().controller is not built.controller
    kin = load_scenario("ls07_kinematic").build()
    assert isinstance(kin.controller, auvpath.KinematicController)
    assert isinstance(load_scenario("circle_centre").build().path, auvpath.Circle)
    assert isinstance(Scenario(minimal()).build().path, auvpath.Line)


def test_repr():
    assert repr(load_scenario("circle_centre")) == (
        "<Scenario 'circle_centre': dynamic controller, circle path, 100 s at dt = 0.01 s>"
    )


# ---------------------------------------------- the bundled runs converge


#: Bundled 2-D runs in an ocean current that do not converge to the path by
#: design (issue 9): the largest |y1| over their last 20 %, and whether they
#: hold a constant offset there.
OFFSET_RUNS = {
    "line_current_plos": (2.1, True),  # PLOS keeps Delta tan(asin(V/u)) = 2.041 m
    "line_current_dynamic_water": (0.6, True),  # the water-velocity law's equilibrium, 0.565 m
    "table_i_current_alos": (0.05, False),  # curved path, the current's angle to it changes
}


@pytest.mark.parametrize("name", sorted(OFFSET_RUNS))
def test_bundled_current_runs_hold_their_offset(name):
    bound, constant = OFFSET_RUNS[name]
    result = auvpath.simulate(name)
    assert result.ok, result.message
    tail = result.t >= 0.8 * result.t[-1]
    assert np.max(np.abs(result.y1[tail])) < bound
    if constant:
        assert np.ptp(result.y1[tail]) < 1e-3 and abs(result.y1[-1]) > 0.1


#: Bundled realistic runs whose s1 jitters above the 0.1 m settling threshold
#: in steady state (noise on the measured position moves the virtual target,
#: and it lags 7.5 cm per held tick at 1.5 m/s, dt = 0.05 s); their bounds are
#: checked in tests/test_realistic_los.py.
JITTERY_RUNS = {"line_current_alos_realistic"}


@pytest.mark.parametrize("name", [n for n in BUNDLED_2D if n not in OFFSET_RUNS and n not in JITTERY_RUNS])
def test_bundled_scenarios_run_and_converge(name):
    """End to end through the core: each bundled run completes and the
    path-following errors settle (the papers' qualitative claims)."""
    result = auvpath.simulate(name)
    sc = result.scenario
    assert result.ok, result.message
    assert len(result) == round(sc["simulation.duration"] / sc["simulation.dt"]) + 1
    m = result.metrics(threshold=0.1)
    assert m["settling_time"] is not None
    assert m["settling_time"] < 0.8 * sc["simulation.duration"]
    assert abs(m["final_y1"]) < 1e-2 and abs(m["final_s1"]) < 1e-2
    assert m["vt_positive"] and m["denominators_positive"]


# ------------------------------------- the bundled runs match the references

REFERENCES = {
    "ls07_fig3_6": "ls07_dynamic_poly_ud1_start_m20_30.csv",
    "lj08_fig3_6_b": "lj08_dynamic_poly_ud2_start_60_m40.csv",
    "circle_centre": "dynamic_circle_r20_start_centre.csv",
}


@pytest.mark.parametrize("name", sorted(REFERENCES))
def test_bundled_scenario_reproduces_its_reference(name):
    """The bundled file encodes the reference run's set-up (tests/data/REFERENCE.md):
    same start, gains and path, so the trajectories agree well under a millimetre."""
    import numpy as np

    ref = np.genfromtxt(Path(__file__).parent / "data" / REFERENCES[name], delimiter=",", names=True)
    result = auvpath.simulate(name)
    ref = ref[ref["t"] <= result.t[-1] + 1e-9]
    k = np.rint(ref["t"] / result.scenario["simulation.dt"]).astype(int)
    np.testing.assert_allclose(result.t[k], ref["t"], atol=1e-9)
    gap = np.hypot(result.x[k] - ref["x"], result.y[k] - ref["y"])
    assert gap.max() < 1e-4, f"max position gap {gap.max():.3g} m"
    np.testing.assert_allclose(result.y1[k], ref["y1"], atol=1e-4)
