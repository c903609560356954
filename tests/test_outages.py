"""Scheduled sensor outages (``[sensors] outages``, SPEC section 13): the ticks
with t in a window have no measurement, and the fault policy does with them
what it does with any gap — hold, then the safe command after ``timeout``, a
recovery on the first measurement after more than ``gap_limit`` — while the
random stream of the other ticks is untouched. The numbers of
docs/realistic.md's "Scheduled outages" section are asserted here."""

from __future__ import annotations

from pathlib import Path

import auvpath
import numpy as np
import pytest
from auvpath import ConfigError

PAGE = " ".join((Path(__file__).resolve().parents[1] / "docs" / "realistic.md").read_text(encoding="utf-8").split())
HOLD, STALE, RECOVERED = 1, 2, 3


@pytest.fixture(scope="module")
def run() -> auvpath.Result:
    r = auvpath.simulate("ls07_outage")
    assert r.ok, r.message
    return r


def test_the_windows_are_the_ticks_without_a_measurement(run):
    t, status = run.t, run.arrays["fault_status"]
    windows = run.scenario["sensors.outages"]
    inside = np.zeros(len(t), dtype=bool)
    for start, end in windows:
        inside |= (t >= start) & (t < end)
    assert inside.sum() == 230  # 200 ticks of 60-62 s, 30 of 90-90.3 s at dt = 0.01 s
    assert ((status == HOLD) | (status == STALE))[inside].all()
    assert not ((status == HOLD) | (status == STALE))[~inside].any()
    f = run.info["faults"]
    assert (f["dropouts"], f["hold"], f["stale"], f["recovered"]) == (230, 129, 101, 1)
    assert np.isnan(run.arrays["y1_measured"][inside]).all()


def test_the_long_outage_holds_then_goes_stale_then_recovers_at_the_foot_of_the_normal(run):
    t, status, s1 = run.t, run.arrays["fault_status"], run.s1
    long = (t >= 60.0) & (t < 62.0)
    # timeout = 1 s: held while the gap is at most 1 s, the safe command after.
    held, stale = t[long & (status == HOLD)], t[long & (status == STALE)]
    assert held.max() < stale.min() and stale.min() - 60.0 == pytest.approx(1.0, abs=0.011)
    assert (len(held), len(stale)) == (99, 101) and "(99 ticks), then the safe command" in PAGE
    # "settled by 30 s": the same run without outages.
    assert auvpath.simulate("ls07_fig3_6").metrics()["settling_time"] < 30.0 and "settled by 30 s" in PAGE
    assert np.all(run.F[long & (status == STALE)] == 0.0) and np.all(run.Gamma[long & (status == STALE)] == 0.0)
    # The target waits while the vehicle goes on: the true s1 grows to about u x 2 s ...
    peak = float(np.abs(s1[long]).max())
    # ... and the first measurement after the gap (62.00 s) re-initialises the target.
    (k,) = np.flatnonzero(status == RECOVERED)
    assert t[k] == pytest.approx(62.0) and abs(s1[k]) < 1e-9 and "below 1e−9 m on that tick" in PAGE
    after = t >= 60.0
    print(
        f"outage: peak |s1| {peak:.2f} m, |s1| at the recovered tick {abs(s1[k]):.1e} m, max |y1| {np.abs(run.y1[after]).max():.4f} m"
    )
    assert round(peak, 2) == 1.98 and "s1 grows to 1.98 m" in PAGE
    assert float(np.abs(run.y1[after]).max()) < 0.011 and "|y1| stays below 0.011 m" in PAGE


