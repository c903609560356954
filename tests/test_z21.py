"""The 3-D part (Z21): the bundled scenarios and the issue's numbers, the
paper configuration's reported failure, step() loop == simulate(), saturation
(commanded vs applied), bad input, compare and the command line."""

from __future__ import annotations

import json
import math

import auvpath
import numpy as np
import pytest
from auvpath import ConfigError, Result, Scenario, _core, load_scenario
from auvpath.cli import main
from helpers import rejects, rejects_override

CASE1 = [f"z21_case1_{s}_practical" for s in "abcd"]
PRACTICAL = [*CASE1, "z21_case2_practical"]
OTHER_FUZZY = ["z21_case2_practical_si", "z21_case2_mismatched_practical"]
PAPER = ["z21_case1_a_paper", "z21_case2_paper"]
FSMC = ["z21_case1_a_fsmc", "z21_case2_fsmc"]
#: Issue 9: the Z21 cases in an ocean current, fuzzy against 3-D ALOS (tests/test_los3.py, test_docs_los.py).
CURRENT = [f"z21_case{c}_current_{k}" for c in (1, 2) for k in ("fuzzy", "alos")] + ["z21_case1_current_fuzzy_ground"]
#: Issue 10: Z21 Case 1 with sensor noise (tests/test_realistic3d.py).
REALISTIC = ["z21_case1_sensor_noise"]
BUNDLED_3D = sorted(n for n in auvpath.bundled_scenarios() if n.startswith("z21_"))
LIMITS = ("tau_u_max", "tau_q_max", "tau_r_max")
CHANNELS = ("tau_u", "tau_q", "tau_r")
ONSET = 100.0  # Z21 Case 2: the sudden disturbance acts on 100-105 s
FIGURES_3D = ["trajectory3d.png", "projections.png", "errors3d.png", "velocities.png", "controls.png", "adaptive.png"]

_CACHE: dict[tuple[str, float | None], Result] = {}


def run(name: str, dt: float | None = None) -> Result:
    """simulate(name) (at ``dt`` if given), once per test session."""
    key = (name, dt)
    if key not in _CACHE:
        _CACHE[key] = auvpath.simulate(name, **({} if dt is None else {"simulation.dt": dt}))
    return _CACHE[key]


# ------------------------------------------------------------------ bundled


def test_bundled_3d_set():
    assert set(BUNDLED_3D) == {*PRACTICAL, *OTHER_FUZZY, *PAPER, *FSMC, *CURRENT, *REALISTIC}
    for name in BUNDLED_3D:
        assert load_scenario(name).dimension == 3
    assert load_scenario("ls07_fig3_6").dimension == 2


@pytest.mark.parametrize("name", BUNDLED_3D)
def test_every_3d_scenario_loads_round_trips_and_runs(name):
    sc = load_scenario(name)
    assert sc.name == name and len(sc.description) > 100
    assert Scenario(sc.to_dict()) == sc  # the normalised configuration is itself a scenario
    result = run(name)
    assert result.dimension == 3 and result.scenario == sc
    if name in PAPER:
        assert not result.ok
        return
    assert result.ok, result.message
    assert len(result) == round(sc["simulation.duration"] / sc["simulation.dt"]) + 1
    own = {"fuzzy": {"D_hat"}, "fsmc": {"rho"}, "los": {"psi_d", "theta_d", "beta_hat", "alpha_hat"}}
    assert set(result.arrays) >= {*_core.COLUMNS_3D, *own[sc["controller.kind"]]}


def test_case_set_ups():
    c1 = load_scenario("z21_case1_c_practical").to_dict()
    assert c1["path"] == {"kind": "line3d", "start": [0.0, 5.0, 50.0], "direction": [1.0, 0.0, 0.0]}
    assert c1["disturbance"] == {"kind": "z21", "sudden": False}
    init = c1["initial"]
    assert [init[k] for k in ("x", "y", "z", "theta", "psi", "u", "v", "w", "q", "r")] == [
        9,
        0,
        44,
        0,
        0,
        3,
        0,
        0,
        0,
        0,
    ]
    assert init["varpi"] == init["x"]  # varpi0 = x0
    assert c1["controller"]["u_d"] == 4.0 and c1["simulation"]["dt"] == 0.05
    starts = {n: [load_scenario(n)[f"initial.{k}"] for k in "xyz"] for n in CASE1}
    assert list(starts.values()) == [[10, 10, 55], [11, 11, 45], [9, 0, 44], [8, -1, 56]]
    c2 = load_scenario("z21_case2_practical").to_dict()
    assert c2["path"] == {"kind": "helix", "radius": 80.0, "c": 0.2618, "z0": 50.0, "dz": 0.5, "center": [0.0, 0.0]}
    assert c2["disturbance"] == {"kind": "z21", "sudden": True}
    assert c2["initial"]["theta"] == pytest.approx(-math.pi / 4) and c2["initial"]["psi"] == pytest.approx(
        0.75 * math.pi
    )
    assert c2["initial"]["varpi"] == 0.0 and c2["simulation"]["duration"] == 200.0
    for name in FSMC:
        sc = load_scenario(name)
        assert sc["controller.kind"] == "fsmc" and sc["simulation.dt"] == 0.01
        assert "0.05" in sc.description and "pitch" in sc.description
    for name in PAPER:
        sc = load_scenario(name)
        assert sc["controller.config"] == "paper" and sc.description.startswith("EXPECTED TO FAIL")


