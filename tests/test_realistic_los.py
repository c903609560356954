"""LOS controllers and ocean currents under the realistic loop (issue 9, SPEC
section 13; docs/realistic.md): with ideal sensors and no limits the realistic
loop is the plain loop bit for bit; noise keeps LOS bounded; dropouts are
counted; a Gamma limit freezes the LOS integrators (anti-windup); a sweep of a
realistic LOS scenario in a current is simulate()'s run."""

from __future__ import annotations

import math
import re
from pathlib import Path

import auvpath
import numpy as np
import pandas as pd
import pytest
from auvpath import _core, sweep

PAGE = (Path(__file__).resolve().parents[1] / "docs" / "realistic.md").read_text(encoding="utf-8")
SCENARIO = "line_current_alos_realistic"
IDEAL = {"sensors.noise": [0.0] * 6, "sensors.dropout": 0.0, "vehicle.Gamma_max": None}


@pytest.mark.parametrize(
    "name",
    [
        "line_current_alos",
        "line_current_ilos",
        "line_current_plos",
        "line_current_dynamic_water",
        "line_current_dynamic_ground",
        "table_i_current_alos",
    ],
)
def test_the_realistic_loop_with_ideal_sensors_is_the_plain_loop(name):
    """A default fault policy switches the run to the realistic loop; with no
    noise, no dropout and no limit every array equals the plain run's, bit for
    bit (LOS, currents, the ground velocity). One exception, to rounding: the
    realistic loop records the true state's psi_e, which for a controller in
    ground mode it forms from R(psi)^T V_c + (u, v), where the controller
    formed R(psi)^T (x', y') (the last bit differs)."""
    kw = {"simulation.duration": 40.0}
    plain = auvpath.simulate(name, **kw)
    real = auvpath.simulate(name, **kw, **{"faults.timeout": 1.0})
    assert plain.ok and real.ok and "faults" in real.info
    for key, value in plain.arrays.items():
        if key == "psi_e" and name.endswith("ground"):
            np.testing.assert_allclose(real.arrays[key], value, rtol=0.0, atol=1e-15, err_msg=key)
            continue
        np.testing.assert_array_equal(real.arrays[key], value, err_msg=key)
    assert np.array_equal(real.Gamma, real.Gamma_applied)
    assert real.info["faults"] == {"ok": 801, "hold": 0, "stale": 0, "recovered": 0, "dropouts": 0}


def test_the_robust_ground_law_runs_in_the_realistic_loop():
    kw = {"simulation.duration": 40.0, "controller.kind": "robust", "controller.velocity": "ground"}
    plain = auvpath.simulate("line_current_dynamic_ground", **kw)
    real = auvpath.simulate("line_current_dynamic_ground", **kw, **{"faults.timeout": 1.0})
    for key, value in plain.arrays.items():
        if key == "psi_e":  # to rounding, as above
            np.testing.assert_allclose(real.arrays[key], value, rtol=0.0, atol=1e-15, err_msg=key)
            continue
        np.testing.assert_array_equal(real.arrays[key], value, err_msg=key)


def test_the_bundled_realistic_scenario_with_ideal_sensors_is_line_current_alos():
    ideal = auvpath.simulate(SCENARIO, **IDEAL, **{"simulation.duration": 40.0})
    plain = auvpath.simulate("line_current_alos", **{"simulation.duration": 40.0})
    for key, value in plain.arrays.items():
        np.testing.assert_array_equal(ideal.arrays[key], value, err_msg=key)


def _tail(r: auvpath.Result) -> np.ndarray:
    return r.t >= 0.8 * r.t[-1]


def _rms(a: np.ndarray) -> float:
    return float(np.sqrt(np.mean(a * a)))


def _runs() -> dict[str, auvpath.Result]:
    return {
        "ideal": auvpath.simulate(SCENARIO, **IDEAL),
        "noise": auvpath.simulate(SCENARIO, **{"sensors.dropout": 0.0, "vehicle.Gamma_max": None}),
        "dropouts": auvpath.simulate(SCENARIO, **{"sensors.noise": [0.0] * 6, "vehicle.Gamma_max": None}),
        "limit": auvpath.simulate(SCENARIO, **{"sensors.noise": [0.0] * 6, "sensors.dropout": 0.0}),
        "all": auvpath.simulate(SCENARIO),
    }


@pytest.fixture(scope="module")
def runs() -> dict[str, auvpath.Result]:
    return _runs()


