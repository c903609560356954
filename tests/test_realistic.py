"""Realistic conditions (SPEC section 13, issue 10): the fault policy step by
step (SupervisedController), the scenario keys ([sensors], [faults],
[vehicle] limits, controller.anti_windup, simulation.seed), the realistic
loop's arrays, and every number of docs/realistic.md, cell by cell."""

from __future__ import annotations

import math
from pathlib import Path

import auvpath
import numpy as np
import pytest
from auvpath import _core
from helpers import rejects_override

SIGMA = [0.1, 0.1, 0.01, 0.02, 0.02, 0.005]
PAGE = (Path(__file__).resolve().parents[1] / "docs" / "realistic.md").read_text(encoding="utf-8")


def _dynamic() -> _core.DynamicController:
    return _core.DynamicController(_core.Infante(), _core.Polynomial([0, 0.866, -0.02, 1e-5, 1.5e-6], [0, 0.5, -5e-4, 1e-5, 1e-7]))


def _fly(seconds: float) -> tuple[list[float], tuple[float, float]]:
    """The state and command after ``seconds`` of the plain LS07 loop."""
    plant, ctrl = _core.Infante(), _dynamic()
    state = [-20.0, 30.0, 0.0, 0.5, 0.0, 0.0]
    cmd = (0.0, 0.0)
    for _ in range(round(seconds / 0.01)):
        cmd = ctrl.step(state, 0.01)
        state = list(plant.step(state, cmd, 0.01))
    return state, cmd


# ------------------------------------------------ the fault policy, step by step


def test_hold_stale_and_recovery():
    state, _ = _fly(60.0)
    sup = _core.SupervisedController(_dynamic(), timeout=0.055, gap_limit=0.5, safe_command=(5.0, -1.0))
    assert sup.step(None, 0.01) == ((5.0, -1.0), "hold")  # before any measurement: the safe command
    sup.reset()
    sup.start_from(state, (100.0, 0.0))
    command, status = sup.step(state, 0.01)
    assert status == "ok"
    mu = sup.mu
    bad = list(state)
    bad[4] = math.nan
    statuses = [sup.step(m, 0.01) for m in (None, bad, [math.inf] * 6, None, None, None, None)]
    assert statuses[:5] == [(command, "hold")] * 5
    assert statuses[5:] == [((5.0, -1.0), "stale")] * 2
    assert sup.mu == mu  # the states untouched
    assert sup.counts == {"ok": 1, "hold": 5, "stale": 2, "recovered": 0}
    # 0.08 s gap < gap_limit: ok; then a 0.6 s one: recovered.
    assert sup.step(state, 0.01)[1] == "ok"
    for _ in range(60):
        sup.step(None, 0.01)
    assert sup.step(state, 0.01)[1] == "recovered"


def test_bad_periods_are_config_errors():
    sup = _core.SupervisedController(_dynamic())
    for dt in (0.0, -0.01, math.nan, math.inf):
        with pytest.raises(auvpath.ConfigError) as info:
            sup.step([0.0, 0.0, 0.0, 1.0, 0.0, 0.0], dt)
        assert info.value.key == "dt"
    for kwargs, key in (({"timeout": 0.0}, "timeout"), ({"gap_limit": -1.0}, "gap_limit"), ({"safe_command": (math.nan, 0.0)}, "safe_command")):
        with pytest.raises(auvpath.ConfigError) as info:
            _core.SupervisedController(_dynamic(), **kwargs)
        assert info.value.key == key
    with pytest.raises(TypeError):
        _core.SupervisedController(_core.Infante())  # type: ignore[arg-type]


@pytest.mark.parametrize("name", ["ls07_dropouts", "z21_case1_sensor_noise"])
def test_a_gap_limit_shorter_than_a_tick_is_a_config_error(name):
    """Every measured tick is dt after the last: a gap_limit below dt would
    recover (re-project, reset) at every tick."""
    dt = auvpath.load_scenario(name)["simulation"]["dt"]
    auvpath.load_scenario(name, **{"faults.gap_limit": dt})  # one tick: allowed
    with pytest.raises(auvpath.ConfigError) as info:
        auvpath.load_scenario(name, **{"faults.gap_limit": dt / 2})
    assert info.value.key == "faults.gap_limit"
    assert "simulation.dt" in str(info.value)


