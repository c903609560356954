"""Issue 12 items 6 and 4: your own 6-DOF vehicle (``[vehicle] model = "custom"``, inline or
from a vehicle file) and actuator dynamics (``[actuators]``)."""

from __future__ import annotations

import math
import tomllib
from importlib import resources
from pathlib import Path

import auvpath
import numpy as np
import pytest
from auvpath import ConfigError, _core, load_scenario

DOC = Path(__file__).resolve().parents[1] / "docs" / "vehicles.md"
VEHICLE_FILE = Path(str(resources.files("auvpath").joinpath("vehicles", "remus100.toml")))


def _file_scenario(tmp_path: Path, **vehicle: object) -> Path:
    """The bundled turning circle with the REMUS 100 read from the shipped vehicle file
    (given by a path relative to the scenario file)."""
    (tmp_path / "vehicles").mkdir(exist_ok=True)
    (tmp_path / "vehicles" / "my_auv.toml").write_text(VEHICLE_FILE.read_text(encoding="utf-8"), encoding="utf-8")
    text = auvpath.scenario_path("remus100_turning_circle").read_text(encoding="utf-8")
    extra = "".join(f"{k} = {v!r}\n" for k, v in vehicle.items())
    text = text.replace('model = "remus100"\n', f'file = "vehicles/my_auv.toml"\n{extra}')
    path = tmp_path / "turn.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_the_vehicle_file_holds_the_presets_coefficients_to_the_bit() -> None:
    with VEHICLE_FILE.open("rb") as f:
        table = tomllib.load(f)
    table.pop("model")
    data = auvpath.Scenario({"vehicle": {"model": "custom", **table}}).to_dict()["vehicle"]
    preset = _core.Remus100().params()
    for key, value in preset.items():
        assert data[key] == value, key  # == on floats: the same bits (no NaN here)
    assert _core.Remus100(params=preset) == _core.Remus100()


def test_the_vehicle_file_reproduces_the_preset_runs_bit_for_bit(tmp_path: Path) -> None:
    path = _file_scenario(tmp_path)
    for overrides in ({"simulation.duration": 40.0}, {"controller.delta_r": -0.3, "simulation.duration": 20.0}):
        mine = auvpath.simulate(str(path), **overrides)
        preset = auvpath.simulate("remus100_turning_circle", **overrides)
        assert mine.ok and set(mine.arrays) == set(preset.arrays)
        for key, value in preset.arrays.items():
            assert mine.arrays[key].tobytes() == value.tobytes(), key
    # negative control: one coefficient changed by 1 % changes the run
    other = auvpath.simulate(
        str(path), **{"vehicle.mass": 1.01 * _core.Remus100().params()["mass"], "simulation.duration": 20.0}
    )
    assert not np.array_equal(other.x, preset.x)


def test_to_dict_inlines_the_file_and_reloads_equal(tmp_path: Path) -> None:
    sc = load_scenario(_file_scenario(tmp_path))
    data = sc.to_dict()
    assert data["vehicle"]["model"] == "custom" and "file" not in data["vehicle"]
    assert load_scenario(data) == sc
    assert sc.dimension == 6


@pytest.mark.parametrize(
    ("overrides", "key", "allowed"),
    [
        ({"vehicle.mass": -1.0}, "vehicle.mass", "(0, inf)"),
        ({"vehicle.inertia": [0.1, -4.0, 4.0]}, "vehicle.inertia[1]", "(0, inf)"),
        ({"vehicle.added_mass": [0.0, -40.0, 0.0, 0.0, 0.0, 0.0]}, "vehicle.added_mass", "positive definite"),
        ({"vehicle.propeller.thrust_deduction": 1.0}, "vehicle.propeller.thrust_deduction", "[0, 1)"),
        ({"vehicle.fins.delta_max": 2.0}, "vehicle.fins.delta_max", "(0, pi/2)"),
        ({"vehicle.cross_flow.strips": 0}, "vehicle.cross_flow.strips", "[1, 1000]"),
        ({"vehicle.lift_drag.oswald": 0.0}, "vehicle.lift_drag.oswald", "(0, inf)"),
        ({"vehicle.linear_damping": [1.0, -1.0, 0.0, 0.0, 0.0, 0.0]}, "vehicle.linear_damping", "[0, inf)"),
        ({"vehicle.max_pitch": 2.0}, "vehicle.max_pitch", "(0, pi/2)"),
    ],
)
def test_bad_coefficients_are_named_with_their_range(tmp_path: Path, overrides: dict, key: str, allowed: str) -> None:
    with pytest.raises(ConfigError) as e:
        load_scenario(_file_scenario(tmp_path), **overrides)
    assert e.value.key == key, e.value
    assert allowed in str(e.value)
    # the scenario gave this key itself: the file is not blamed
    assert "vehicle file" not in str(e.value)