def test_noise_dropouts_and_limits_keep_alos_on_the_line(runs):
    crab = math.asin(0.3 / 1.5)
    for name, r in runs.items():
        tail = _tail(r)
        assert r.ok, name
        assert np.max(np.abs(r.y1[tail])) < 0.05, name  # bounded: 5 cm with 10 cm position noise
        assert abs(np.mean(r.beta_hat[tail]) / crab - 1.0) < 0.05, name  # beta-hat still the crab angle
        assert np.max(np.abs(r.s1[tail])) < 0.3, name  # the target's jitter (docs/realistic.md)
    # Dropouts are counted: every held tick is a dropout (none lasts past the timeout).
    for name in ("dropouts", "all"):
        r = runs[name]
        f = r.info["faults"]
        assert f["hold"] == f["dropouts"] == int(np.sum(r.fault_status == 1.0)) > 0
        assert f["stale"] == 0 and f["ok"] + f["hold"] == len(r.t)
    # The Gamma limit holds and the anti-windup freezes the integrators on the saturated ticks.
    for name in ("limit", "all"):
        r = runs[name]
        assert np.abs(r.Gamma_applied).max() == 1000.0 and np.abs(r.Gamma).max() > 1000.0
        saturated = int(np.sum((r.Gamma != r.Gamma_applied) & (r.fault_status != 1.0)))
        assert r.info["frozen"] == [0, saturated] and saturated > 0
    assert runs["ideal"].info["frozen"] == [0, 0]


def test_the_los_anti_windup_undoes_the_integrator_updates():
    """Step level: a tick whose applied Gamma differs leaves y_int and the yaw
    integral where they were; one that was applied advances them."""
    sc = auvpath.load_scenario("line_current_ilos")
    b = sc.build()
    sup = _core.SupervisedController(b.controller)
    x = [0.0, -5.0, 0.0, 1.5, 0.0, 0.0]
    (f, g), status = sup.step(x, 0.05)
    assert status == "ok"
    sup.observe_applied((f, g), (f, g / 2))
    assert sup.los_state == (0.0, 0.0)  # (yaw integral, y_int) frozen at their initial values
    (f, g), _ = sup.step(x, 0.05)
    sup.observe_applied((f, g), (f, g))
    assert all(v != 0.0 for v in sup.los_state)


def _cells(title: str) -> list[list[str]]:
    """The rows of the first table after ``title``."""
    block = next(b for b in PAGE.split(title, 1)[1].split("\n\n") if b.startswith("|"))
    return [[c.strip() for c in row.strip("|").split("|")] for row in block.splitlines()[2:]]


def test_docs_los_table(runs):
    rows = {r[0]: r[1:] for r in _cells("### LOS in a cross current")}
    crab = math.asin(0.3 / 1.5)
    for name, r in runs.items():
        tail = _tail(r)
        cells = rows[name]
        mean, rms = float(np.mean(r.y1[tail])), _rms(r.y1[tail])
        err = abs(np.mean(r.beta_hat[tail]) / crab - 1.0)
        f = r.info["faults"]
        expect = [f"{mean:.1e}", f"{rms:.1e}", f"{100 * err:.2f}", str(f["hold"]), str(r.info["frozen"][1])]
        got = [re.sub("−", "-", c) for c in cells]
        assert got == expect, (name, got, expect)
    text = " ".join(PAGE.split())
    assert f"asin(0.3/1.5) = {crab:.4f} rad" in text
    assert f"commands up to {np.abs(runs['ideal'].Gamma).max() / 1000:.0f} kN m in the first" in text
    for name in ("limit", "all"):
        r = runs[name]
        assert r.t[r.Gamma != r.Gamma_applied].max() < 5.0, name
    tail = _tail(runs["noise"])
    assert f"{np.percentile(np.abs(runs['noise'].Gamma[tail]), 99) / 1000:.1f} kN m (99th percentile" in text
    assert "(816) and `all` (776)" in text
    # A 100 N m limit: a limit cycle far off the line.
    tight = auvpath.simulate(SCENARIO, **{"vehicle.Gamma_max": 100.0})
    assert tight.ok and np.mean(np.abs(tight.y1[_tail(tight)])) > 10.0


def test_a_sweep_of_the_realistic_los_scenario_equals_simulate():
    metric = "rms_y1_last_half"
    design = pd.DataFrame({"disturbance.velocity": [[0.0, 0.2], [0.0, 0.4]], "simulation.duration": [20.0] * 2})
    res = sweep.run(SCENARIO, design, metrics=[metric, "final_y1"], progress=False, threads=2, seed=5)
    for i in range(2):
        row = res.table.iloc[i]
        alone = simulate_row(design, i, int(row["seed"]))
        assert row["status"] == "ok"
        assert row[metric] == alone.metrics()[metric]
        assert row["final_y1"] == alone.metrics()["final_y1"]
    assert res.table[metric][0] != res.table[metric][1]


def simulate_row(design: pd.DataFrame, i: int, seed: int) -> auvpath.Result:
    return auvpath.simulate(
        SCENARIO,
        **{
            "simulation.duration": 20.0,
            "disturbance.velocity": design["disturbance.velocity"][i],
            "simulation.seed": seed,
        },
    )