# -------------------------------------------------- the numbers (Case 1, 2)


def _check_case1(result: Result) -> None:
    assert result.ok, result.message
    t, cross, xe = result.t, result.cross_track, np.abs(result.xe)
    # within 30 s and staying: from the arrays, and the metric agrees
    assert np.all(cross[t >= 30.0] < 0.5) and np.all(xe[t >= 30.0] < 0.5)
    m = result.metrics()
    assert m["settling_time"] is not None and m["settling_time"] <= 30.0
    tail = t >= 0.6 * t[-1]
    rms = float(np.sqrt(np.mean(cross[tail] ** 2)))
    assert rms <= 0.1 and m["rms_cross_track_last_40"] == pytest.approx(rms)
    assert abs(result.u[-1] - 4.0) <= 0.2 and m["final_u_error"] <= 0.2
    assert np.max(np.abs(result.theta)) < 1.2 and m["max_abs_theta"] < 1.2


def _check_case2(result: Result) -> None:
    assert result.ok, result.message
    t, cross, xe = result.t, result.cross_track, np.abs(result.xe)
    before = (t >= 30.0) & (t < ONSET)
    assert np.all(cross[before] < 0.5) and np.all(xe[before] < 0.5)  # settled within 30 s
    after = t >= ONSET
    assert np.max(cross[after]) <= 1.5  # the peak during and after the 100-105 s disturbance
    assert np.all(cross[t >= ONSET + 10.0] < 0.5)  # back below 0.5 m within 10 s of the onset, for good
    m = result.metrics()
    assert m["settling_time"] <= 30.0 and m["disturbance_peak"] <= 1.5 and m["recovery_time"] <= 10.0
    assert m["disturbance_peak"] == pytest.approx(np.max(cross[after]))


@pytest.mark.parametrize("dt", [None, 0.01], ids=["dt=0.05", "dt=0.01"])
@pytest.mark.parametrize("name", CASE1)
def test_case1_practical_meets_the_numbers(name, dt):
    _check_case1(run(name, dt))


@pytest.mark.parametrize("dt", [None, 0.01], ids=["dt=0.05", "dt=0.01"])
def test_case2_practical_meets_the_numbers(dt):
    _check_case2(run("z21_case2_practical", dt))


#: The largest cross-track after 30 s of practical_si at dt = 0.1 s allowed
#: per run: measured 0.13 m on Case 1 a, b, d; 2.12 m on start c (settles only
#: at 69.6 s) and 2.03 m on Case 2 (the disturbance peak).
DT_0_1_BOUND = {"z21_case1_c_practical": 3.0, "z21_case2_practical": 3.0}


@pytest.mark.parametrize("name", PRACTICAL)
def test_practical_si_at_dt_0_1_stays_bounded(name):
    result = auvpath.simulate(name, **{"simulation.dt": 0.1, "controller.config": "practical_si"})
    assert result.ok, result.message
    assert len(result) == round(result.scenario["simulation.duration"] / 0.1) + 1
    late = float(np.max(result.cross_track[result.t >= 30.0]))
    assert np.all(np.isfinite(result.cross_track)) and late <= DT_0_1_BOUND.get(name, 0.2), late
    assert np.max(np.abs(result.theta)) < result.scenario["controller.pitch_limit"]


def test_practical_at_dt_0_1_fails_with_a_status():
    """k (1 + g-hat) dt > 2 at dt = 0.1 s: the pitch and yaw loops chatter and
    the run ends with the pitch past its limit, reported, samples kept."""
    for name in ("z21_case1_a_practical", "z21_case2_practical"):
        result = run(name, 0.1)
        assert result.status == "pitch_beyond_limit", result.message
        assert 50.0 < result.t[-1] < 90.0 and np.all(np.isfinite(result.cross_track))


def _frozen(name: str, **overrides: object) -> Result:
    """``name`` with xi-hat and D-hat frozen (zeta_xi = zeta_D = 0)."""
    zeros = {f"controller.zeta_{a}{c}": 0.0 for a in ("xi", "D") for c in "uqr"}
    return auvpath.simulate(name, **zeros, **overrides)  # type: ignore[arg-type]


@pytest.mark.parametrize("dt", [None, 0.01], ids=["dt=0.05", "dt=0.01"])
def test_mismatched_case2_settles_through_the_adaptation(dt):
    """The plant's inertias 25-30 % and d22 50 % above the controller's: the
    practical configuration settles and meets the disturbance numbers; with
    xi-hat and D-hat frozen the steady cross-track and the surge error are
    measurably larger (xi-hat^T S is the integral action that takes the
    steady loads); issue 4's practical_si never settles (at dt = 0.05 s)."""
    name = "z21_case2_mismatched_practical"
    over = {} if dt is None else {"simulation.dt": dt}
    sc = load_scenario(name)
    assert sc["vehicle.m11"] == pytest.approx(1.3 * 1116.0) and sc["controller.model.m11"] == 1116.0
    adaptive = run(name, dt)
    _check_case2(adaptive)
    a, f = adaptive.metrics(), _frozen(name, **over).metrics()
    assert f["rms_cross_track_last_40"] >= 2.0 * a["rms_cross_track_last_40"]
    assert f["final_u_error"] >= 5.0 * a["final_u_error"]
    assert f["disturbance_peak"] > a["disturbance_peak"]
    if dt is None:
        si = auvpath.simulate(name, **{"controller.config": "practical_si"}).metrics()
        assert si["settling_time"] is None and si["disturbance_peak"] > 4.0