def test_errors_from_the_file_name_the_file(tmp_path: Path) -> None:
    path = _file_scenario(tmp_path)
    vehicle = tmp_path / "vehicles" / "my_auv.toml"
    vehicle.write_text(vehicle.read_text(encoding="utf-8").replace("kt0 = 0.4566", "kt0 = -0.4566"), encoding="utf-8")
    with pytest.raises(ConfigError) as e:
        load_scenario(path)
    assert e.value.key == "vehicle.propeller.kt0"
    assert "my_auv.toml" in str(e.value) and "[0, inf)" in str(e.value)


def test_schema_problems_of_a_custom_vehicle(tmp_path: Path) -> None:
    with pytest.raises(ConfigError) as e:
        load_scenario({"vehicle": {"model": "custom", "rho": 1026.0}})
    keys = {err.key for err in e.value.errors}
    assert {"vehicle.mass", "vehicle.inertia", "vehicle.propeller", "vehicle.fins"} <= keys
    assert "custom vehicle" in str(e.value)
    with pytest.raises(ConfigError) as e:
        load_scenario(_file_scenario(tmp_path), **{"vehicle.added_mass": [[1.0] * 6] * 5})
    assert e.value.key == "vehicle.added_mass"
    with pytest.raises(ConfigError) as e:
        load_scenario(_file_scenario(tmp_path), **{"vehicle.cross_flow.cd": 1.2})
    assert e.value.key == "vehicle.cross_flow.re_length"  # only with cd = 'cylinder'
    with pytest.raises(ConfigError) as e:
        load_scenario(_file_scenario(tmp_path), **{"vehicle.propeller.pitch": 1.0})
    assert e.value.key == "vehicle.propeller.pitch"


def test_missing_and_bad_vehicle_files(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="vehicle file not found") as e:
        load_scenario({"vehicle": {"file": str(tmp_path / "nope.toml")}})
    assert e.value.key == "vehicle.file"
    bad = tmp_path / "bad.toml"
    bad.write_text("mass = [", encoding="utf-8")
    with pytest.raises(ConfigError, match="invalid TOML") as e:
        load_scenario({"vehicle": {"file": str(bad)}})
    assert e.value.key == "vehicle.file"


def test_a_minimal_custom_vehicle_without_lift_and_cross_flow() -> None:
    """A neutrally buoyant box-like vehicle from a handful of coefficients: it speeds up under
    thrust and turns to starboard with a positive rudder."""
    vehicle = {
        "model": "custom",
        "rho": 1025.0,
        "mass": 50.0,
        "inertia": [1.0, 10.0, 10.0],
        "r_g": [0.0, 0.0, 0.03],
        "weight": 490.5,
        "buoyancy": 490.5,
        "added_mass": [2.0, 40.0, 40.0, 0.1, 5.0, 5.0],
        "linear_damping": [5.0, 20.0, 20.0, 2.0, 20.0, 10.0],
        "quadratic_damping": [10.0, 100.0, 100.0, 1.0, 50.0, 50.0],
        "propeller": {
            "diameter": 0.2,
            "kt0": 0.4,
            "kt_max": 0.2,
            "kq0": 0.06,
            "kq_max": 0.03,
            "j_max": 0.7,
            "rpm_max": 1200.0,
        },
        "fins": {
            "rudder_area": 0.02,
            "rudder_cl": 0.6,
            "rudder_x": -0.9,
            "stern_area": 0.02,
            "stern_cl": 0.6,
            "stern_x": -0.9,
            "delta_max": 0.4,
        },
    }
    r = auvpath.simulate(
        {
            "vehicle": vehicle,
            "controller": {"rpm": 1000.0, "delta_r": 0.2},
            "simulation": {"dt": 0.05, "duration": 60.0},
        }
    )
    assert r.ok and r.u[-1] > 0.5 and r.r[-1] > 0.0


# ------------------------------------------------------------------ actuator dynamics


def test_actuator_dynamics_off_equals_the_static_run() -> None:
    """An [actuators] section with every channel off gives today's arrays bit for bit (and adds
    the applied forces)."""
    static = auvpath.simulate("remus100_turning_circle", **{"simulation.duration": 30.0})
    off = auvpath.simulate("remus100_turning_circle", actuators={}, **{"simulation.duration": 30.0})
    for key, value in static.arrays.items():
        assert off.arrays[key].tobytes() == value.tobytes(), key
    assert set(off.arrays) - set(static.arrays) == {f"tau_{c}" for c in "XYZKMN"}


def test_the_bundled_lag_scenario_holds_its_rate_limit_and_records_the_forces() -> None:
    r = auvpath.simulate("remus100_actuator_lag")
    assert r.ok
    dt = r.t[1] - r.t[0]
    steps = np.abs(np.diff(r.delta_r_applied))
    assert steps.max() <= 0.15 * dt * (1 + 1e-12)
    assert steps.max() >= 0.15 * dt * (1 - 1e-12)  # the limit is reached (the 30 deg reversal)
    # the reversal from +15 to -15 deg takes 30 deg / 0.15 rad/s = 3.49 s plus the lag's tail
    i40 = int(np.searchsorted(r.t, 40.0))
    k = int(np.argmax(r.delta_r_applied[i40:] <= math.radians(-15.0) + 1e-3))
    assert 3.49 <= r.t[i40 + k] - 40.0 <= 3.49 + 0.1 * math.log(0.15 * 0.1 / 1e-3) + 0.1
    # the propeller: first-order from 1525 to 1000 rpm with T = 1 s
    i = int(np.searchsorted(r.t, 101.05))
    expect = 1000.0 + 525.0 * math.exp(-(r.t[i] - 100.05))
    assert r.rpm_applied[i] == pytest.approx(expect, rel=2e-3)  # (the command is a 0.05 s ramp)
    # the applied forces are those of the actual positions: the rudder's yaw moment changes
    # sign with the rudder and X is the thrust minus the fin drag
    j = int(np.searchsorted(r.t, 30.0))
    assert r.tau_N[j] > 0 > r.tau_Y[j] and r.tau_X[j] > 0
    j = int(np.searchsorted(r.t, 60.0))
    assert r.tau_N[j] < 0 < r.tau_Y[j]