def test_bumpless_switch_to_the_robust_controller_in_flight():
    """After 30 s of the dynamic controller the robust one takes over: its
    first command is the applied one (a cold start jumps)."""
    state, applied = _fly(30.0)
    model = _core.Infante(m=_core.Infante().params["m"] * 1.3)
    path = _core.Polynomial([0, 0.866, -0.02, 1e-5, 1.5e-6], [0, 0.5, -5e-4, 1e-5, 1e-7])
    cold = _core.SupervisedController(_core.RobustController(model, path)).step(state, 0.01)[0]
    assert max(abs(a - b) for a, b in zip(cold, applied, strict=True)) > 1.0
    sup = _core.SupervisedController(_core.RobustController(model, path))
    sup.start_from(state, applied)
    first, status = sup.step(state, 0.01)
    assert status == "ok"
    assert first == pytest.approx(applied, rel=1e-9, abs=1e-9)
    with pytest.raises(auvpath.SimulationError):
        sup.start_from([math.nan] * 6, applied)


def test_reset_and_observe_applied():
    state, _ = _fly(10.0)
    path = _core.Polynomial([0, 0.866, -0.02, 1e-5, 1.5e-6], [0, 0.5, -5e-4, 1e-5, 1e-7])
    sup = _core.SupervisedController(_core.RobustController(_core.Infante(), path))
    p0 = sup.p_hat
    cmd, _ = sup.step(state, 0.01)
    adapted = sup.p_hat
    assert adapted != p0
    sup.observe_applied(cmd, (cmd[0], 0.0))  # Γ saturated: this tick's p-hat update undone
    assert sup.p_hat == p0
    sup.reset()
    assert sup.p_hat == p0 and sup.counts["ok"] == 0 and sup.mu == 0.0
    assert _core.SupervisedController(_dynamic()).p_hat is None


# ------------------------------------------------ scenario keys and the realistic loop


def test_absent_keys_use_the_plain_loop_and_a_default_policy_changes_nothing():
    plain = auvpath.simulate("ls07_fig3_6", **{"simulation.duration": 20.0})
    assert "F_applied" not in plain.arrays and "faults" not in plain.info
    policed = auvpath.simulate("ls07_fig3_6", **{"simulation.duration": 20.0, "faults.timeout": 1.0})
    for key, value in plain.arrays.items():
        assert np.array_equal(value, policed.arrays[key]), key
    assert np.array_equal(policed.F, policed.F_applied)
    assert policed.info["faults"] == {"ok": 2001, "hold": 0, "stale": 0, "recovered": 0, "dropouts": 0}
    assert np.all(policed.fault_status == 0.0)


def test_the_seed_makes_a_run_reproducible():
    kw = {"simulation.duration": 10.0, "sensors.noise": SIGMA, "sensors.dropout": 0.1}
    a = auvpath.simulate("ls07_fig3_6", **kw)
    b = auvpath.simulate("ls07_fig3_6", **kw)
    c = auvpath.simulate("ls07_fig3_6", **kw, **{"simulation.seed": 1})
    assert np.array_equal(a.x, b.x) and np.array_equal(a.fault_status, b.fault_status)
    assert not np.array_equal(a.x, c.x)
    # The metrics use the true state: y1 is the truth, y1_measured what the controller saw.
    held = a.fault_status == 1.0
    assert np.all(np.isnan(a.y1_measured[held])) and not np.any(np.isnan(a.y1_measured[~held]))
    assert not np.allclose(a.y1[~held], a.y1_measured[~held])


