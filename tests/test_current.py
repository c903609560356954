"""Ocean currents in the scenario format (SPEC section 13): ``[disturbance] kind =
"current" | "current_series"`` in 2-D (velocity [vx, vy]) and 3-D."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from auvpath import ConfigError, Scenario, load_scenario, simulate
from helpers import rejects

LINE = {"kind": "line", "start": [0.0, 0.0], "heading": 0.0}


def test_zero_current_changes_nothing():
    """A zero current gives the arrays of the same run in still water (every
    value equal; the plant in the current adds exactly 0 to the kinematics)."""
    base = load_scenario("ls07_fig3_6").with_overrides(**{"simulation.duration": 20.0})
    still = simulate(base)
    zero = simulate(base.with_overrides(disturbance={"kind": "current", "velocity": [0.0, 0.0]}))
    assert still.ok and zero.ok
    for key, value in still.arrays.items():
        np.testing.assert_array_equal(zero.arrays[key], value, err_msg=key)


def test_a_current_moves_the_vehicle_and_a_sampled_one_matches_the_constant():
    base = load_scenario("ls07_fig3_6").with_overrides(**{"simulation.duration": 20.0})
    still = simulate(base)
    cur = simulate(base.with_overrides(disturbance={"kind": "current", "velocity": [0.2, -0.1]}))
    series = simulate(
        base.with_overrides(
            disturbance={"kind": "current_series", "t": [0.0, 100.0], "velocity": [[0.2, -0.1], [0.2, -0.1]]}
        )
    )
    assert cur.ok and series.ok
    assert np.max(np.abs(cur.arrays["y1"] - still.arrays["y1"])) > 1e-2
    np.testing.assert_array_equal(series.arrays["x"], cur.arrays["x"])
    np.testing.assert_array_equal(series.arrays["y1"], cur.arrays["y1"])


def test_3d_current_series_runs():
    sc = load_scenario("z21_case1_a_practical").with_overrides(
        **{"simulation.duration": 2.0},
        disturbance={"kind": "current_series", "t": [0.0, 10.0], "velocity": [[0.0, 0.0, 0.0], [0.0, 0.3, 0.0]]},
    )
    assert simulate(sc).ok


def test_current_keys_are_checked():
    rejects({"path": LINE, "disturbance": {"kind": "z21"}}, "disturbance.kind", "3-D plant only", "'current'")
    rejects({"path": LINE, "disturbance": {"kind": "current", "velocity": [0.1, 0.2, 0.0]}}, "disturbance.velocity")
    rejects(
        {"path": LINE, "disturbance": {"kind": "current_series", "t": [0.0, 0.0], "velocity": [[0, 0], [0, 0]]}},
        "disturbance.t",
        "strictly increasing",
    )
    rejects({"path": LINE, "disturbance": {"kind": "current", "velocity": [0, 0], "speed": 1.0}}, "disturbance.speed")


@pytest.mark.parametrize("kind", ["current", "current_series"])
def test_current_sections_load(kind):
    section = (
        {"kind": kind, "velocity": [0.0, 0.3]}
        if kind == "current"
        else {"kind": kind, "t": [0.0, 1.0], "velocity": [[0.0, 0.3], [0.1, 0.3]]}
    )
    sc = Scenario({"path": LINE, "disturbance": section})
    assert sc["disturbance.kind"] == kind
    assert sc.build().current is not None


def _cross(controller: dict) -> object:
    return simulate(
        Scenario(
            {
                "path": LINE,
                "controller": {"u_d": 1.5, **controller},
                "disturbance": {"kind": "current", "velocity": [0.0, 0.3]},
                "initial": {"y": -20.0},
                "simulation": {"dt": 0.05, "duration": 400.0},
            }
        )
    )


def test_ground_velocity_removes_the_dynamic_controllers_offset():
    """The issue's straight line: with the water velocity the dynamic controller
    keeps an offset (0.565 m, predicted in crates/auv-core/tests/ground.rs); with
    the ground velocity it converges (<= 1 cm)."""
    water = _cross({"kind": "dynamic"})
    ground = _cross({"kind": "dynamic", "velocity": "ground"})
    tail = water.t >= 320.0
    assert np.mean(water.y1[tail]) > 0.1
    assert abs(np.mean(ground.y1[tail])) <= 0.01
    kin = _cross({"kind": "kinematic", "velocity": "ground"})
    assert kin.ok and abs(np.mean(kin.y1[tail])) <= 0.01


def test_ground_velocity_removes_the_robust_controllers_offset():
    """The same line with the robust controller (exact model, default switching
    and adaptation): offset with the water velocity (0.679 m, crates/auv-core/
    tests/ground_robust.rs), <= 1 cm with the ground velocity."""
    water = _cross({"kind": "robust"})
    ground = _cross({"kind": "robust", "velocity": "ground"})
    tail = water.t >= 320.0
    assert np.mean(water.y1[tail]) > 0.1
    assert abs(np.mean(ground.y1[tail])) <= 0.01
    page = " ".join((Path(__file__).resolve().parents[1] / "docs" / "currents.md").read_text(encoding="utf-8").split())
    assert f"steady offset of {np.mean(water.y1[tail]):.3f} m with the water velocity" in page


def test_velocity_choices_are_checked():
    rejects({"path": LINE, "controller": {"kind": "dynamic", "velocity": "bottom"}}, "controller.velocity")


@pytest.mark.parametrize("scenario, velocity", [("z21_case1_current_fuzzy", "water"), ("z21_case1_current_fuzzy", "ground"), ("z21_case1_current_alos", None)])
def test_3d_step_loop_in_a_current_hands_the_water_velocity(scenario, velocity):
    """A step loop in a current reproduces simulate() when it feeds the plant's
    water-relative velocity before each step (``observe_water_velocity``), as the
    core's loop does; without it the controller uses the state's ν (over ground)
    in both layers and the run differs (for either velocity: the kinetic layer
    is water-relative in both; the 3-D LOS autopilots too)."""
    over = {} if velocity is None else {"controller.velocity": velocity}
    sc = load_scenario(scenario, **{"simulation.duration": 20.0, **over})
    result = simulate(sc)
    dt = sc["simulation.dt"]

    def loop(feed: bool) -> np.ndarray:
        built = sc.build()
        state, ys = list(built.initial), []
        for k in range(len(result)):
            nu_r = built.plant.water_velocity(state, k * dt)
            assert nu_r is not None
            if feed:
                built.controller.observe_water_velocity(nu_r)
            command = built.controller.step(state, dt)
            ys.append(state[1])
            state = built.plant.step(state, command, dt, t=k * dt)
        return np.array(ys)

    np.testing.assert_array_equal(loop(True), result.y)
    assert np.max(np.abs(loop(False) - result.y)) > 1e-3
    # The record's velocity through the water is the plant's, sample by sample.
    built = sc.build()
    for k in range(0, len(result), 97):
        state = [float(result.arrays[n][k]) for n in ("x", "y", "z", "theta", "psi", "u", "v", "w", "q", "r")]
        want = built.plant.water_velocity(state, float(result.t[k]))
        assert (result.u_r[k], result.v_r[k], result.w_r[k]) == want
    assert np.max(np.abs(result.u_r - result.u)) > 1e-3
    still = load_scenario("z21_case1_a_practical").build()
    assert still.plant.water_velocity(list(still.initial)) is None
    calm = simulate("z21_case1_a_practical", **{"simulation.duration": 5.0})
    for a, b in (("u_r", "u"), ("v_r", "v"), ("w_r", "w")):
        assert calm.arrays[a].tobytes() == calm.arrays[b].tobytes()  # without a current ν_r = ν


def test_3d_velocity_is_a_controller_key():
    for kind in ("fuzzy", "fsmc"):
        sc = load_scenario("z21_case1_a_practical", **{"controller.kind": kind, "controller.velocity": "ground"})
        assert sc["controller.velocity"] == "ground"
    assert load_scenario("z21_case1_a_practical")["controller.velocity"] == "water"
    with pytest.raises(ConfigError) as e:
        load_scenario("z21_case1_a_practical", **{"controller.velocity": "bottom"})
    assert e.value.key == "controller.velocity"
    with pytest.raises(ConfigError) as e:
        load_scenario("z21_case1_current_alos", **{"controller.velocity": "ground"})
    assert e.value.key == "controller.velocity"


def test_3d_water_and_ground_numbers_of_the_page():
    """docs/currents.md: on Z21 Case 1 in a 0.3 m/s cross current the fuzzy
    controller keeps 0.262 m with the water velocity and 0.7 mm with the ground
    velocity (mean y_e over the last 20 %; the equilibrium it matches is checked
    in crates/auv-core/tests/current3.rs)."""
    water = simulate("z21_case1_current_fuzzy").metrics_3d()["steady_ye"]
    ground = simulate("z21_case1_current_fuzzy_ground").metrics_3d()["steady_ye"]
    page = " ".join((Path(__file__).resolve().parents[1] / "docs" / "currents.md").read_text(encoding="utf-8").split())
    assert (
        f"keeps {water:.3g} m with the water velocity and {abs(ground) * 1e3:.1g} mm with the ground velocity" in page
    )
    assert water > 100 * abs(ground)