def test_the_adaptation_carries_the_steady_load():
    """Nominal Case 2: over the last 40 % before the onset, the fuzzy term
    xi-hat^T S (1 + g-hat) m11 supplies the mean surge command (the steady load,
    ~330 N) and more (1.26: the surge error rests at the upper edge of the
    0.01 m/s dead zone, where the proportional and D-hat terms take back the
    excess); practical_si's stays of the order of 1 N against the same load."""
    for name, lo, hi in (("z21_case2_practical", 0.9, 1.4), ("z21_case2_practical_si", 0.0, 0.02)):
        r = run(name)
        window = (r.t >= 60.0) & (r.t < ONSET)
        tau_u = float(np.mean(r.tau_u[window]))
        scale = 1116.0 * (1.0 + float(np.mean(r.g_hat[window, 0]))) if name.endswith("practical") else 1.0
        supplied = -float(np.mean(r.fuzzy[window, 0])) * scale
        assert lo <= supplied / tau_u <= hi, (name, supplied, tau_u)


def test_fsmc_fails_at_dt_0_05_and_runs_at_0_01():
    for name, when in (("z21_case1_a_fsmc", 1.35), ("z21_case2_fsmc", 6.05)):
        coarse = run(name, 0.05)
        assert coarse.status == "pitch_beyond_limit", coarse.message
        assert f"t = {when}" in coarse.message and "pitch beyond limit" in coarse.message
        assert run(name).ok
    fine = run("z21_case2_fsmc").metrics()
    practical = run("z21_case2_practical", 0.01).metrics()
    # SPEC section 10 says: smaller steady error, larger disturbance peak, slower
    # recovery. Against the practical configuration the steady error is the
    # same (and half practical_si's); the rest holds, by more than 10x (docs/controllers/fuzzy.md).
    si = auvpath.simulate("z21_case2_practical_si", **{"simulation.dt": 0.01}).metrics()
    assert fine["rms_cross_track_last_40"] == pytest.approx(practical["rms_cross_track_last_40"], rel=0.02)
    assert fine["rms_cross_track_last_40"] < 0.6 * si["rms_cross_track_last_40"]
    assert fine["disturbance_peak"] > max(1.0, 10 * practical["disturbance_peak"])
    assert fine["recovery_time"] > practical["recovery_time"]
    assert fine["tv_tau_r"] > 100 * practical["tv_tau_r"]  # sign() chatters


# ------------------------------------------------------------- saturation


@pytest.mark.parametrize("name", BUNDLED_3D)
def test_applied_forces_never_exceed_the_limits(name):
    result = run(name)
    sc = result.scenario
    for channel, limit in zip(CHANNELS, LIMITS, strict=True):
        commanded, applied = getattr(result, channel), getattr(result, f"{channel}_applied")
        lim = sc[f"vehicle.{limit}"]
        assert np.all(np.abs(applied) <= lim)
        np.testing.assert_array_equal(applied, np.clip(commanded, -lim, lim))
        assert result.metrics()[f"saturation_{channel}"] == pytest.approx(np.mean(np.abs(commanded) > lim))


def test_commanded_and_applied_are_reported_separately():
    result = run("z21_case2_practical")
    lim = result.scenario["vehicle.tau_r_max"]
    beyond = np.abs(result.tau_r) > lim
    assert beyond.any()  # the transient commands more than the actuator gives
    assert np.all(np.abs(result.tau_r_applied[beyond]) == lim)
    assert result.metrics()["peak_tau_r"] > lim
    # with a tighter limit the applied ones follow it, the commanded ones are the controller's
    # (8000 N m: half the actuator; at 6000 N m neither practical configuration settles)
    tight = auvpath.simulate("z21_case2_practical", **{"vehicle.tau_q_max": 8000.0, "simulation.duration": 20.0})
    assert tight.ok and np.max(np.abs(tight.tau_q_applied)) == 8000.0 and np.max(np.abs(tight.tau_q)) > 8000.0


# ------------------------------------------------- the paper configuration fails


@pytest.mark.parametrize("name", PAPER)
def test_paper_configuration_reports_its_failure(name):
    result = run(name)
    assert result.status == "non_finite_estimate"
    assert "an adaptive estimate went non-finite" in result.message and "t = 0.2 s" in result.message
    assert result.fail_step == 4 and len(result) == 4  # what it computed before the failure stands
    # the cause: g-hat-dot ~ g-hat^3 escapes while the moments sit at their limits
    assert np.max(result.g_hat[-1]) > 1e100
    assert np.all(np.abs(result.tau_q_applied) == result.scenario["vehicle.tau_q_max"])
    m = result.metrics()
    assert m["status"] == "non_finite_estimate" and m["settling_time"] is None


def test_paper_failure_is_reported_by_the_cli(tmp_path, capsys):
    out = tmp_path / "paper"
    assert main(["run", "z21_case1_a_paper", "--out", str(out)]) == 1
    captured = capsys.readouterr()
    assert "non_finite_estimate" in captured.err and "t = 0.2 s" in captured.err
    report = json.loads((out / "metrics.json").read_text())
    assert report["status"] == "non_finite_estimate" and "non-finite" in report["message"]
    for name in FIGURES_3D:
        assert (out / name).stat().st_size > 1000, name


# ------------------------------------------------------ step loop == simulate


