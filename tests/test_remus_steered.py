"""The REMUS 100 steered at constant depth by the 2-D controllers from Python
(``vehicle.model = "remus100"`` with ``controller.kind`` dynamic, robust, los):
the bundled scenarios against the results table of docs/vehicles.md (the
numbers crates/auv-core/tests/remus_path.rs checks, at the precision printed),
the recorded allocation, the negative control without the autopilot, errors
under scenario keys."""

from __future__ import annotations

import math
import re
from pathlib import Path

import auvpath
import numpy as np
import pytest
from auvpath import ConfigError, _core, load_scenario

DOC = Path(__file__).resolve().parents[1] / "docs" / "vehicles.md"
DOC_NAME = {"dynamic": "dynamic", "robust": "robust", "los": "ALOS"}
PLANT_NAME = {"six_dof": "6-DOF", "reduced": "reduced"}
U_D, Z_D = 1.5, 10.0


def _doc_row(controller: str, plant: str) -> list[float]:
    prefix = f"| {DOC_NAME[controller]} | {PLANT_NAME[plant]} | "
    line = next(ln for ln in DOC.read_text(encoding="utf-8").splitlines() if ln.startswith(prefix))
    cells = [c.strip() for c in line[len(prefix) :].split("|") if c.strip()]
    return [float(re.sub(r" (m/s|m|%)$", "", c)) for c in cells[:4]]


def _stats(r: auvpath.Result) -> list[float]:
    t = r.t
    return [
        float(np.abs(r.y1[t >= 50.0]).max()),
        float(np.abs(r.u[t >= 50.0] - U_D).max()),
        float(np.abs(r.z[t >= 20.0] - Z_D).max()),
        100.0 * float(r.sat_delta_r.mean()),
    ]


@pytest.mark.parametrize("plant", ["six_dof", "reduced"])
@pytest.mark.parametrize("controller", ["dynamic", "robust", "los"])
def test_bundled_runs_give_the_docs_table(controller: str, plant: str) -> None:
    r = auvpath.simulate(f"remus100_table_i_{controller}", **{"vehicle.plant": plant})
    assert r.ok, r.message
    assert len(r) == 5001
    got, doc = _stats(r), _doc_row(controller, plant)
    for i, (g, d) in enumerate(zip(got, doc, strict=True)):
        tol = 0.05 if i == 3 else 5e-5  # 4 decimals, the percentage 1
        assert abs(g - d) <= tol + 1e-12, (controller, plant, i, g, d)
    # the propeller never saturates; the reduced plant stays at the set-point depth
    assert not r.sat_rpm.any()
    if plant == "reduced":
        assert np.all(r.z == Z_D) and np.all(r.theta == 0.0)


def test_recorded_allocation_is_consistent() -> None:
    r = auvpath.simulate("remus100_table_i_dynamic")
    for flag in (r.sat_rpm, r.sat_delta_r, r.sat_delta_s):
        assert set(np.unique(flag)) <= {0.0, 1.0}
    rpm_max, delta_max = _core.Remus100().limits()
    assert np.all(np.abs(r.rpm) <= rpm_max) and np.all(np.abs(r.delta_r) <= delta_max)
    assert np.all(np.abs(r.delta_s) <= delta_max)
    # unsaturated ticks: the allocation achieves the demand (the inverse of the forward model)
    free = (r.sat_rpm == 0.0) & (r.sat_delta_r == 0.0)
    assert free.sum() > 0.5 * len(r)
    assert np.allclose(r.F_achieved[free], r.F[free], rtol=1e-9, atol=1e-6)
    assert np.allclose(r.Gamma_achieved[free], r.Gamma[free], rtol=1e-9, atol=1e-6)
    # saturated rudder: the achieved yaw moment is smaller than the demand (negative control)
    sat = r.sat_delta_r == 1.0
    assert sat.any() and np.all(np.abs(r.Gamma_achieved[sat]) < np.abs(r.Gamma[sat]))


def test_without_the_autopilot_the_turns_change_depth() -> None:
    on = auvpath.simulate("remus100_table_i_dynamic")
    off = auvpath.simulate("remus100_table_i_dynamic", **{"autopilot.enabled": False})
    assert off.ok and np.all(off.delta_s == 0.0)
    err = lambda r: float(np.abs(r.z[r.t >= 20.0] - Z_D).max())
    assert err(off) > 5.0 * err(on), (err(off), err(on))


def test_defaults_come_from_the_core() -> None:
    sc = load_scenario("remus100_table_i_dynamic", autopilot={"enabled": True})
    ap = _core.presets()["autopilot"]
    for k, v in ap.items():
        assert sc[f"autopilot.{k}"] == v
    # the controller's model is the reduction's design model at u_d
    design = _core.remus100_design_params(_core.Remus100(), U_D)
    assert sc["controller.model"] == {"model": "infante", **design}
    assert (
        load_scenario("remus100_table_i_los", **{"autopilot.depth": None, "initial.z": 7.0})["autopilot.depth"] == 7.0
    )