def test_limits_are_applied_and_recorded():
    r = auvpath.simulate(
        "ls07_fig3_6",
        **{"simulation.duration": 10.0, "vehicle.F_max": 500.0, "vehicle.Gamma_max": 200.0, "vehicle.Gamma_rate_max": 1000.0},
    )
    assert r.ok
    assert np.abs(r.F_applied).max() == 500.0 and np.abs(r.F).max() > 500.0
    assert np.abs(r.Gamma_applied).max() <= 200.0
    assert np.abs(np.diff(r.Gamma_applied)).max() <= 1000.0 * 0.01 * (1 + 1e-12)
    inside = np.abs(r.F) < 500.0
    assert np.array_equal(r.F[inside], r.F_applied[inside])


@pytest.mark.parametrize(
    ("overrides", "key", "fragment"),
    [
        ({"sensors": {"noise": [0.1] * 5}}, "sensors.noise", "expected 6"),
        ({"sensors": {"noise": {"z": 0.1}}}, "sensors.noise", "unknown state"),
        ({"sensors": {"noise": [-0.1] + [0.0] * 5}}, "sensors.noise", "[0, inf)"),
        ({"sensors": {"latency": 65}}, "sensors.latency", "[0, 64]"),
        ({"sensors": {"dropout": 1.5}}, "sensors.dropout", "[0, 1]"),
        ({"faults": {"timeout": 0.0}}, "faults.timeout", "(0, inf)"),
        ({"faults": {"safe_command": [1.0, 2.0, 3.0]}}, "faults.safe_command", "2 numbers"),
        ({"vehicle": {"F_max": -1.0}}, "vehicle.F_max", "(0, inf)"),
        ({"simulation": {"seed": -1}}, "simulation.seed", "[0, 2^64)"),
        ({"controller": {"kind": "kinematic"}, "vehicle": {"Gamma_max": 10.0}}, "vehicle.Gamma_max", "force-driven"),
        ({"controller": {"anti_windup": False}}, "controller.anti_windup", "robust"),
    ],
)
def test_bad_realistic_keys(overrides, key, fragment):
    rejects_override("ls07_fig3_6", overrides, key, fragment)


def test_3d_scenarios_take_3d_sensors():
    # The 3-D noise has the ten 5-DOF states (tests/test_realistic3d.py): a 2-D list is refused.
    rejects_override("z21_case2_practical", {"sensors": {"noise": SIGMA}}, "sensors.noise", "expected 10")
    sc = auvpath.load_scenario("z21_case2_practical", **{"sensors.dropout": 0.1})
    assert sc["sensors.noise"] == [0.0] * 10 and sc["sensors.dropout"] == 0.1
    sc = auvpath.load_scenario("z21_case2_practical", **{"faults.timeout": 2.0})
    assert sc["faults.safe_command"] == [0.0, 0.0, 0.0]


def test_noise_by_state_name_is_the_list():
    sc = auvpath.load_scenario("ls07_fig3_6", **{"sensors.noise": {"y": 0.1, "r": 0.005}})
    assert sc["sensors.noise"] == [0.0, 0.1, 0.0, 0.0, 0.0, 0.005]


# ------------------------------------------------ the page's numbers

NOISE_RUNS = {
    "kinematic": ("ls07_sensor_noise", {"controller.kind": "kinematic"}),
    "dynamic": ("ls07_sensor_noise", {}),
    "robust (exact model)": ("ls07_sensor_noise", {"controller.kind": "robust"}),
    "robust (misestimated, LJ08)": ("lj08_fig7_14_robust", {"sensors.noise": SIGMA}),
    "LOS, PLOS heading": ("ls07_sensor_noise", {"controller.kind": "los", "controller.guidance": "plos"}),
    "LOS, ILOS": ("ls07_sensor_noise", {"controller.kind": "los", "controller.guidance": "ilos"}),
    "LOS, ALOS": ("ls07_sensor_noise", {"controller.kind": "los", "controller.guidance": "alos"}),
}


def _sig(cell: str, value: float) -> bool:
    """``value`` printed as the table ``cell`` (two significant digits: "0.0043", "4.7e−8", "1510")."""
    cell = cell.replace("\u2212", "-")
    if "e" in cell:
        return f"{value:.1e}".replace("e-0", "e-").replace("e+0", "e") == cell
    if "." not in cell:
        return str(round(value)) == cell
    decimals = len(cell.split(".")[1])
    return f"{value:.{decimals}f}" == cell


