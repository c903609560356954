"""The REMUS 100 steered in 3-D by the 5-DOF controllers from Python (``vehicle.model =
"remus100"`` with ``controller.kind`` fuzzy, fsmc, or los on a 3-D path): the bundled helix
scenarios converge (path errors after settling, against docs/vehicles.md's table at its
precision), the recorded allocation is consistent, ``saturated_share`` counts the
allocation's clamps, a swept run equals ``simulate()``, errors name their keys."""

from __future__ import annotations

import math
import re
from pathlib import Path

import auvpath
import numpy as np
import pytest
from auvpath import ConfigError, _core, load_scenario

DOC = Path(__file__).resolve().parents[1] / "docs" / "vehicles.md"
KINDS = ("alos", "fuzzy", "fsmc")
DOC_NAME = {"alos": "ALOS", "fuzzy": "fuzzy", "fsmc": "FSMC"}
U_D, SETTLED = 1.5, 120.0


def _doc_row(kind: str) -> list[float]:
    prefix = f"| {DOC_NAME[kind]} (3-D) | 6-DOF | "
    line = next(ln for ln in DOC.read_text(encoding="utf-8").splitlines() if ln.startswith(prefix))
    cells = [c.strip() for c in line[len(prefix) :].split("|") if c.strip()]
    return [float(re.sub(r" (m/s|m|%)$", "", c)) for c in cells[:5]]


def _stats(r: auvpath.Result) -> list[float]:
    t = r.t >= SETTLED
    return [
        float(np.abs(r.ye[t]).max()),
        float(np.abs(r.ze[t]).max()),
        float(np.abs(r.xe[t]).max()),
        float(np.abs(r.u[t] - U_D).max()),
        100.0 * r.metrics()["saturated_share"],
    ]


@pytest.mark.parametrize("kind", KINDS)
def test_each_3d_controller_converges_on_the_remus(kind: str) -> None:
    r = auvpath.simulate(f"remus100_helix_{kind}")
    assert r.ok, r.message
    assert len(r) == 10001
    got = _stats(r)
    # converged: the path errors after 120 s are centimetres (decimetres for the SMC)
    assert got[0] < (0.2 if kind == "fsmc" else 0.05) and got[1] < 0.1 and got[2] < 0.05 and got[3] < 0.01, got
    for i, (g, d) in enumerate(zip(got, _doc_row(kind), strict=True)):
        tol = 0.05 if i == 4 else 5e-5  # 4 decimals, the percentage 1
        assert abs(g - d) <= tol + 1e-12, (kind, i, g, d)
    # started 3 m above and 5 m outside: the errors were large at first
    assert np.abs(r.ye[:100]).max() > 1.0 or np.abs(r.ze[:100]).max() > 1.0
    # roll is left to the passive stability: small, recorded
    assert 0.0 < np.abs(r.phi).max() < 0.05 and np.all(np.isfinite(r.p))


def test_recorded_allocation_is_consistent() -> None:
    r = auvpath.simulate("remus100_helix_fuzzy")
    v = _core.Remus100()
    for name, limit in (("rpm", 1525.0), ("delta_r", math.radians(20.0)), ("delta_s", math.radians(20.0))):
        sat = r.arrays[f"sat_{name}"].astype(bool)
        cmd = r.arrays[name]
        assert np.all(np.abs(cmd) <= limit + 1e-12)
        assert np.all(np.abs(cmd[sat]) == limit)  # clamped exactly at the limit
        assert np.array_equal(cmd, r.arrays[f"{name}_applied"])  # static actuators
    # unsaturated ticks: the achieved forces are the demand
    free = ~(r.sat_rpm.astype(bool) | r.sat_delta_r.astype(bool) | r.sat_delta_s.astype(bool))
    assert free.mean() > 0.5
    for ch in ("tau_u", "tau_q", "tau_r"):
        a, d = r.arrays[f"{ch}_achieved"][free], r.arrays[ch][free]
        assert np.all(np.abs(a - d) <= 1e-12 * np.maximum(1.0, np.abs(d))), ch
    # saturated_share counts the allocation's clamps (command == applied here)
    assert r.metrics()["saturated_share"] == float(np.mean(~free))
    assert v.params()["fins"]["delta_max"] == pytest.approx(math.radians(20.0))


