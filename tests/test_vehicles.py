"""The 6-DOF REMUS 100 from Python: open-loop scenarios, the metrics, the
comparison table of docs/vehicles.md against MSS (checked at the precision it
prints), errors under scenario keys, figures."""

from __future__ import annotations

import math
import re
from pathlib import Path

import auvpath
import numpy as np
import pytest
from auvpath import ConfigError, _core, load_scenario

DOC = Path(__file__).resolve().parents[1] / "docs" / "vehicles.md"
MSS_DIAMETER = {5: 53.07, 10: 32.30, 15: 24.47}
MSS_SPEED = {500: 0.8281, 1000: 1.6642, 1300: 2.1645, 1525: 2.5396}


def _table() -> dict[str, tuple[float, float]]:
    rows = {}
    for line in DOC.read_text(encoding="utf-8").splitlines():
        m = re.match(r"\| (turning diameter|steady speed)(.*?) \| ([\d.]+) m(?:/s)? \| ([\d.]+) m(?:/s)? \|", line)
        if m:
            rows[(m.group(1) + m.group(2)).strip()] = (float(m.group(3)), float(m.group(4)))
    return rows


@pytest.fixture(scope="module")
def turns() -> dict[int, dict]:
    return {
        deg: auvpath.simulate("remus100_turning_circle", **{"controller.delta_r": math.radians(deg)}).metrics()
        for deg in MSS_DIAMETER
    }


def test_turning_circles_match_mss_and_the_docs_table(turns: dict[int, dict]) -> None:
    table = _table()
    for deg, mss in MSS_DIAMETER.items():
        d = turns[deg]["turning_diameter"]
        assert abs(d - mss) / mss <= 0.03, (deg, d)
        doc_mss, doc_ours = table[f"turning diameter, 1525 rpm, δ_r = {deg}°"]
        assert doc_mss == mss
        assert abs(d - doc_ours) <= 0.005, (deg, d, doc_ours)  # printed with 2 decimals


def test_speed_trial_matches_mss_and_the_docs_table() -> None:
    r = auvpath.simulate("remus100_speed_trial")
    assert r.ok and r.dimension == 6
    table = _table()
    for k, (rpm, mss) in enumerate(MSS_SPEED.items()):
        i = int(np.searchsorted(r.t, 100.0 * (k + 1) - 1e-9))
        u = float(r.u[i])
        assert abs(u - mss) / mss <= 0.01, (rpm, u)
        doc_mss, doc_ours = table[f"steady speed, {rpm} rpm"]
        assert doc_mss == mss
        assert abs(u - doc_ours) <= 0.00005, (rpm, u, doc_ours)  # 4 decimals
        assert r.rpm_applied[i] == rpm
    m = r.metrics()
    assert abs(m["steady_speed"] - MSS_SPEED[1525]) / MSS_SPEED[1525] <= 0.01
    assert m["turning_diameter"] is None  # a straight run is no circle
    assert m["saturated_share"] == 0.0


def test_turn_metrics_and_arrays(turns: dict[int, dict]) -> None:
    r = auvpath.simulate("remus100_turning_circle", **{"simulation.duration": 60.0})
    for name in ("phi", "p", "rpm", "delta_r", "delta_s", "delta_r_applied", "speed"):
        assert getattr(r, name).shape == (len(r),)
    assert r.r[-1] > 0  # delta_r > 0 turns to starboard
    assert turns[15]["turning_diameter"] < turns[10]["turning_diameter"] < turns[5]["turning_diameter"]
    assert 0 < turns[10]["max_abs_roll"] < 0.2


def test_saturation_is_plant_side_and_recorded() -> None:
    r = auvpath.simulate(
        "remus100_turning_circle", **{"controller.rpm": 2000.0, "controller.delta_r": 0.6, "simulation.duration": 5.0}
    )
    assert np.all(r.rpm == 2000.0) and np.all(r.rpm_applied == 1525.0)
    assert np.allclose(r.delta_r_applied, math.radians(20.0))
    assert r.metrics()["saturated_share"] == 1.0