def test_the_short_outage_is_held_and_the_states_advance_over_the_gap(run):
    t, status, s1 = run.t, run.arrays["fault_status"], run.s1
    short = (t >= 90.0) & (t < 90.3)
    assert (status[short] == HOLD).all()  # 0.3 s < gap_limit = 0.5 s: no recovery
    k = int(np.flatnonzero(short)[-1]) + 1  # the first tick after it runs the law on the whole gap
    assert status[k] == 0 and round(float(s1[k]), 2) == 0.30  # the vehicle went on 0.3 m
    # That tick advances the target over the whole gap (30 held ticks and its own, 0.31 s)
    # with its s-dot = v_t cos(psi_e) + k2 s1 held: the target moves (1 + 0.30) x 0.31 m
    # while the vehicle moves v_t dt, and s1 overshoots by about k2 s1 x gap.
    k2, dt, gap = run.scenario["controller.k2"], 0.01, 0.31
    sdot = run.vt[k] * np.cos(run.psi_e[k]) + k2 * s1[k]
    predicted = s1[k] + run.vt[k] * dt - sdot * gap
    print(f"short outage: s1 {s1[k]:.4f} m -> {s1[k + 1]:.4f} m (predicted {predicted:.4f} m)")
    assert abs(s1[k + 1] - predicted) < 1e-3 and round(float(s1[k + 1]), 3) == -0.093
    assert "s1 goes from 0.30 m to −0.093 m" in PAGE
    assert np.abs(s1[t >= 95.0]).max() < 1e-3  # and is back on the target within 5 s


def test_an_outage_changes_no_other_tick_of_the_random_stream():
    over = {"sensors.noise": [0.1, 0.1, 0.01, 0.02, 0.02, 0.005], "sensors.dropout": 0.1, "simulation.duration": 20.0}
    plain = auvpath.simulate("ls07_dropouts", **over)
    out = auvpath.simulate("ls07_dropouts", **over, **{"sensors.outages": [[5.0, 5.5]]})
    t = plain.t
    before = t < 5.0  # until the outage both runs are the same run
    np.testing.assert_array_equal(out.arrays["y1_measured"][before], plain.arrays["y1_measured"][before])
    # The dropped ticks are the plain run's plus the window's.
    dropped = lambda r: np.isnan(r.arrays["y1_measured"])
    window = (t >= 5.0) & (t < 5.5)
    np.testing.assert_array_equal(dropped(out), dropped(plain) | window)


def test_a_3d_run_takes_outages_too():
    r = auvpath.simulate("z21_case1_a_practical", **{"sensors.outages": [[10.0, 11.5]], "simulation.duration": 20.0})
    assert r.ok, r.message
    status, t = r.arrays["fault_status"], r.t
    window = (t >= 10.0) & (t < 11.5)
    assert (status[window] != 0).all() and (status[~window] != RECOVERED).sum() == len(t) - window.sum() - 1
    assert r.info["faults"]["dropouts"] == window.sum() and r.info["faults"]["recovered"] == 1


@pytest.mark.parametrize(
    "value, message",
    [
        ([[5.0, 3.0]], "sensors.outages[0] = [5.0, 3.0]: out of range, allowed 0 <= start < end (s)"),
        ([[-1.0, 2.0]], "sensors.outages[0] = [-1.0, 2.0]: out of range, allowed 0 <= start < end (s)"),
        ([[1.0, 2.0, 3.0]], "sensors.outages[0]: has 3 entries, expected a window [start, end] (s)"),
        ([[0.0, 1.0]] * 9, "sensors.outages: has 9 windows, allowed at most 8"),
        ([[0.0, float("nan")]], "sensors.outages[0][1] = nan: not a number, expected a number (inf allowed)"),
    ],
)
def test_bad_windows_name_the_key_and_the_range(value, message):
    with pytest.raises(ConfigError) as info:
        auvpath.load_scenario("ls07_fig3_6", **{"sensors.outages": value})
    assert str(info.value) == message
    assert info.value.key.startswith("sensors.outages")


def test_an_endless_outage_goes_stale_for_good():
    r = auvpath.simulate("ls07_outage", **{"sensors.outages": [[60.0, float("inf")]], "simulation.duration": 70.0})
    assert r.ok
    status = r.arrays["fault_status"][r.t >= 61.01]
    assert (status == STALE).all()