@pytest.mark.parametrize(
    ("overrides", "key", "text"),
    [
        ({"vehicle.plant": "rigid"}, "vehicle.plant", "six_dof"),
        ({"autopilot.theta_max": 2.0}, "autopilot.theta_max", "theta_max"),
        ({"autopilot.k_z": -1.0}, "autopilot.k_z", "k_z"),
        ({"controller.kind": "kinematic"}, "controller.kind", "'dynamic', 'robust', 'los'"),
        ({"controller.u_d": -1.0}, "controller.u_d", "> 0"),
        ({"disturbance": {"kind": "none"}}, "disturbance", "vehicle.current"),
        ({"autopilot.gain": 1.0}, "autopilot.gain", "k_theta"),
    ],
)
def test_bad_input_names_the_key(overrides: dict, key: str, text: str) -> None:
    with pytest.raises(ConfigError) as e:
        auvpath.simulate("remus100_table_i_dynamic", **overrides)
    assert e.value.key == key, e.value
    assert text in str(e.value)


def test_a_swept_steered_run_equals_simulate() -> None:
    from auvpath import sweep

    short = {"simulation.duration": 20.0}
    design = {"vehicle.plant": ["six_dof", "reduced"], "controller.k2": [1.0, 0.8], "simulation.duration": [20.0] * 2}
    res = sweep.run(
        "remus100_table_i_dynamic", design, record=["y1", "z", "delta_r", "sat_delta_r"], progress=False, threads=1
    )
    traces = res.traces
    for i in range(2):
        alone = auvpath.simulate(
            "remus100_table_i_dynamic",
            **short,
            **{"vehicle.plant": design["vehicle.plant"][i], "controller.k2": design["controller.k2"][i]},
        )
        assert res.table.iloc[i]["status"] == "ok"
        for key in ("y1", "z", "delta_r", "sat_delta_r"):
            assert np.array_equal(traces[key].values[i], alone.arrays[key]), key
        m = alone.metrics()
        shared = [k for k in res.table.columns if k in m and k != "status"]
        assert shared
        for k in shared:
            got = res.table.iloc[i][k]
            assert got == m[k] or (m[k] is None and math.isnan(got)), (k, got, m[k])  # None: NaN in the table
    assert not np.array_equal(traces["y1"].values[0], traces["y1"].values[1])  # the rows reach the runs


def test_a_failing_run_says_when_and_why_and_keeps_its_samples() -> None:
    # pitched up near the 85 deg limit, pitching further, no autopilot: the pitch passes the limit
    r = auvpath.simulate(
        "remus100_table_i_dynamic",
        **{"initial.theta": 1.4, "initial.q": 1.0, "autopilot.enabled": False, "simulation.duration": 10.0},
    )
    assert not r.ok and r.status == "pitch_beyond_limit", (r.status, r.message)
    # the samples before the failing step are kept, the last one rising towards the limit
    assert 1 < len(r) < 501 and r.message.startswith(f"step {len(r)} ")
    assert np.all(np.isfinite(r.theta)) and np.all(np.diff(r.theta) > 0.0) and r.theta[-1] > 1.45


def test_steered_run_behind_actuator_dynamics() -> None:
    lag = {"actuators": {"rpm_time_constant": 1.0, "fin_time_constant": 0.1, "fin_rate_limit": 0.5}}
    static = auvpath.simulate("remus100_table_i_dynamic", **{"simulation.duration": 30.0})
    off = auvpath.simulate("remus100_table_i_dynamic", **{"simulation.duration": 30.0, "actuators": {}})
    for key in ("x", "y", "z", "rpm", "delta_r_applied"):  # zero time constants: the static plant
        assert np.array_equal(static.arrays[key], off.arrays[key]), key
    r = auvpath.simulate("remus100_table_i_dynamic", **lag)
    assert r.ok
    # the applied columns are the actuator states: lagging, within the rate limit
    assert not np.array_equal(r.delta_r, r.delta_r_applied)
    assert np.abs(np.diff(r.delta_r_applied)).max() <= 0.5 * 0.02 + 1e-12
    assert np.abs(r.y1[r.t >= 50.0]).max() < 0.1  # still on the path
    # a steered run's saturated_share counts the allocation's clamps, not the lag
    clamped = (r.sat_rpm != 0.0) | (r.sat_delta_r != 0.0) | (r.sat_delta_s != 0.0)
    assert r.metrics()["saturated_share"] == float(np.mean(clamped)) < 0.5
    with pytest.raises(ConfigError) as e:
        auvpath.simulate("remus100_table_i_dynamic", **lag, **{"vehicle.plant": "reduced"})
    assert e.value.key == "actuators"