def test_time_series_commands_interpolate() -> None:
    r = auvpath.simulate(
        "remus100_speed_trial",
        controller={"t": [0.0, 10.0], "rpm": [0.0, 1000.0], "delta_s": 0.05},
        simulation={"duration": 10.0},
    )
    i = int(np.searchsorted(r.t, 5.0))
    assert r.rpm[i] == pytest.approx(500.0)
    assert np.all(r.delta_s == 0.05)


def test_current_carries_a_vehicle_at_rest() -> None:
    r = auvpath.simulate(
        "remus100_turning_circle",
        vehicle={"current": [0.3, -0.2, 0.0]},
        controller={"rpm": 0.0, "delta_r": 0.0},
        initial={"u": 0.3, "v": -0.2},
        simulation={"duration": 10.0},
    )
    assert r.x[-1] == pytest.approx(3.0, abs=1e-6) and r.y[-1] == pytest.approx(-2.0, abs=1e-6)


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        ({"controller.rpm": [1.0, 2.0]}, "controller.rpm"),
        ({"controller.t": [0.0, 1.0], "controller.rpm": [1.0]}, "controller.rpm"),
        ({"controller.t": [1.0, 0.0], "controller.rpm": [1.0, 2.0]}, "controller.t"),
        ({"vehicle.current": [0.0, float("nan"), 0.0]}, "vehicle.current[1]"),
        ({"initial.theta": 2.0}, "initial.theta"),
        ({"controller.kp": 1.0}, "controller.kp"),
    ],
)
def test_errors_name_the_key(overrides: dict, key: str) -> None:
    with pytest.raises(ConfigError) as e:
        load_scenario("remus100_turning_circle", **overrides)
    assert e.value.key == key, e.value


def test_path_section_is_rejected_with_a_reason() -> None:
    with pytest.raises(ConfigError, match="not a section of open-loop 6-DOF"):
        load_scenario({"vehicle": {"model": "remus100"}, "path": {"kind": "line"}})


def test_pitch_limit_ends_the_run_with_a_status() -> None:
    r = auvpath.simulate(
        "remus100_turning_circle",
        controller={"delta_r": 0.0},
        initial={"u": 0.0, "theta": 1.47, "q": 1.0},
        simulation={"duration": 20.0},
    )
    assert not r.ok and r.status == "pitch_beyond_limit", (r.status, r.message)


def test_binding_matches_the_mass_matrix_of_parameters_md() -> None:
    # PARAMETERS.md lists m = 4/3 pi rho a b^2 = 31.90 kg, but its own rho = 1026 gives
    # 31.93 kg (31.90 is rho = 1025): the diagonal agrees to 0.1 %.
    m = _core.Remus100().mass_matrix()
    for i, expect in enumerate([32.764, 62.194, 62.194, 0.1654, 7.827, 7.815]):
        assert m[i][i] == pytest.approx(expect, rel=1.5e-3)
    assert m[0][4] == pytest.approx(0.638, abs=2e-3) and m[4][0] == m[0][4]


def test_figures(tmp_path: Path) -> None:
    from auvpath.plots import save_figures

    r = auvpath.simulate("remus100_turning_circle", **{"simulation.duration": 20.0})
    paths = save_figures(r, tmp_path, dpi=40)
    assert sorted(p.stem for p in paths) == ["actuators", "attitude", "track", "velocities"]
    fig = r.plot()
    assert len(fig.axes) == 8
    import matplotlib.pyplot as plt

    plt.close("all")


def test_cli_runs_and_validates_a_6dof_scenario(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from auvpath.cli import main

    assert main(["validate", "remus100_speed_trial"]) == 0
    assert "remus100 open loop" in capsys.readouterr().out
    out = tmp_path / "run"
    assert main(["run", "remus100_turning_circle", "--out", str(out), "--set", "simulation.duration=20"]) == 0
    text = capsys.readouterr().out
    assert "steady speed" in text and (out / "result.npz").exists()