def _rows(first: str) -> dict[str, list[str]]:
    """The rows of the page's table whose header starts with ``first``, by first cell."""
    lines = PAGE.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(f"| {first}"))
    rows = {}
    for line in lines[start + 2 :]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        rows[cells[0].strip("`")] = cells[1:]
    return rows


def _steady(r: auvpath.Result, key: str = "y1") -> np.ndarray:
    return getattr(r, key)[r.t >= 100.0]


def _rms(a: np.ndarray) -> float:
    return float(np.sqrt(np.nanmean(a**2)))


def test_docs_noise_table():
    rows = _rows("controller | RMS y1")
    assert set(rows) == set(NOISE_RUNS)
    for name, (scenario, overrides) in NOISE_RUNS.items():
        noisy = auvpath.simulate(scenario, **overrides)
        clean = auvpath.simulate(scenario, **{**overrides, "sensors.noise": [0.0] * 6})
        assert noisy.ok and clean.ok, name
        measured = (_rms(_steady(noisy)), float(np.abs(_steady(noisy)).max()), _rms(_steady(noisy, "y1_measured")), _rms(_steady(clean)))
        for cell, value in zip(rows[name], measured, strict=True):
            assert _sig(cell, value), f"{name}: docs {cell}, measured {value:.3g}"


def test_docs_dropout_table():
    rows = _rows("controller | hold ticks")
    assert set(rows) == set(NOISE_RUNS) - {"robust (misestimated, LJ08)"}
    for name, cells in rows.items():
        r = auvpath.simulate("ls07_dropouts", **NOISE_RUNS[name][1])
        assert r.ok, name
        faults = r.info["faults"]
        assert faults["hold"] == faults["dropouts"] == int(cells[0])
        assert faults["stale"] == int(cells[1]) == 0
        assert _sig(cells[2], _rms(_steady(r))), f"{name}: {cells[2]} vs {_rms(_steady(r)):.3g}"
        s1 = float(np.abs(_steady(r, "s1")).max())
        assert _sig(cells[3], s1), f"{name}: {cells[3]} vs {s1:.3g}"
        assert f"{faults['hold']} of {len(r.t)} ticks, {100 * faults['hold'] / len(r.t):.1f} %" in " ".join(PAGE.split())


def test_docs_limits_table():
    rows = _rows("run | anti-windup")
    assert set(rows) == {"ls07_robust_tight_limits", "ls07_robust_tight_limits_unprotected"}
    values = {}
    for name, cells in rows.items():
        r = auvpath.simulate(name)
        assert r.ok
        p0, d0 = r.p_hat[0], r.d_hat[0]
        dp = float(np.max(np.abs((r.p_hat - p0) / p0)))
        dd = float(np.max(np.abs((r.d_hat - d0) / d0)))
        rms = _rms(r.y1[len(r.y1) // 2 :])
        assert cells[0] == ("on" if r.scenario["controller.anti_windup"] else "off")
        assert _sig(cells[1], dp) and _sig(cells[2], dd) and _sig(cells[3], rms), (name, dp, dd, rms)
        assert cells[4] == ", ".join(str(n) for n in r.info["frozen"])
        assert np.abs(r.Gamma_applied).max() == 1000.0 and np.abs(r.Gamma).max() > 1000.0
        values[name] = (dp, dd, rms)
    on, off = values["ls07_robust_tight_limits"], values["ls07_robust_tight_limits_unprotected"]
    text = " ".join(PAGE.split())
    assert f"by up to {100 * off[0]:.0f} % of its initial value ({off[0] / on[0]:.0f}× more" in text
    assert f"by up to {off[1]:.0f} times its initial value ({off[1] / on[1]:.0f}× more)" in text
    assert f"the protected run follows the path {off[2] / on[2]:.0f}× closer" in text
    # The unlimited run's peak torque, as the page says.
    free = auvpath.simulate("lj08_fig7_14_robust")
    assert f"commands Γ up to {np.abs(free.Gamma).max() / 1000:.0f} kN m" in text

