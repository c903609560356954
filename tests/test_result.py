"""Result: named arrays, metrics on hand-made series, npz round trip."""

from __future__ import annotations

import math

import auvpath
import numpy as np
import pytest
from auvpath import Result

DT = 0.01


def series(n: int = 1001, **arrays):
    """Hand-made arrays on t = 0, DT, ..., all other channels zero unless given."""
    t = np.arange(n) * DT
    out = {name: np.zeros(n) for name in auvpath._core.COLUMNS_2D}
    out["t"] = t
    out["vt"] = np.ones(n)
    out["denominator"] = np.full(n, 0.5)
    for name, value in arrays.items():
        out[name] = value(t) if callable(value) else np.asarray(value, dtype=float)
    return out


# -------------------------------------------------------------- container


def test_arrays_as_attributes():
    r = Result(series(11, y1=lambda t: 2 * t))
    assert len(r) == 11
    assert r.y1[-1] == pytest.approx(0.2)
    assert r.t.dtype == np.float64 and r.t.flags.c_contiguous
    assert set(r.arrays) == set(auvpath._core.COLUMNS_2D)
    assert r.ok and r.status == "ok" and r.message == "" and r.scenario is None
    with pytest.raises(AttributeError, match="no array 'nope'"):
        r.nope  # noqa: B018
    assert "y1" in dir(r)


def test_arrays_are_read_only_copies():
    data = series(5)
    r = Result(data)
    data["y1"][0] = 7.0
    assert r.y1[0] == 0.0
    with pytest.raises(ValueError):
        r.y1[0] = 1.0


def test_shape_checks():
    with pytest.raises(ValueError, match="samples"):
        Result({"t": np.zeros(3), "y1": np.zeros(4)})
    with pytest.raises(ValueError, match="samples"):
        Result({"t": np.zeros(3), "q_hat": np.zeros((4, 3))})
    with pytest.raises(ValueError, match="1-D or time-major 2-D"):
        Result({"t": np.zeros((3, 2, 2))})
    assert Result({"t": np.zeros(3), "q_hat": np.zeros((3, 2))}).q_hat.shape == (3, 2)


def test_from_core_separates_series_from_other_output(tmp_path):
    out = {
        **series(4),
        "q_hat": np.arange(12.0).reshape(4, 3),  # a time-major vector history
        "psi_wraps": 2,
        "switches": [3, 1, 0],
        "status": "ok",
        "message": "",
        "fail_step": None,
    }
    r = Result.from_core(out)
    assert r.q_hat.shape == (4, 3) and len(r) == 4
    assert r.info == {"psi_wraps": 2, "switches": [3, 1, 0]}
    assert "psi_wraps" not in r.arrays and "status" not in r.arrays
    assert r.metrics()["psi_wraps"] == 2
    r.to_npz(tmp_path / "r.npz")
    back = Result.from_npz(tmp_path / "r.npz")
    assert back.info == r.info
    np.testing.assert_array_equal(back.q_hat, r.q_hat)


def test_failed_status():
    r = Result(series(3), status="speed_too_low", message="step 2: too slow", fail_step=2)
    assert not r.ok and r.fail_step == 2
    assert "speed_too_low" in repr(r)


def test_repr_names_scenario_and_status():
    r = Result(series(11, y1=lambda t: 0 * t + 0.5), scenario=auvpath.load_scenario("circle_centre"))
    text = repr(r)
    assert "'circle_centre'" in text and "status=ok" in text and "11 samples" in text


# ---------------------------------------------------------------- metrics


def test_settling_time_of_a_known_exponential():
    # |y1| = 2 e^{-t} < 0.1 for t > ln 20 ≈ 2.996 s; |s1| = 0.5 e^{-2t} < 0.1 for t > ln(5)/2 ≈ 0.80 s
    r = Result(series(1001, y1=lambda t: 2 * np.exp(-t), s1=lambda t: -0.5 * np.exp(-2 * t)))
    m = r.metrics(threshold=0.1)
    assert m["settling_time"] == pytest.approx(math.log(20), abs=DT)
    assert m["settling_time"] > math.log(20)
    # a tighter band settles later: 2 e^{-t} < 0.01 for t > ln 200 ≈ 5.30 s
    assert r.metrics(threshold=0.01)["settling_time"] == pytest.approx(math.log(200), abs=DT)


