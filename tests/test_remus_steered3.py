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
    # per actuator (docs/vehicles.md: rudder 0.7 / 7.8 / 10.5 %, stern planes 0.3 / 0.3 / 60.9 %)
    rudder, stern = {"alos": (0.7, 0.3), "fuzzy": (7.8, 0.3), "fsmc": (10.5, 60.9)}[kind]
    assert abs(100.0 * r.sat_delta_r.mean() - rudder) <= 0.05 and abs(100.0 * r.sat_delta_s.mean() - stern) <= 0.05
    assert not r.sat_rpm.any()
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
    # (docs/vehicles.md: 66.6 N, 3.03 N m and 2.16 N m at 1.5 m/s)
    assert round(design["tau_u_max"], 1) == 66.6
    assert round(design["tau_q_max"], 2) == 3.03 and round(design["tau_r_max"], 2) == 2.16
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


LAGS = {"actuators": {"rpm_time_constant": 1.0, "fin_time_constant": 0.1, "fin_rate_limit": 0.5}}


def _lag_row(name: str) -> list[float]:
    prefix = f"| `{name}` | "
    line = next(ln for ln in DOC.read_text(encoding="utf-8").splitlines() if ln.startswith(prefix))
    cells = [c.strip() for c in line[len(prefix) :].split("|") if c.strip()]
    return [float(v) for v in re.findall(r"(\d+\.\d+) m", cells[1])]


@pytest.mark.parametrize(
    "name",
    [f"remus100_table_i_{k}" for k in ("dynamic", "robust", "los")] + [f"remus100_helix_{k}" for k in KINDS],
)
def test_steered_runs_behind_the_lags_give_the_docs_table(name: str) -> None:
    r = auvpath.simulate(name, **LAGS)
    assert r.ok, r.message
    if "ze" in r.arrays:
        t = r.t >= SETTLED
        got = [float(np.abs(r.ye[t]).max()), float(np.abs(r.ze[t]).max())]
    else:
        got = [float(np.abs(r.y1[r.t >= 50.0]).max())]
    doc = _lag_row(name)
    assert len(doc) == len(got)
    for g, d in zip(got, doc, strict=True):
        assert abs(g - d) <= 5e-5 + 1e-12, (name, g, d)


@pytest.mark.parametrize(("kind", "ye"), [("alos", 6.4), ("fuzzy", 4.0), ("fsmc", 4.4)])
def test_on_the_reduced_plant_every_controller_saturates(kind: str, ye: float) -> None:
    # docs/vehicles.md: the Munk moments of the Do & Pan form; rpm and rudder about 99 % saturated
    r = auvpath.simulate(f"remus100_helix_{kind}", **{"vehicle.plant": "reduced"})
    assert r.ok
    assert round(float(np.abs(r.ye[r.t >= SETTLED]).max()), 1) == ye
    assert r.sat_rpm.mean() > 0.98 and r.sat_delta_r.mean() > 0.98