def test_the_design_model_is_the_reduction() -> None:
    sc = load_scenario("remus100_helix_alos")
    design = dict(_core.remus100_do_pan_params(_core.Remus100(), U_D))
    assert {k: v for k, v in sc["controller.model"].items() if k != "model"} == design
    # the input limits are the actuators' at u_d: thrust at 1525 rpm, fins at 20 deg
    assert 60.0 < design["tau_u_max"] < 70.0 and 2.5 < design["tau_q_max"] < 3.5 and 2.0 < design["tau_r_max"] < 2.5
    # a 2-D path keeps the 2-D LOS controller
    assert load_scenario("remus100_table_i_los")["controller"]["kind"] == "los"
    assert "lookahead" in load_scenario("remus100_table_i_los")["controller"]


def test_the_reduced_plant_holds_roll_at_zero() -> None:
    r = auvpath.simulate("remus100_helix_alos", **{"vehicle.plant": "reduced", "simulation.duration": 20.0})
    assert r.ok and np.all(r.phi == 0.0) and np.all(r.p == 0.0)
    assert np.abs(r.theta).max() > 0.01  # pitch is a state of the reduction


def test_actuator_dynamics_behind_a_3d_controller() -> None:
    lag = {"actuators": {"rpm_time_constant": 1.0, "fin_time_constant": 0.1, "fin_rate_limit": 0.5}}
    r = auvpath.simulate("remus100_helix_alos", **lag)
    assert r.ok
    # the positions follow the commands with the lag and within the rate limit
    assert not np.array_equal(r.delta_r, r.delta_r_applied)
    assert np.abs(np.diff(r.delta_r_applied)).max() <= 0.5 * 0.02 + 1e-12
    assert np.abs(r.ye[r.t >= SETTLED]).max() < 0.1  # still converges
    with pytest.raises(ConfigError) as e:
        auvpath.simulate("remus100_helix_alos", **lag, **{"vehicle.plant": "reduced"})
    assert e.value.key == "actuators"


@pytest.mark.parametrize(
    ("overrides", "key", "text"),
    [
        ({"controller.u_d": -1.0}, "controller.u_d", "> 0"),
        ({"autopilot": {"depth": 10.0}}, "autopilot", "pitch moment"),
        ({"disturbance": {"kind": "none"}}, "disturbance", "vehicle.current"),
        ({"vehicle.plant": "rich"}, "vehicle.plant", "six_dof"),
    ],
)
def test_bad_input_names_the_key(overrides: dict, key: str, text: str) -> None:
    with pytest.raises(ConfigError) as e:
        auvpath.simulate("remus100_helix_alos", **overrides)
    assert e.value.key == key, e.value
    assert text in str(e.value)


def test_a_swept_steered3_run_equals_simulate() -> None:
    from auvpath import sweep

    design = {
        "vehicle.plant": ["six_dof", "reduced"],
        "controller.k_psi": [3.0, 2.0],
        "simulation.duration": [10.0] * 2,
    }
    record = ["ye", "z", "delta_s", "sat_delta_s"]
    res = sweep.run("remus100_helix_alos", design, record=record, progress=False, threads=1)
    for i in range(2):
        alone = auvpath.simulate(
            "remus100_helix_alos",
            **{k: v[i] for k, v in design.items()},
        )
        assert res.table.iloc[i]["status"] == "ok"
        for key in record:
            assert np.array_equal(res.traces[key].values[i], alone.arrays[key]), key
    assert not np.array_equal(res.traces["ye"].values[0], res.traces["ye"].values[1])