def test_settling_time_is_the_last_entry_into_the_band():
    def y1(t):
        out = 2 * np.exp(-t)
        out[(t > 5.0) & (t < 5.5)] = 0.3  # a late excursion out of the band
        return out

    m = Result(series(1001, y1=y1)).metrics(threshold=0.1)
    assert m["settling_time"] == pytest.approx(5.5, abs=DT)


def test_settling_time_counts_s1_too():
    m = Result(series(1001, y1=lambda t: 0 * t, s1=lambda t: 1.0 - 0.15 * t)).metrics(threshold=0.1)
    # |1 - 0.15 t| < 0.1 for 6 < t < 7.33, then out again: never settles by t = 10
    assert m["settling_time"] is None


def test_settled_from_the_start():
    m = Result(series(101, y1=lambda t: 0.01 + 0 * t)).metrics()
    assert m["settling_time"] == 0.0


def test_never_settles_and_failed_run():
    assert Result(series(1001, y1=lambda t: 1 + 0 * t)).metrics()["settling_time"] is None
    failed = Result(series(101), status="singular_denominator", message="x", fail_step=100)
    assert failed.metrics()["settling_time"] is None  # a truncated run has no "all later samples"
    assert failed.metrics()["status"] == "singular_denominator"


def test_nan_is_outside_the_band():
    y1 = np.zeros(101)
    y1[-1] = np.nan
    assert Result(series(101, y1=y1)).metrics()["settling_time"] is None


