"""Sensors and the fault policy in 3-D scenarios (SPEC section 13, issue 10 item 6):
the realistic loop on the 5-DOF Do & Pan plant with the fuzzy, FSMC and 3-D LOS
controllers, its arrays against the plain loop, the scenario keys, and the 3-D
tables of docs/realistic.md, cell by cell."""

from __future__ import annotations

from pathlib import Path

import auvpath
import numpy as np
import pytest
from auvpath import ConfigError, _core
from helpers import rejects_override

SIGMA3 = [0.1, 0.1, 0.1, 0.01, 0.01, 0.02, 0.02, 0.02, 0.005, 0.005]
PAGE = (Path(__file__).resolve().parents[1] / "docs" / "realistic.md").read_text(encoding="utf-8")

#: One scenario per 3-D controller (the docs tables' rows), with the noise of the tables.
RUNS = {
    "fuzzy (practical)": ("z21_case1_sensor_noise", {}),
    "FSMC": ("z21_case1_a_fsmc", {"sensors.noise": SIGMA3}),
    "ALOS, 0.3 m/s current": ("z21_case1_current_alos", {"sensors.noise": SIGMA3}),
}
SHORT = {"simulation.duration": 10.0}


def _bytes(r: auvpath.Result) -> dict[str, bytes]:
    return {k: v.tobytes() for k, v in r.arrays.items()}


def _rms(a: np.ndarray) -> float:
    return float(np.sqrt(np.nanmean(a**2)))


@pytest.mark.parametrize(
    "scenario",
    [
        "z21_case1_a_practical",
        "z21_case1_a_fsmc",
        "z21_case1_current_alos",
        "z21_case1_current_fuzzy",  # the water-relative velocity from the measurement (here the state)
        "z21_case1_current_fuzzy_ground",
    ],
)
def test_ideal_sensors_give_the_plain_arrays_bit_for_bit(scenario):
    plain = auvpath.simulate(scenario, **SHORT)
    with pytest.raises(KeyError):
        plain.scenario["sensors"]  # absent: the plain loop
    assert "fault_status" not in plain.arrays
    real = auvpath.simulate(scenario, **SHORT, sensors={"noise": [0.0] * 10}, faults={"timeout": 1.0})
    assert real.ok and plain.ok
    extra = set(real.arrays) - set(plain.arrays)
    assert extra == {"fault_status", "xe_measured", "ye_measured", "ze_measured"}
    got = _bytes(real)
    for key, value in _bytes(plain).items():
        assert got[key] == value, key
    # The law saw the true state: its errors are the recorded ones, bit for bit.
    for axis in ("xe", "ye", "ze"):
        assert real.arrays[f"{axis}_measured"].tobytes() == plain.arrays[axis].tobytes()
    assert not real.fault_status.any()
    assert real.info["faults"] == {"ok": len(real.t), "hold": 0, "stale": 0, "recovered": 0, "dropouts": 0}
    # Negative control: noise changes the run, and the seed is the one of the scenario.
    noisy = auvpath.simulate(scenario, **SHORT, sensors={"noise": {"y": 0.1}})
    assert noisy.y.tobytes() != plain.y.tobytes()
    again = auvpath.simulate(scenario, **SHORT, sensors={"noise": {"y": 0.1}})
    other = auvpath.simulate(scenario, **SHORT, **{"sensors.noise": {"y": 0.1}, "simulation.seed": 1})
    assert _bytes(again) == _bytes(noisy)
    assert other.y.tobytes() != noisy.y.tobytes()


def test_the_controller_sees_the_measurement_metrics_the_true_state():
    # Z21 Case 1: the line y = 5 m, z = 50 m along x, so the true cross-track and
    # depth errors are y - 5 and z - 50 up to the frame's signs.
    r = auvpath.simulate("z21_case1_sensor_noise", **SHORT)
    assert r.ok
    np.testing.assert_allclose(np.abs(r.ye), np.abs(r.y - 5.0), atol=1e-9)
    np.testing.assert_allclose(np.abs(r.ze), np.abs(r.z - 50.0), atol=1e-9)
    # What the controller computed differs by the position noise (sigma = 0.1 m on
    # y and z): RMS of the difference within 4 standard errors of 0.1 (201 ticks).
    for axis in ("ye", "ze"):
        seen = r.arrays[f"{axis}_measured"] - r.arrays[axis]
        assert abs(_rms(seen) - 0.1) < 4 * 0.1 / np.sqrt(2 * len(seen)), (axis, _rms(seen))
    # Metrics are those of the true state.
    m = r.metrics_3d()
    assert m["final_ye"] == r.ye[-1] != r.ye_measured[-1]
    assert m["final_ze"] == r.ze[-1] != r.ze_measured[-1]


def test_noisy_z21_case1_stays_bounded():
    r = auvpath.simulate("z21_case1_sensor_noise")
    assert r.ok and len(r.t) == 2001
    steady = r.t >= 20.0
    rms_ye = _rms(r.ye[steady])
    assert 0.02 < rms_ye < 0.1, rms_ye  # the docs table: 0.048 m
    assert np.abs(r.ye[steady]).max() < 0.3
    assert np.abs(r.ze[steady]).max() < 0.3