def _loop(built, dt, n, *, time=True):
    states, commands = [], []
    state = list(built.initial)
    for k in range(n):
        command = built.controller.step(state, dt)
        states.append(state)
        commands.append(command)
        state = built.plant.step(state, command, dt, t=k * dt if time else 0.0)
    return np.array(states), np.array(commands)


def test_step_loop_reproduces_simulate_through_the_sudden_disturbance():
    sc = load_scenario("z21_case2_practical", simulation={"duration": 110.0})
    dt = sc["simulation.dt"]
    result = auvpath.simulate(sc)
    states, commands = _loop(sc.build(), dt, len(result))
    names = ("x", "y", "z", "theta", "psi", "u", "v", "w", "q", "r")
    simulated = np.column_stack([getattr(result, k) for k in names])
    np.testing.assert_allclose(states, simulated, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(commands, np.column_stack([result.tau_u, result.tau_q, result.tau_r]), rtol=1e-12)
    # the plant's time argument matters: without it the disturbance is d(0) forever
    wrong, _ = _loop(sc.build(), dt, len(result), time=False)
    assert np.max(np.abs(wrong[:, 1] - simulated[:, 1])) > 1e-3


def test_step_loop_fsmc_and_diagnostics():
    sc = load_scenario("z21_case2_fsmc", simulation={"duration": 5.0})
    result = auvpath.simulate(sc)
    built = sc.build()
    states, _ = _loop(built, sc["simulation.dt"], len(result))
    np.testing.assert_allclose(states[:, 0], result.x, rtol=1e-12)
    d = built.controller.diagnostics
    assert d["ze"] == pytest.approx(result.ze[-1], abs=1e-12) and d["rho"] == pytest.approx(list(result.rho[-1]))


def test_imu_flow_rates_loop_and_simulate():
    """flow_rates = "imu": the loop feeds the plant's derivative before each step."""
    sc = load_scenario("z21_case1_b_practical", controller={"flow_rates": "imu"}, simulation={"duration": 20.0})
    assert "t_f" not in sc["controller"]
    result = auvpath.simulate(sc)
    assert result.ok
    built = sc.build()
    assert built.controller.uses_rates
    dt, state, command, xs = sc["simulation.dt"], list(built.initial), (0.0, 0.0, 0.0), []
    for k in range(len(result)):
        built.controller.observe_rates(built.plant.derivative(state, command, k * dt))
        command = built.controller.step(state, dt)
        xs.append(state[2])
        state = built.plant.step(state, command, dt, t=k * dt)
    np.testing.assert_allclose(xs, result.z, rtol=1e-12)


def test_simulate_does_not_modify_the_built_objects():
    built = load_scenario("z21_case1_a_practical").build()
    _core.simulate_3d(built.plant, built.controller, built.initial, 0.05, 1.0)
    assert built.controller.varpi == 10.0


# ------------------------------------------------ the defaults are the binding's


@pytest.mark.parametrize(
    ("kind", "config"),
    [("fuzzy", "practical"), ("fuzzy", "practical_si"), ("fuzzy", "paper"), ("fsmc", "practical"), ("fsmc", "paper")],
)
def test_scenario_defaults_are_the_binding_presets(kind, config):
    """The normalised configuration writes every gain out; a run with them is
    bit-identical to one with the binding's own presets."""
    sc = load_scenario("z21_case2_practical", controller={"kind": kind, "config": config}, simulation={"dt": 0.01})
    built = sc.build()
    if kind == "fuzzy":
        bare = _core.FuzzyController(built.path, config=config, varpi0=0.0)
    else:
        bare = _core.FsmcController(_core.DoPan(), built.path, config=config, varpi0=0.0)
    a = _core.simulate_3d(built.plant, built.controller, built.initial, 0.01, 10.0)
    b = _core.simulate_3d(built.plant, bare, built.initial, 0.01, 10.0)
    assert a["status"] == b["status"] and len(a["t"]) == len(b["t"])
    for key, value in a.items():
        if isinstance(value, np.ndarray):
            np.testing.assert_array_equal(value, b[key], err_msg=key)
    assert sc["vehicle"] == {"model": "do_pan", **_core.DoPan.defaults()}


def test_config_selects_the_preset_and_keeps_given_values():
    practical = load_scenario("z21_case1_a_practical")["controller"]
    paper = load_scenario("z21_case1_a_paper")["controller"]
    assert (practical["gamma"], practical["rate_limit"], practical["cos_theta_e"]) == (20.0, 0.4, True)
    assert (paper["gamma"], paper["rate_limit"], paper["cos_theta_e"]) == (1.0, 0.0, False)
    assert practical["boundary"] == [0.1] * 3 and practical["g_max"] == 1.5
    assert practical["dead_zone"] == [0.01, 0.005, 0.005] and practical["units"] == "acceleration"
    assert (practical["k4"], practical["k5"], practical["g0"]) == (1.8, 12.3, [1.0] * 3)
    si = load_scenario("z21_case2_practical_si")["controller"]
    assert si["boundary"] == [0.05] * 3 and si["g_max"] == 1.0 and si["units"] == "si" and "dead_zone" not in si
    assert (si["k4"], si["k5"], si["g0"]) == (2000.0, 5e4, [0.1] * 3)
    assert (si["gamma"], si["rate_limit"]) == (20.0, 0.4)
    assert "boundary" not in paper and "g_max" not in paper and "dead_zone" not in paper
    mixed = load_scenario("z21_case1_a_paper", controller={"config": "practical", "gamma": 5.0})["controller"]
    assert mixed["gamma"] == 5.0 and mixed["rate_limit"] == 0.4
    assert load_scenario("z21_case1_a_practical", controller={"boundary": 0.1})["controller.boundary"] == [0.1] * 3


# ------------------------------------------------------------ disturbances


def test_disturbance_kinds():
    base = {"simulation": {"duration": 30.0}}
    none = auvpath.simulate("z21_case1_a_practical", disturbance={"kind": "none"}, **base)
    zeros = auvpath.simulate(
        "z21_case1_a_practical", disturbance={"kind": "series", "t": [0.0, 50.0], "values": [[0] * 5, [0] * 5]}, **base
    )
    still = auvpath.simulate("z21_case1_a_practical", disturbance={"kind": "current", "velocity": [0, 0, 0]}, **base)
    for other in (zeros, still):
        np.testing.assert_array_equal(other.y, none.y)
    drift = auvpath.simulate("z21_case1_a_practical", disturbance={"kind": "current", "velocity": [0, 0.5, 0]}, **base)
    assert drift.ok and not np.array_equal(drift.y, none.y)
    # the sudden part acts from 100 s only
    calm = auvpath.simulate("z21_case2_practical", disturbance={"sudden": False})
    sudden = run("z21_case2_practical")
    before = sudden.t < ONSET
    np.testing.assert_array_equal(calm.y[before], sudden.y[before])
    assert calm.metrics()["disturbance_peak"] is None
    assert sudden.metrics()["disturbance_peak"] > 2 * np.max(calm.cross_track[calm.t >= ONSET])
    assert load_scenario("z21_case1_a_practical", disturbance={"kind": "none"})["disturbance"] == {"kind": "none"}
    default = load_scenario("z21_case1_a_practical").to_dict()
    del default["disturbance"]
    assert Scenario(default)["disturbance"] == {"kind": "none"}


def test_waypoints3d_path_runs():
    points = [[0, 5, 50], [100, 5, 50], [200, 40, 60], [300, 40, 60]]
    result = auvpath.simulate("z21_case1_a_practical", path={"kind": "waypoints3d", "points": points})
    assert result.ok and result.metrics()["settling_time"] < 30.0
    assert result.scenario.build().path.knots[0] == 0.0


# ---------------------------------------------------------------- bad input


BAD = [
    ({"vehicle.tau_u_max": 0.0}, "vehicle.tau_u_max", "(0, inf)"),
    ({"vehicle.tau_q_max": -1.0}, "vehicle.tau_q_max", "(0, inf)"),
    ({"vehicle.tau_r_max": 0.0}, "vehicle.tau_r_max", "(0, inf)"),
    ({"vehicle.m11": 0.0}, "vehicle.m11", "(0, inf)"),
    ({"path": {"kind": "helix", "radius": 0.0, "c": 0.2618, "z0": 50.0, "dz": 0.5}}, "path.radius", "> 0"),
    ({"path": {"kind": "helix", "radius": 80.0, "c": 0.0, "z0": 50.0, "dz": 0.5}}, "path.c", "non-zero"),
    ({"path.direction": [0.0, 0.0, 0.0]}, "path.direction", "non-zero"),
    ({"path.direction": [1.0, 0.0]}, "path.direction", "3-vector"),
    ({"path": {"kind": "waypoints3d", "points": [[0, 0, 0], [0, 0, 0]]}}, "path.points", "repeated"),
    ({"initial.theta": math.pi / 2}, "initial.theta", "(-pi/2, pi/2)"),
    ({"initial.theta": -math.pi / 2}, "initial.theta", "(-pi/2, pi/2)"),
    ({"initial.u": 0.0}, "initial.u", "must move"),
    ({"controller.psi_a": 0.0}, "controller.psi_a", "(0, pi/2]"),
    ({"controller.psi_a": 1.6}, "controller.psi_a", "(0, pi/2]"),
    ({"controller.theta_a": -0.1}, "controller.theta_a", "(0, pi/2]"),
    ({"controller.theta_a": 2.0}, "controller.theta_a", "(0, pi/2]"),
    ({"controller.u_d": 0.0}, "controller.u_d", "(0, inf)"),
    ({"controller.gamma": 0.0}, "controller.gamma", "(0, inf)"),
    ({"controller.rate_limit": -0.4}, "controller.rate_limit", "0: no limit"),
    ({"controller.pitch_limit": 1.6}, "controller.pitch_limit", "(0, pi/2)"),
    ({"controller.k5": -2.0}, "controller.k5", "(0, inf)"),
    ({"controller.zeta_Dq": -0.5}, "controller.zeta_Dq", "[0, inf)"),
    ({"controller.zeta_gr": -1.0}, "controller.zeta_gr", "[0, inf)"),
    ({"controller.g0": 2.0}, "controller.g0", "g_max"),
    ({"controller.boundary": [0.05, 0.0, 0.05]}, "controller.boundary", "(0, inf)"),
    ({"controller.span": 3.0, "controller.g0": [0.1, 0.1]}, "controller.g0", "3 numbers"),
    ({"controller.units": "imperial"}, "controller.units", "'si'"),
    ({"controller.config": "fancy"}, "controller.config", "'paper'"),
    ({"controller.config": "paper", "controller.boundary": 0.1}, "controller.boundary", "practical"),
    ({"controller.config": "paper", "controller.g_max": 1.0}, "controller.g_max", "practical"),
    ({"controller.config": "paper", "controller.dead_zone": 0.01}, "controller.dead_zone", "'practical'"),
    ({"controller.config": "practical_si", "controller.dead_zone": 0.01}, "controller.dead_zone", "'practical'"),
    ({"controller.dead_zone": [0.01, -0.1, 0.0]}, "controller.dead_zone", "[0, inf)"),
    ({"controller.kind": "fsmc", "controller.config": "practical_si"}, "controller.config", "fuzzy controller"),
    ({"controller.flow_rates": "imu", "controller.t_f": 0.1}, "controller.t_f", "imu"),
    ({"controller.flow_rates": "gps"}, "controller.flow_rates", "'filtered'"),
    ({"controller.cos_theta_e": 1}, "controller.cos_theta_e", "boolean"),
    ({"controller.k1f": 0.5}, "controller.k1f", "fsmc controller"),
    ({"controller.k_delta": 1.0}, "controller.k_delta", "unknown key"),
    ({"controller.kind": "fsmc", "controller.k3f": -1.0}, "controller.k3f", "[0, inf)"),
    ({"controller.kind": "fsmc", "controller.zeta_qf": 0.0}, "controller.zeta_qf", "(0, inf)"),
    ({"controller.kind": "fsmc", "controller.t_fd": -1.0}, "controller.t_fd", "(0, inf)"),
    ({"controller.kind": "fsmc", "controller.t_f": -1.0}, "controller.t_f", "(0, inf)"),
    ({"controller.kind": "fsmc", "controller.k4": 1.0}, "controller.k4", "fuzzy controller"),
    ({"controller.model_error.m55": -1.0}, "controller.model_error.m55", "(-1, inf)"),
    ({"controller.model.m55": 0.0}, "controller.model.m55", "(0, inf)"),
    ({"disturbance": {"kind": "z21", "velocity": [0, 0, 0]}}, "disturbance.velocity", "unknown key"),
    ({"disturbance": {"kind": "current"}}, "disturbance.velocity", "missing"),
    ({"disturbance": {"kind": "storm"}}, "disturbance.kind", "'z21'"),
    ({"disturbance.sudden": "yes"}, "disturbance.sudden", "boolean"),
    ({"disturbance": {"kind": "series", "t": [0.0, 0.0], "values": [[0] * 5, [1] * 5]}}, "disturbance.t", "increasing"),
    ({"disturbance": {"kind": "series", "t": [0.0, 1.0], "values": [[0] * 5]}}, "disturbance.values", "5"),
    ({"disturbance": {"kind": "series", "t": [0.0], "values": [[0] * 4]}}, "disturbance.values", "5 numbers"),
    ({"initial.mu": 1.0}, "initial.mu", "3-D scenario"),
    ({"simulation.dt": 0.0}, "simulation.dt", "(0, inf)"),
]


@pytest.mark.parametrize(("overrides", "key", "fragment"), BAD, ids=[b[1] + ":" + b[2] for b in BAD])
def test_bad_input_is_rejected_naming_the_key(overrides, key, fragment):
    rejects_override("z21_case1_a_practical", overrides, key, fragment)


def test_a_disturbance_section_needs_its_kind():
    config = load_scenario("z21_case1_a_practical").to_dict()
    config["disturbance"] = {"sudden": True}
    rejects(config, "disturbance.kind", "missing", "'z21'")


def test_binding_rejects_theta_at_pi_over_2_with_the_qualified_key():
    built = load_scenario("z21_case1_a_practical").build()
    state = list(built.initial)
    state[3] = math.pi / 2
    with pytest.raises(ConfigError) as info:
        _core.simulate_3d(built.plant, built.controller, state, 0.05, 1.0)
    assert info.value.key == "initial.theta"


def test_the_cores_bare_fields_are_requalified():
    with pytest.raises(ConfigError) as info:
        _core.Helix(0.0, 0.2618, 50.0, 0.5)
    assert info.value.key == "radius"  # the binding's bare name; the scenario says path.radius
    with pytest.raises(ConfigError) as info:
        _core.FuzzyController(_core.Line3([0, 0, 0], [1, 0, 0]), k5=-1.0)
    assert info.value.key == "k5"  # the core names each channel's gain by its scenario key
    rejects_override("z21_case1_a_practical", {"controller.k6": -1.0}, "controller.k6", "-1")
    rejects_override("z21_case1_a_fsmc", {"controller.k5f": -2.0}, "controller.k5f", "-2")


def test_the_bindings_check_each_configurations_keys():
    """Used directly, the bindings reject what the schema rejects: practical_si
    for the FSMC (a fuzzy law; the FSMC's config is its kinematic layer),
    dead_zone outside config = "practical", boundary with the paper law."""
    line = _core.Line3([0, 0, 0], [1, 0, 0])
    cases = [
        (lambda: _core.FsmcController(_core.DoPan(), line, config="practical_si"), "config", "fuzzy controller"),
        (lambda: _core.FsmcController(_core.DoPan(), line, config="fancy"), "config", '"paper"'),
        (lambda: _core.FuzzyController(line, config="fancy"), "config", '"practical_si"'),
        (lambda: _core.FuzzyController(line, config="practical_si", dead_zone=[0.01] * 3), "dead_zone", "practical"),
        (lambda: _core.FuzzyController(line, config="paper", dead_zone=[0.01] * 3), "dead_zone", "practical"),
        (lambda: _core.FuzzyController(line, config="paper", boundary=[0.1] * 3), "boundary", "practical"),
    ]
    for make, key, text in cases:
        with pytest.raises(ConfigError) as info:
            make()
        assert info.value.key == key and text in str(info.value), str(info.value)
    for config in ("practical", "paper"):
        _core.FsmcController(_core.DoPan(), line, config=config)
    for config in ("practical", "practical_si", "paper"):
        _core.FuzzyController(line, config=config)
    _core.FuzzyController(line, dead_zone=[0.0, 0.01, 0.02])


MIXED = [
    (
        {"vehicle": {"model": "do_pan"}, "path": {"kind": "line", "start": [0, 0], "heading": 0.0}},
        "path.kind",
        "2-D path",
    ),
    ({"path": {"kind": "helix", "radius": 80, "c": 0.2, "z0": 0, "dz": 0}}, "path.kind", "do_pan"),
    (
        {"path": {"kind": "line", "start": [0, 0], "heading": 0.0}, "controller": {"kind": "fuzzy"}},
        "controller.kind",
        "do_pan",
    ),
    (
        {
            "vehicle": {"model": "infante_rich"},
            "path": {"kind": "line", "start": [0, 0], "heading": 0.0},
            "controller": {"kind": "fsmc"},
        },
        "controller.kind",
        "3-D controller",
    ),
    (
        {
            "vehicle": {"model": "do_pan"},
            "path": {"kind": "line3d", "start": [0, 0, 0], "direction": [1, 0, 0]},
            "controller": {"kind": "dynamic"},
        },
        "controller.kind",
        "2-D controller",
    ),
    (
        {"path": {"kind": "line", "start": [0, 0], "heading": 0.0}, "disturbance": {"kind": "z21"}},
        "disturbance.kind",
        "3-D plant only",
    ),
    ({"path": {"kind": "line", "start": [0, 0], "heading": 0.0}, "initial": {"z": 1.0}}, "initial.z", "do_pan"),
    (
        {
            "vehicle": {"model": "do_pan", "m": 2000.0},
            "path": {"kind": "line3d", "start": [0, 0, 0], "direction": [1, 0, 0]},
        },
        "vehicle.m",
        "do_pan",
    ),
]


@pytest.mark.parametrize(("config", "key", "fragment"), MIXED, ids=[m[1] + ":" + m[2] for m in MIXED])
def test_mixing_2d_and_3d_is_rejected(config, key, fragment):
    rejects(config, key, fragment)


def test_overrides_switch_kinds_and_dimension():
    fsmc = load_scenario("z21_case1_a_practical", controller={"k5": 1e5}).with_overrides(controller={"kind": "fsmc"})
    assert "k5" not in fsmc["controller"] and fsmc["controller.k5f"] == 0.8  # the fuzzy gain given is dropped
    assert load_scenario("z21_case1_a_practical", vehicle={"model": "do_pan", "m11": 1200.0})["vehicle.m11"] == 1200.0
    with pytest.raises(ConfigError) as info:
        load_scenario("ls07_fig3_6").with_overrides(vehicle={"model": "do_pan"})
    assert info.value.key == "path.kind"


def test_parameter_groups_are_2d_only():
    with pytest.raises(ValueError, match="2-D"):
        load_scenario("z21_case1_a_practical").parameter_groups()
    assert run("z21_case1_a_practical").estimate_errors() is None


# ------------------------------------------------------------- result, metrics


def _series(n=301, dt=1.0, **columns):
    t = np.arange(n) * dt
    arrays = {name: np.zeros(n) for name in _core.COLUMNS_3D}
    arrays["t"] = t
    arrays["u"] = arrays["u_d"] = np.full(n, 4.0)
    arrays["vt"] = np.full(n, 4.0)
    for name, f in columns.items():
        arrays[name] = f(t)
    return arrays


def test_metrics_3d_definitions():
    # cross-track 3-4-5: ye = 3 e^{-t/10}, ze = 4 e^{-t/10} -> |d| = 5 e^{-t/10} < 0.5 from t > 10 ln 10
    r = Result(_series(ye=lambda t: 3 * np.exp(-t / 10), ze=lambda t: 4 * np.exp(-t / 10)))
    m = r.metrics()
    assert m["settling_time"] == math.ceil(10 * math.log(10))
    assert m["rms_cross_track_last_40"] == pytest.approx(np.sqrt(np.mean(r.cross_track[r.t >= 180.0] ** 2)))
    assert m["disturbance_peak"] is None and m["recovery_time"] is None  # no scenario: no sudden disturbance
    assert r.metrics(threshold=5.5)["settling_time"] == 0.0
    tau = _series(tau_r=lambda t: np.where(t < 30, 2e4, 0.0), tau_r_applied=lambda t: np.where(t < 30, 1.5e4, 0.0))
    m = Result(tau).metrics()
    assert m["saturation_tau_r"] == pytest.approx(30 / 301) and m["saturation_tau_u"] == 0.0
    assert m["tv_tau_r"] == 2e4 and m["tv_tau_r_applied"] == 1.5e4 and m["peak_tau_r"] == 2e4
    with pytest.raises(ValueError):
        Result(tau).metrics(threshold=0.0)


def test_metrics_3d_disturbance_peak_and_recovery():
    sc = load_scenario("z21_case2_practical")
    bump = lambda t: np.where((t >= 100) & (t <= 106), 1.2, 0.01)
    r = Result(_series(ye=bump), scenario=sc)
    m = r.metrics()
    assert m["disturbance_peak"] == 1.2 and m["recovery_time"] == 7.0 and m["settling_time"] == 0.0
    never = Result(_series(ye=lambda t: np.where(t >= 100, 1.0, 0.0)), scenario=sc).metrics()
    assert never["recovery_time"] is None and never["disturbance_peak"] == 1.0
    calm = Result(_series(ye=lambda t: 0.1 + 0 * t), scenario=sc).metrics()
    assert calm["recovery_time"] == 0.0


def test_result_npz_round_trip_3d(tmp_path):
    result = run("z21_case2_practical")
    result.to_npz(tmp_path / "r.npz")
    back = Result.from_npz(tmp_path / "r.npz")
    assert back.scenario == result.scenario and back.dimension == 3
    np.testing.assert_array_equal(back.g_hat, result.g_hat)
    assert back.g_hat.shape == (len(result), 3)
    assert back.metrics() == result.metrics()
    assert "final cross-track" in repr(result)
    two_d = auvpath.simulate("ls07_fig3_6", simulation={"duration": 1.0})
    assert two_d.dimension == 2
    with pytest.raises(AttributeError):
        _ = two_d.cross_track


# ------------------------------------------------------------ compare and CLI


def test_compare_case2_writes_its_table(tmp_path):
    cmp = auvpath.compare(["z21_case2_practical", "z21_case2_fsmc"], **{"simulation.dt": 0.01})
    assert cmp.dimension == 3 and cmp.threshold == 0.5
    rows = {row["run"]: row for row in cmp.table()}
    assert set(rows) == {"z21_case2_practical", "z21_case2_fsmc"}
    assert rows["z21_case2_fsmc"]["dt"] == rows["z21_case2_practical"]["dt"] == 0.01
    assert rows["z21_case2_fsmc"]["disturbance_peak"] > rows["z21_case2_practical"]["disturbance_peak"]
    written = cmp.save(tmp_path / "cmp")
    names = [p.name for p in written]
    assert names[:2] == ["metrics.md", "metrics.json"]
    assert set(names[2:]) == {f"{q}.png" for q in auvpath.comparison.QUANTITIES_3D}
    md = (tmp_path / "cmp" / "metrics.md").read_text()
    assert "| z21_case2_fsmc | fsmc | practical | 0.01 | ok |" in md and "disturbance peak [m]" in md
    document = json.loads((tmp_path / "cmp" / "metrics.json").read_text())
    assert [r["run"] for r in document["runs"]] == ["z21_case2_practical", "z21_case2_fsmc"]
    assert document["threshold"] == 0.5


def test_compare_lists_failures_and_controller_kinds():
    cmp = auvpath.compare("z21_case1_a_practical", controllers="fuzzy,fsmc", **{"simulation.duration": 10.0})
    assert [row["controller"] for row in cmp.table()] == ["fuzzy", "fsmc"]
    failed = auvpath.compare(["z21_case1_a_paper"])
    assert "- z21_case1_a_paper: non_finite_estimate: step 4 (t = 0.2 s)" in failed.to_markdown()


def test_compare_rejects_mixed_dimensions(tmp_path, capsys):
    with pytest.raises(ConfigError, match="mix 2-D and 3-D"):
        auvpath.compare(["ls07_fig3_6", "z21_case1_a_practical"])
    with pytest.raises(ValueError, match="one dimension"):
        auvpath.Comparison(
            [run("z21_case1_a_practical"), auvpath.simulate("ls07_fig3_6", simulation={"duration": 1.0})]
        )
    assert main(["compare", "ls07_fig3_6", "z21_case1_a_practical", "--out", str(tmp_path)]) == 2
    assert "mix 2-D and 3-D" in capsys.readouterr().err


def test_cli_compare_case2(tmp_path, capsys):
    out = tmp_path / "c2"
    argv = ["compare", "z21_case2_practical", "z21_case2_fsmc", "--set", "simulation.dt=0.01", "--out", str(out)]
    assert main(argv) == 0
    stdout = capsys.readouterr().out
    assert "| z21_case2_practical | fuzzy | practical |" in stdout
    for name in ["metrics.md", "metrics.json", "cross_track.png", "tau_r.png", "trajectory3d.png"]:
        assert (out / name).stat().st_size > 100, name


def test_cli_run_case2_end_to_end(tmp_path, capsys):
    out = tmp_path / "case2"
    assert main(["run", "z21_case2_practical", "--out", str(out)]) == 0
    stdout = capsys.readouterr().out
    assert "z21_case2_practical (fuzzy controller, practical configuration, helix path)" in stdout
    assert "disturbance" in stdout and "saturated" in stdout
    for name in ["result.npz", "metrics.json", *FIGURES_3D]:
        assert (out / name).stat().st_size > 1000, name
    report = json.loads((out / "metrics.json").read_text())
    assert report["threshold"] == 0.5 and report["estimate_errors"] is None
    m = report["metrics"]
    assert m["settling_time"] <= 30.0 and m["disturbance_peak"] <= 1.5 and m["recovery_time"] <= 10.0
    assert Result.from_npz(out / "result.npz").scenario.name == "z21_case2_practical"


def test_cli_validate_and_list_3d(capsys):
    assert main(["validate", "z21_case2_fsmc"]) == 0
    assert capsys.readouterr().out.startswith("ok: z21_case2_fsmc: fsmc (practical) controller on a helix path")
    assert main(["list"]) == 0
    assert "z21_case1_a_paper" in capsys.readouterr().out