def test_the_turning_circle_with_fast_actuators_stays_within_3_percent() -> None:
    r = auvpath.simulate(
        "remus100_turning_circle",
        actuators={
            "rpm_time_constant": 0.5,
            "fin_time_constant": 0.1,
            "fin_rate_limit": 0.5,
            "initial": [1525.0, 0.0, 0.0],
        },
    )
    d = r.metrics()["turning_diameter"]
    assert abs(d - 32.30) / 32.30 <= 0.03, d
    static = auvpath.simulate("remus100_turning_circle").metrics()["turning_diameter"]
    assert abs(d - static) < 0.01 and round(d, 2) == round(static, 2) == 32.31, (d, static)  # docs/vehicles.md


@pytest.mark.parametrize(
    ("actuators", "key"),
    [
        ({"fin_rate_limit": 0.2}, "actuators.fin_rate_limit"),  # needs a time constant
        ({"fin_time_constant": -0.1}, "actuators.fin_time_constant"),
        ({"rpm_time_constant": 0.01}, "actuators.rpm_time_constant"),  # below the RK4 step 0.05 s
        ({"rpm_rate_limit": 0.0}, "actuators.rpm_rate_limit"),
        ({"initial": [0.0, 1.0]}, "actuators.initial"),
        ({"lag": 1.0}, "actuators.lag"),
    ],
)
def test_actuator_errors_name_the_key(actuators: dict, key: str) -> None:
    with pytest.raises(ConfigError) as e:
        load_scenario("remus100_turning_circle", actuators=actuators)
    assert e.value.key == key, e.value


def test_a_small_time_constant_runs_with_substeps() -> None:
    sc = load_scenario(
        "remus100_turning_circle", actuators={"fin_time_constant": 0.01}, simulation={"substeps": 5, "duration": 5.0}
    )
    assert auvpath.simulate(sc).ok


def test_the_worked_example_of_the_docs_runs() -> None:
    text = DOC.read_text(encoding="utf-8")
    block = text.split("A worked example", 1)[1].split("```toml\n", 1)[1].split("```", 1)[0]
    sc = tomllib.loads(block)
    assert sc["vehicle"]["model"] == "custom"
    r = auvpath.simulate({**sc, "simulation": {"dt": 0.05, "duration": 60.0}})
    assert r.ok and r.u[-1] > 0.5 and r.r[-1] > 0.0


def test_a_vehicle_file_in_the_reduced_infante_form(tmp_path: Path) -> None:
    """``file`` works for the 2-D Infante model too: a file of its 13 coefficients (the preset's)
    runs bit for bit as the preset; a bad coefficient in it is named."""
    preset = _core.presets()["vehicle"]["infante"]
    (tmp_path / "infante.toml").write_text(
        'model = "infante"\n' + "".join(f"{k} = {v!r}\n" for k, v in preset.items()), encoding="utf-8"
    )
    base = auvpath.load_scenario("ls07_fig3_6", **{"simulation.duration": 5.0}).to_dict()
    base["vehicle"] = {"file": "infante.toml"}
    path = tmp_path / "sc.toml"
    path.write_text(_toml(base), encoding="utf-8")
    mine = auvpath.simulate(str(path))
    ref = auvpath.simulate("ls07_fig3_6", **{"simulation.duration": 5.0})
    assert mine.ok and mine.dimension == 2
    for key, value in ref.arrays.items():
        assert mine.arrays[key].tobytes() == value.tobytes(), key
    with pytest.raises(ConfigError) as e:
        load_scenario(path, **{"vehicle.m": -1.0})
    assert e.value.key == "vehicle.m"


def _toml(data: dict) -> str:
    """A minimal TOML writer for a scenario dict (tables, numbers, strings, lists)."""

    def value(v: object) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
        if isinstance(v, (list, tuple)):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return repr(v)

    def table(prefix: str, d: dict) -> list[str]:
        lines = [f"[{prefix}]"] if prefix else []
        subs = []
        for k, v in d.items():
            if isinstance(v, dict):
                subs.append((k, v))
            else:
                lines.append(f"{k} = {value(v)}")
        for k, v in subs:
            lines += table(f"{prefix}.{k}" if prefix else k, v)
        return lines

    return "\n".join(table("", data)) + "\n"