@pytest.mark.parametrize("name", list(RUNS))
def test_ten_percent_dropouts_hold_and_never_stop(name):
    scenario, overrides = RUNS[name]
    r = auvpath.simulate(scenario, **{**overrides, **SHORT, "sensors.noise": [0.0] * 10, "sensors.dropout": 0.1})
    assert r.ok, r.message
    f = r.info["faults"]
    assert f["hold"] == f["dropouts"] > 0 and f["stale"] == 0 and f["recovered"] == 0
    assert f["ok"] + f["hold"] == len(r.t)
    held = r.fault_status == 1
    assert held.sum() == f["hold"]
    assert 0.05 < f["hold"] / len(r.t) < 0.15
    # The law did not run on a held tick: no measured errors there, and the
    # held command is the previous one.
    assert np.isnan(r.ye_measured[held]).all() and not np.isnan(r.ye_measured[~held]).any()
    k = np.flatnonzero(held[1:]) + 1
    for ch in ("tau_u", "tau_q", "tau_r"):
        assert (r.arrays[ch][k] == r.arrays[ch][k - 1]).all()


def test_stale_sends_the_safe_command_and_latency_delays():
    safe = [10.0, 0.0, 0.0]
    r = auvpath.simulate(
        "z21_case1_a_practical",
        **{"simulation.duration": 3.0, "sensors.dropout": 1.0, "faults.safe_command": safe, "faults.timeout": 1.0},
    )
    assert r.ok, r.message
    stale = r.fault_status == 2
    # A tick holds while the gap (the dt of the ticks without a measurement,
    # this one's included, summed in floating point) is within the 1 s timeout:
    # 19 ticks at dt = 0.05 s (twenty 0.05 sum to 1.0000000000000002 > 1).
    gap, holds = 0.0, 0
    while (gap := gap + 0.05) <= 1.0:
        holds += 1
    assert holds == 19
    assert r.info["faults"]["hold"] == holds and stale.sum() == len(r.t) - holds
    assert (r.tau_u[stale] == 10.0).all() and (r.tau_q[stale] == 0.0).all()
    # Before the first valid measurement the held command is the safe one too.
    assert (r.tau_u[~stale] == 10.0).all()
    plain = auvpath.simulate("z21_case1_a_practical", **SHORT)
    late = auvpath.simulate("z21_case1_a_practical", **SHORT, **{"sensors.latency": 3})
    assert late.ok and late.y.tobytes() != plain.y.tobytes()


def test_bad_keys_name_themselves():
    rejects_override("z21_case1_sensor_noise", {"sensors.noise": {"zz": 1.0}}, "sensors.noise", "zz", "theta")
    rejects_override("z21_case1_sensor_noise", {"sensors.noise": [0.1] * 6}, "sensors.noise", "expected 10")
    rejects_override("z21_case1_sensor_noise", {"sensors.noise": {"q": -1.0}}, "sensors.noise", "q = -1.0")
    rejects_override("z21_case1_sensor_noise", {"sensors.dropout": 1.5}, "sensors.dropout", "[0, 1]")
    rejects_override("z21_case1_sensor_noise", {"sensors.latency": 65}, "sensors.latency", "64")
    rejects_override("z21_case1_sensor_noise", {"faults.safe_command": [0.0, 0.0]}, "faults.safe_command", "3")
    rejects_override("z21_case1_sensor_noise", {"faults.gap_limit": 0.0}, "faults.gap_limit")
    rejects_override("z21_case1_sensor_noise", {"sensors.jitter": 1.0}, "sensors.jitter")
    # The binding checks the same ranges (its own key names).
    built = auvpath.load_scenario("z21_case1_a_practical").build()
    args = (built.plant, built.controller, built.initial, 0.05, 1.0)
    with pytest.raises(ConfigError) as e:
        _core.simulate_3d_realistic(*args, sensors=([-1.0] + [0.0] * 9, 0, 0.0))
    assert e.value.key == "noise"
    with pytest.raises(ConfigError) as e:
        _core.simulate_3d_realistic(*args, faults=(1.0, 0.5, [float("nan"), 0.0, 0.0]))
    assert e.value.key == "safe_command"


#: Z21 Case 2's helix from a start 2 m off it, heading along it at 4 m/s (the
#: scenario's own start pitches 45 degrees, too far for a dropout study).
ON_HELIX = {
    "initial.x": 82.0,
    "initial.y": -2.0,
    "initial.z": 51.0,
    "initial.theta": 0.0,
    "initial.psi": 1.6,
    "initial.u": 4.0,
}