def test_rms_of_last_half():
    # 0.3 sin(2 pi t) over whole periods of t in [5, 10]: RMS = 0.3 / sqrt 2; the first half is ignored
    def y1(t):
        return np.where(t < 5.0, 100.0, 0.3 * np.sin(2 * np.pi * t))

    m = Result(series(100_001 // 10, y1=y1)).metrics()
    assert m["rms_y1_last_half"] == pytest.approx(0.3 / math.sqrt(2), rel=1e-3)


def test_finals_peaks_minima():
    n = 1001
    r = Result(
        series(
            n,
            s1=lambda t: 0.1 * t,
            y1=lambda t: -0.2 * t,
            F=lambda t: -5.0 * np.sin(t),
            Gamma=lambda t: 40.0 * np.cos(t),
            vt=lambda t: 1.0 + 0.1 * np.cos(t),
            denominator=lambda t: 0.3 + 0.1 * np.sin(t),
        )
    )
    m = r.metrics()
    assert m["final_s1"] == pytest.approx(1.0)
    assert m["final_y1"] == pytest.approx(-2.0)
    assert m["peak_F"] == pytest.approx(5.0, rel=1e-6)
    assert m["peak_Gamma"] == pytest.approx(40.0)
    assert m["min_vt"] == pytest.approx(0.9, rel=1e-4)
    assert m["min_denominator"] == pytest.approx(0.2, rel=1e-4)
    assert m["vt_positive"] is True and m["denominators_positive"] is True
    assert m["samples"] == n
    assert m["final_u_error"] is None  # no scenario, no u_d
    assert all(isinstance(v, (float, int, bool, str)) or v is None for v in m.values())


def test_positivity_flags():
    bad = Result(series(11, denominator=lambda t: 0.05 - t, vt=lambda t: 0 * t)).metrics()
    assert bad["denominators_positive"] is False and bad["vt_positive"] is False
    nan = Result(series(11, denominator=np.full(11, np.nan))).metrics()
    assert nan["denominators_positive"] is False


def test_final_u_error_uses_the_scenario_u_d():
    sc = auvpath.load_scenario("lj08_fig3_6_a")  # u_d = 2
    r = Result(series(11, u=lambda t: 2.0 + 0.3 + 0 * t), scenario=sc)
    assert r.metrics()["final_u_error"] == pytest.approx(0.3)


def test_empty_result_metrics():
    m = Result(series(0), status="speed_too_low").metrics()
    assert m["samples"] == 0
    assert m["settling_time"] is None and m["final_y1"] is None and m["peak_F"] is None
    assert m["vt_positive"] is False


def test_threshold_must_be_positive():
    with pytest.raises(ValueError):
        Result(series(3)).metrics(threshold=0.0)


# -------------------------------------------------------------------- npz


def test_npz_round_trip(tmp_path):
    sc = auvpath.load_scenario("ls07_fig3_6").with_overrides(**{"controller.k1": 2.0})
    r = Result(
        series(101, y1=lambda t: np.exp(-t)),
        status="non_finite_state",
        message="step 100: bad",
        scenario=sc,
        fail_step=100,
    )
    path = tmp_path / "run.npz"
    r.to_npz(path)
    back = Result.from_npz(path)
    assert back.arrays.keys() == r.arrays.keys()
    for name, values in r.arrays.items():
        np.testing.assert_array_equal(back.arrays[name], values)
    assert (back.status, back.message, back.fail_step) == ("non_finite_state", "step 100: bad", 100)
    assert back.scenario == sc
    assert back.scenario["controller.k1"] == 2.0
    assert back.metrics() == r.metrics()


def test_npz_without_scenario(tmp_path):
    r = Result(series(5))
    r.to_npz(tmp_path / "r.npz")
    back = Result.from_npz(tmp_path / "r.npz")
    assert back.scenario is None and back.ok and len(back) == 5


def test_from_npz_rejects_foreign_files(tmp_path):
    np.savez(tmp_path / "other.npz", a=np.zeros(3))
    with pytest.raises(ValueError, match="not an auvpath result"):
        Result.from_npz(tmp_path / "other.npz")


# ------------------------------------------------------- from the simulator


def test_simulate_returns_a_result():
    r = auvpath.simulate("ls07_fig3_6", **{"simulation.duration": 2.0})
    assert isinstance(r, Result) and r.ok
    assert len(r) == 201
    assert list(r.arrays) == list(auvpath._core.COLUMNS_2D)
    assert r.scenario.name == "ls07_fig3_6" and r.scenario["simulation.duration"] == 2.0
    assert r.t[-1] == pytest.approx(2.0)
    assert (r.x[0], r.y[0], r.u[0]) == (-20.0, 30.0, 0.5)


def test_simulate_accepts_every_source(short_toml):
    from_file = auvpath.simulate(short_toml)
    from_scenario = auvpath.simulate(auvpath.load_scenario(short_toml))
    np.testing.assert_array_equal(from_file.y1, from_scenario.y1)
    from_dict = auvpath.simulate(from_file.scenario.to_dict())
    np.testing.assert_array_equal(from_file.y1, from_dict.y1)


def test_simulate_overrides_change_the_run(short_toml):
    base = auvpath.simulate(short_toml)
    tuned = auvpath.simulate(short_toml, controller={"k1": 3.0})
    assert tuned.scenario["controller.k1"] == 3.0
    assert not np.array_equal(base.psi, tuned.psi)


def test_failed_run_is_not_an_exception(short_toml):
    # v_t = 1e-9 m/s passes validation (not exactly 0) but the controller stops at once
    r = auvpath.simulate(short_toml, initial={"u": 1e-9})
    assert not r.ok
    assert r.status == "speed_too_low"
    assert "speed" in r.message
    assert len(r) < 301
    m = r.metrics()  # still summarises what was recorded
    assert m["status"] == "speed_too_low" and m["samples"] == len(r) and m["settling_time"] is None


def test_simulate_config_error():
    with pytest.raises(auvpath.ConfigError) as info:
        auvpath.simulate("ls07_fig3_6", **{"controller.k5": -1.0})
    assert info.value.key == "controller.k5"


def test_total_variation_and_rms_u_error():
    n = 1001
    sc = auvpath.load_scenario("lj08_fig3_6_a")  # u_d = 2
    square = np.where(np.arange(n) % 2 == 0, 1.0, -1.0)  # alternating +-1: |step| = 2
    r = Result(
        series(n, F=lambda t: 3.0 * t, Gamma=square, u=lambda t: np.where(t < 5.0, 0.0, 2.0 + 0.1 * (-1) ** (t > 7.5))),
        scenario=sc,
    )
    m = r.metrics()
    assert m["tv_F"] == pytest.approx(30.0)  # monotone: the total rise
    assert m["tv_Gamma"] == pytest.approx(2.0 * (n - 1))
    assert m["tv_F_last_half"] == pytest.approx(15.0)
    assert m["tv_Gamma_last_half"] == pytest.approx(2.0 * 500)  # samples 500..1000
    assert m["rms_u_error_last_half"] == pytest.approx(0.1)  # |u - u_d| = 0.1 over t >= 5
    assert m["switches"] is None
    assert Result(series(n, F=lambda t: 3.0 * t)).metrics()["rms_u_error_last_half"] is None  # no u_d


def test_switches_from_info():
    r = Result(series(3), info={"switches": [4, 1, 2]})
    assert r.switches == (4, 1, 2) and r.metrics()["switches"] == 7
    assert Result(series(3)).switches is None