def test_gaps_reinitialise_the_3d_target_at_the_foot_of_the_normal():
    # The fuzzy controller on the helix with 30 % dropouts and a gap limit of
    # 0.12 s: a valid tick after two or more dropped ones (a gap of 0.15 s or
    # more) recovers.
    over = {**ON_HELIX, "simulation.duration": 60.0, "sensors.dropout": 0.3, "faults.timeout": 10.0}
    r = auvpath.simulate("z21_case2_practical", **over, **{"faults.gap_limit": 0.12})
    assert r.ok, r.message
    rec = np.flatnonzero(r.fault_status == 3)
    assert len(rec) == r.info["faults"]["recovered"] > 20
    assert (r.fault_status[rec - 1] == 1).all() and (r.fault_status[rec - 2] == 1).all()
    # The recovered tick's target is the foot of the normal from the vehicle:
    # the law's along-track error vanishes (no noise: the measured errors are
    # the true ones) ...
    assert np.abs(r.xe_measured[rec]).max() < 1e-9
    assert np.abs(r.xe[rec]).max() < 1e-9
    # ... to which the target jumped from where the held ticks left it (it
    # does not advance while ticks are held; the vehicle went on).
    assert (r.varpi[rec - 1] == r.varpi[rec - 2]).all()
    assert (r.varpi[rec] != r.varpi[rec - 1]).all()
    assert np.median(r.varpi[rec] - r.varpi[rec - 1]) > 0.01
    # The path errors stay bounded.
    late = r.t >= 20.0
    assert np.abs(r.ye[late]).max() < 0.5 and np.abs(r.ze[late]).max() < 0.5
    # Negative control: the same run never recovering (the states advanced
    # over each gap instead). On the same ticks the target is not at the foot
    # of the normal, and the run stops at the pitch limit.
    n = auvpath.simulate("z21_case2_practical", **over, **{"faults.gap_limit": 1e9})
    assert n.info["faults"]["recovered"] == 0
    same = rec[rec < len(n.t)]
    assert len(same) > 5
    assert np.median(np.abs(n.xe_measured[same])) > 0.1
    assert not n.ok and "pitch" in n.message


def test_a_short_gap_limit_costs_the_3d_alos_its_integrators():
    # docs/realistic.md: 50 % dropouts, gap_limit 0.12 s on the helix in a
    # current: 142 recoveries in 60 s, each restarting the autopilots'
    # integrals; largest |ye| over the last 20 s 1.3 m against 0.90 m.
    over = {**ON_HELIX, "simulation.duration": 60.0, "sensors.dropout": 0.5, "faults.timeout": 10.0}
    r = auvpath.simulate("z21_case2_current_alos", **over, **{"faults.gap_limit": 0.12})
    n = auvpath.simulate("z21_case2_current_alos", **over, **{"faults.gap_limit": 1e9})
    assert r.ok and n.ok
    assert r.info["faults"]["recovered"] == 142 and n.info["faults"]["recovered"] == 0
    late = r.t >= 40.0
    assert f"{np.abs(r.ye[late]).max():.1f}" == "1.3"
    assert f"{np.abs(n.ye[late]).max():.2f}" == "0.90"
    page = " ".join(PAGE.split())
    for text in ("(142 recoveries in 60 s)", "0.90 m (never recovering) to 1.3 m"):
        assert text in page, text


# ------------------------------------------------ the tables of docs/realistic.md


def _rows(first: str) -> dict[str, list[str]]:
    lines = PAGE.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(f"| {first}"))
    rows = {}
    for line in lines[start + 2 :]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        rows[cells[0]] = cells[1:]
    return rows


def _sig(cell: str, value: float) -> bool:
    """``value`` printed as the table ``cell`` (two significant digits: "0.048", "2001")."""
    if "." not in cell:
        return str(round(value)) == cell
    return f"{value:.{len(cell.split('.')[1])}f}" == cell


def test_docs_noise_table_3d():
    rows = _rows("3-D controller | RMS ye")
    assert set(rows) == set(RUNS)
    for name, (scenario, overrides) in RUNS.items():
        noisy = auvpath.simulate(scenario, **overrides)
        clean = auvpath.simulate(scenario, **{**overrides, "sensors.noise": [0.0] * 10})
        assert noisy.ok and clean.ok, name
        m = noisy.t >= 20.0
        measured = (
            _rms(noisy.ye[m]),
            float(np.abs(noisy.ye[m]).max()),
            _rms(noisy.ze[m]),
            _rms(noisy.ye_measured[m]),
            _rms(clean.ye[m]),
        )
        for cell, value in zip(rows[name], measured, strict=True):
            assert _sig(cell, value), f"{name}: docs {cell}, measured {value:.3g}"


def test_docs_dropout_table_3d():
    rows = _rows("3-D controller | ticks")
    assert set(rows) == set(RUNS)
    for name, (scenario, overrides) in RUNS.items():
        r = auvpath.simulate(scenario, **{**overrides, "sensors.noise": [0.0] * 10, "sensors.dropout": 0.1})
        assert r.ok, name
        f = r.info["faults"]
        m = r.t >= 20.0
        measured = (len(r.t), f["hold"], f["stale"], _rms(r.ye[m]), _rms(r.ze[m]))
        for cell, value in zip(rows[name], measured, strict=True):
            assert _sig(cell, value), f"{name}: docs {cell}, measured {value:.3g}"
        assert f["hold"] == f["dropouts"]
