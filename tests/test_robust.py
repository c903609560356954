"""The robust controller (LJ08) from Python: the acceptance numbers on the
bundled LJ08 Fig. 7-14 scenarios, scenario validation of its options, the
misestimated controller model, the richer plant, step() == simulate(),
results and plots.

Measured values (Infante, Table I path, u_d = 2 m/s, dt = 0.01 s, 150 s) are
quoted next to each bound; the bounds are the issue's acceptance numbers
unless stated otherwise.
"""

from __future__ import annotations

import json
import math
import warnings

import auvpath
import numpy as np
import pytest
from auvpath import AuvPathWarning, ConfigError, Scenario, _core, load_scenario
from helpers import rejects

#: The misestimation of every bundled LJ08 Fig. 7-14 scenario (the factors
#: of the core's tests and of the lambda tuning).
MODEL_ERROR = {
    "m": 0.3,
    "Iz": -0.4,
    "X_udot": 0.5,
    "Y_vdot": -0.3,
    "N_rdot": 0.4,
    "X_uu": -0.5,
    "X_vv": 0.35,
    "Y_v": 0.45,
    "Y_vv": -0.35,
    "Y_r": 0.5,
    "N_v": -0.4,
    "N_vv": 0.3,
    "N_r": -0.45,
}
LJ08 = [
    "lj08_fig7_14_exact",
    "lj08_fig7_14_misestimated",
    "lj08_fig7_14_robust",
    "lj08_robust_hysteresis",
    "lj08_robust_lyapunov",
    "lj08_robust_rich_plant",
    "lj08_robust_projection",
]
TABLE_I = {"x": [0.0, 0.866, -0.02, 1e-5, 1.5e-6], "y": [0.0, 0.5, -5e-4, 1e-5, 1e-7]}


@pytest.fixture(scope="module")
def runs():
    """Every bundled LJ08 Fig. 7-14 run, plus the dynamic controller with the
    misestimated model on the richer plant and the robust controller on the
    exact model with switching and adaptation off."""
    out = {name: auvpath.simulate(name) for name in LJ08}
    out["rich_misestimated"] = auvpath.simulate("lj08_robust_rich_plant", controller={"kind": "dynamic"})
    out["exact_fixed"] = auvpath.simulate(
        "lj08_fig7_14_exact",
        controller={"kind": "robust", "switching": False, "lambda_p": 0.0, "lambda_d": 0.0},
    )
    for name, result in out.items():
        assert result.ok, f"{name}: {result.message}"
    return out


def robust(**controller):
    """A robust-controller scenario dict on the Table I path (exact model)."""
    return {
        "path": {"kind": "polynomial", **TABLE_I},
        "controller": {"kind": "robust", "u_d": 2.0, **controller},
        "initial": {"x": -20.0, "y": 30.0, "u": 0.5},
        "simulation": {"duration": 2.0},
    }


# ------------------------------------------------------- bundled scenarios


def test_bundled_lj08_scenarios():
    assert set(LJ08) <= set(auvpath.bundled_scenarios())
    for name in LJ08:
        sc = load_scenario(name)
        assert sc["path"] == {"kind": "polynomial", **TABLE_I}
        assert sc["controller.u_d"] == 2.0
        assert all(sc[f"controller.{k}"] == 1.0 for k in ("k1", "k2", "k3", "k4", "k5", "k_delta"))
        assert sc["controller.psi_a"] == pytest.approx(math.pi / 4, abs=1e-15)
        assert (sc["initial.x"], sc["initial.y"], sc["initial.psi"], sc["initial.u"]) == (-20.0, 30.0, 0.0, 0.5)
        assert sc["simulation"] == {"dt": 0.01, "duration": 150.0, "substeps": 1, "seed": 0}
        assert "Tables IV-V" in sc.description and "not recovered" in sc.description
        expected_error = {} if name == "lj08_fig7_14_exact" else MODEL_ERROR
        assert sc["controller.model_error"] == expected_error, name
        if sc["controller.kind"] == "robust":
            assert (sc["controller.q1"], sc["controller.q2"], sc["controller.q3"]) == (
                [-0.13, -0.05],
                [-0.2534, -0.0676],
                [0.5, 0.7],
            )
    assert load_scenario("lj08_fig7_14_exact")["controller.kind"] == "dynamic"
    assert load_scenario("lj08_fig7_14_misestimated")["controller.kind"] == "dynamic"
    assert load_scenario("lj08_robust_hysteresis")["controller.hysteresis"] == [5e-7] * 3
    assert load_scenario("lj08_robust_lyapunov")["controller.variant"] == "lyapunov"
    assert load_scenario("lj08_robust_rich_plant")["vehicle.model"] == "infante_rich"
    assert load_scenario("lj08_robust_projection")["controller.projection_margin"] == 2.0


def test_bundled_bounds_bracket_true_and_misestimated_q():
    """q bounds of the bundled robust runs contain the true q and the
    misestimated model's q (so they load without a warning)."""
    sc = load_scenario("lj08_fig7_14_robust")
    true, model = sc.parameter_groups("vehicle")["q"], sc.parameter_groups("controller")["q"]
    assert true == pytest.approx([-0.0876, -0.1689, 0.5396], abs=1e-4)
    assert model == pytest.approx([-0.1222, -0.1056, 0.6698], abs=1e-4)
    for i, q in enumerate(("q1", "q2", "q3")):
        lo, hi = sc[f"controller.{q}"]
        assert lo <= true[i] <= hi and lo <= model[i] <= hi
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for name in LJ08:
            load_scenario(name)


# ------------------------------------------------------ acceptance numbers


def test_robust_settles_and_removes_the_steady_error(runs):
    robust_m = runs["lj08_fig7_14_robust"].metrics()
    misestimated = runs["lj08_fig7_14_misestimated"].metrics()
    assert robust_m["settling_time"] <= 20.0  # measured 14.73 s
    assert robust_m["rms_y1_last_half"] <= 1e-5  # measured 1.92e-7 m
    assert robust_m["rms_y1_last_half"] <= misestimated["rms_y1_last_half"] / 50  # 8.82e-5 m: ratio 459
    assert robust_m["final_u_error"] <= 1e-3  # measured 3.4e-9 m/s (misestimated: 2.2e-2)
    assert misestimated["final_u_error"] > 1e-2  # the misestimated model does keep a surge error


def test_surge_adaptation_identifies_X_uu(runs):
    result = runs["lj08_fig7_14_robust"]
    X_uu = result.scenario["vehicle.X_uu"]
    assert X_uu == -35.4
    assert result.scenario.parameter_groups("controller")["d"][1] == pytest.approx(-17.7)  # the model's -50 %
    # measured -35.39994, 1.6e-6 relative to the true value; 1e-4 (60x) allowed
    assert abs(result.d_hat[-1, 1] - X_uu) <= 1e-4 * abs(X_uu)


def test_hysteresis_cuts_switches(runs):
    plain, hyst = runs["lj08_fig7_14_robust"], runs["lj08_robust_hysteresis"]
    # the three q-hat switch together (the count itself is the docs' table, test_docs_robust_table)
    assert len(set(plain.switches)) == 1 and plain.switches[0] > 0
    # measured 2190 switches without, 177 (125, 25, 27) with hysteresis = 5e-7: 12.4x fewer
    assert 10 * sum(hyst.switches) <= sum(plain.switches)
    assert hyst.metrics()["rms_y1_last_half"] <= 1e-4  # measured 7.85e-5 m


def test_exact_model_without_switching_or_adaptation_matches_the_dynamic_controller(runs):
    dynamic, fixed = runs["lj08_fig7_14_exact"].metrics(), runs["exact_fixed"].metrics()
    assert runs["exact_fixed"].switches == (0, 0, 0)
    np.testing.assert_array_equal(runs["exact_fixed"].q_hat[-1], runs["exact_fixed"].scenario.parameter_groups()["q"])
    assert abs(fixed["settling_time"] - dynamic["settling_time"]) <= 0.05 * dynamic["settling_time"]  # 15.19 both
    assert abs(fixed["final_y1"]) < 1e-4  # measured 1.8e-8 m


def test_robust_on_the_richer_plant(runs):
    """The richer plant adds moments neither controller models (Munk, N_r|r|,
    surge Coriolis). Measured: robust settles at 15.70 s, RMS y1 over the
    last half 9.5e-7 m (5x its value on the nominal plant), final |u - u_d|
    3.5e-8 m/s; the misestimated dynamic controller 2.06e-4 m (217x worse).
    The bounds are those of the nominal plant: settling <= 20 s, RMS
    <= 1e-5 m (10x above the measurement), <= 1/50 of the dynamic one."""
    rich, dyn = runs["lj08_robust_rich_plant"], runs["rich_misestimated"]
    assert isinstance(rich.scenario.build().plant, auvpath.InfanteRich)
    assert dyn.scenario["controller.kind"] == "dynamic" and dyn.scenario["vehicle.model"] == "infante_rich"
    m, d = rich.metrics(), dyn.metrics()
    assert m["settling_time"] <= 20.0
    assert m["rms_y1_last_half"] <= 1e-5
    assert m["final_u_error"] <= 1e-3
    assert m["rms_y1_last_half"] <= d["rms_y1_last_half"] / 50
    # the unmodelled dynamics do change the run
    assert not np.allclose(rich.y1, runs["lj08_fig7_14_robust"].y1)


def test_lyapunov_variant_converges_like_the_paper_variant(runs):
    paper, lyap = runs["lj08_fig7_14_robust"].metrics(), runs["lj08_robust_lyapunov"].metrics()
    assert lyap["rms_y1_last_half"] <= 1e-5  # measured 1.86e-7 m
    assert abs(lyap["settling_time"] - paper["settling_time"]) <= 0.05 * paper["settling_time"]
    assert not np.array_equal(runs["lj08_fig7_14_robust"].Gamma, runs["lj08_robust_lyapunov"].Gamma)


def test_projection_is_active_and_keeps_convergence(runs):
    """projection_margin = 2: every estimate within [v/3, 3v] of its initial
    value v. The X_uu estimate overshoots to 9x its initial value in the
    transient (without projection) and is clamped for 2.74 s; afterwards
    nothing is at a bound and the run converges as without projection
    (measured RMS y1 1.65e-7 m, X_uu -35.39994)."""
    result = runs["lj08_robust_projection"]
    groups = result.scenario.parameter_groups("controller")
    at_bound = []
    for name in ("p", "d"):
        values = result.arrays[f"{name}_hat"]
        lo = np.minimum(np.array(groups[name]) / 3.0, np.array(groups[name]) * 3.0)
        hi = np.maximum(np.array(groups[name]) / 3.0, np.array(groups[name]) * 3.0)
        assert np.all((values >= lo - 1e-9 * np.abs(lo)) & (values <= hi + 1e-9 * np.abs(hi)))
        at_bound.append(np.isclose(values, lo, rtol=1e-12, atol=0) | np.isclose(values, hi, rtol=1e-12, atol=0))
    active = np.any(np.hstack(at_bound), axis=1)
    assert active.sum() > 100  # measured 274 samples
    assert not active[len(result) // 4 :].any()  # only in the transient
    m = result.metrics()
    assert m["settling_time"] <= 20.0
    assert m["rms_y1_last_half"] <= 1e-5
    assert m["final_u_error"] <= 1e-3
    assert abs(result.d_hat[-1, 1] + 35.4) <= 0.05 * 35.4
    # without projection the X_uu estimate leaves [v/3, 3v] (so the projection did act)
    free = runs["lj08_fig7_14_robust"].d_hat[:, 1]
    assert free.min() < 3.0 * groups["d"][1]


# ------------------------------------------------------ step() == simulate()


@pytest.mark.parametrize("name", ["lj08_fig7_14_robust", "lj08_robust_rich_plant", "lj08_robust_projection"])
def test_step_loop_reproduces_simulate(name):
    sc = load_scenario(name, simulation={"duration": 30.0})
    result = auvpath.simulate(sc)
    built = sc.build()
    ctrl, plant, state = built.controller, built.plant, built.initial
    assert isinstance(ctrl, auvpath.RobustController)
    dt = sc["simulation.dt"]
    rows: dict[str, list] = {"F": [], "Gamma": [], "q_hat": [], "p_hat": [], "d_hat": [], "x": []}
    for _ in range(len(result)):
        rows["x"].append(state[0])
        F, Gamma = ctrl.step(state, dt)
        rows["F"].append(F)
        rows["Gamma"].append(Gamma)
        rows["q_hat"].append(ctrl.q_hat)
        rows["p_hat"].append(ctrl.p_hat)
        rows["d_hat"].append(ctrl.d_hat)
        state = plant.step(state, (F, Gamma), dt)
    for key, values in rows.items():
        np.testing.assert_allclose(np.array(values), result.arrays[key], rtol=1e-13, atol=1e-12, err_msg=key)
    assert tuple(ctrl.switches) == result.switches and sum(result.switches) > 0
    diagnostics = ctrl.diagnostics
    assert diagnostics["q_hat"] == ctrl.q_hat and diagnostics["switches"] == ctrl.switches
    # reset restores the initial estimates (from the controller's model)
    ctrl.reset()
    assert ctrl.switches == [0, 0, 0] and ctrl.mu == sc["initial.mu"]
    assert ctrl.p_hat == pytest.approx(_core.RobustController.p_of(built.model), rel=1e-15)
    assert ctrl.d_hat == pytest.approx(_core.RobustController.d_of(built.model), rel=1e-15)


def test_scenario_defaults_are_the_bindings():
    """The defaults the scenario fills in (and shows in to_dict) give the
    same run as RobustController with no options."""
    sc = load_scenario("lj08_fig7_14_exact", controller={"kind": "robust"}, simulation={"duration": 30.0})
    ctrl = sc["controller"]
    assert (ctrl["q1"], ctrl["q2"], ctrl["q3"]) == ([-0.1051, -0.0526], [-0.2534, -0.0676], [0.5, 0.7])
    assert ctrl["lambda_p"] == [30.0] * 7 and ctrl["lambda_d"] == [100.0] * 3
    assert (ctrl["variant"], ctrl["q3_rule"], ctrl["switching"], ctrl["dwell_time"]) == ("paper", "derived", True, 0.0)
    assert ctrl["hysteresis"] == [0.0] * 3 and ctrl["projection"] is False
    built = sc.build()
    bare = _core.RobustController(built.model, built.path, u_d=2.0)
    sim = sc["simulation"]
    out = _core.simulate_2d(built.plant, bare, built.initial, sim["dt"], sim["duration"])
    result = auvpath.simulate(sc)
    for key in ("y1", "Gamma", "q_hat", "p_hat", "d_hat"):
        np.testing.assert_array_equal(out[key], result.arrays[key], err_msg=key)
    assert out["switches"] == list(result.switches)


def test_q_rel_is_relative_to_the_controller_model():
    base = load_scenario("lj08_fig7_14_robust", simulation={"duration": 30.0})
    q1 = base.parameter_groups("controller")["q"][0]
    rel = base.with_overrides(controller={"q1_rel": [-0.3, 0.2]})
    assert "q1" not in rel["controller"] and rel["controller.q1_rel"] == [-0.3, 0.2]
    explicit = base.with_overrides(controller={"q1": sorted([q1 * 0.7, q1 * 1.2])})
    a, b = auvpath.simulate(rel), auvpath.simulate(explicit)
    np.testing.assert_array_equal(a.q_hat, b.q_hat)
    assert set(np.unique(a.q_hat[1:, 0])) == {q1 * 0.7, q1 * 1.2}
    assert Scenario(rel.to_dict()) == rel


# --------------------------------------------------------- model errors


def test_model_error_gives_plant_times_one_plus_e():
    sc = load_scenario("lj08_fig7_14_misestimated")
    built = sc.build()
    plant, model = built.plant.params, built.model.params
    for name, value in plant.items():
        expected = value * (1.0 + MODEL_ERROR[name])
        assert model[name] == pytest.approx(expected, rel=1e-15), name
    assert built.model.q1 == pytest.approx(-0.1222, abs=1e-4)
    # the normalised form keeps the errors, not the values, and round-trips
    d = sc.to_dict()
    assert d["controller"]["model_error"] == MODEL_ERROR
    assert d["controller"]["model"] == {"model": "infante"}
    assert Scenario(d) == sc


def test_model_error_with_partial_model_and_plant_override():
    sc = Scenario(robust(model={"Iz": 2500.0}, model_error={"m": 0.2}), default_name="t")
    sc = sc.with_overrides(**{"vehicle.m": 2000.0})
    params = sc.build().model.params
    assert params["m"] == pytest.approx(2400.0, rel=1e-15)  # the new plant m times 1.2
    assert params["Iz"] == 2500.0
    assert params["N_r"] == sc["vehicle.N_r"]
    assert sc["controller.model"]["Iz"] == 2500.0 and "m" not in sc["controller.model"]


def test_initial_estimates_come_from_the_controller_model():
    built = load_scenario("lj08_fig7_14_robust").build()
    assert built.controller.p_hat == pytest.approx(_core.RobustController.p_of(built.model), rel=1e-15)
    assert built.controller.d_hat == pytest.approx(_core.RobustController.d_of(built.model), rel=1e-15)
    result = auvpath.simulate("lj08_fig7_14_robust", simulation={"duration": 0.01})
    true = result.scenario.parameter_groups("vehicle")
    assert result.scenario.parameter_groups("controller")["d"][1] == pytest.approx(0.5 * true["d"][1])


@pytest.mark.parametrize(
    ("model_error", "model", "key", "fragments"),
    [
        ({"m": -1.0}, {}, "controller.model_error.m", ["(-1, inf)"]),
        ({"m": -1.5}, {}, "controller.model_error.m", ["out of range"]),
        ({"Y_v": 0.1}, {"Y_v": -300.0}, "controller.model_error.Y_v", ["controller.model.Y_v", "not both"]),
        ({"q3": 0.1}, {}, "controller.model_error.q3", ["unknown key"]),
        ({"N_r": True}, {}, "controller.model_error.N_r", ["number"]),
        ({"N_r": math.inf}, {}, "controller.model_error.N_r", ["finite"]),
    ],
)
def test_model_error_rejected(model_error, model, key, fragments):
    rejects(robust(model_error=model_error, model=model), key, *fragments)


def test_model_error_table_type_and_derived_range():
    rejects(robust(model_error=0.3), "controller.model_error", "table")
    # a model error that breaks q3 < 1 is reported by the core, under the section
    with pytest.raises(ConfigError) as info:
        Scenario(robust(model_error={"m": 0.1}, model={"Y_r": -5000.0}))
    assert info.value.key.startswith("controller.model") and "q3" in info.value.message


def test_model_error_works_for_every_kind():
    for kind in ("dynamic", "kinematic"):
        config = robust(model_error={"m": 0.3})
        config["controller"]["kind"] = kind
        assert Scenario(config).build().model.params["m"] == pytest.approx(2234.5 * 1.3)


# ------------------------------------------------------ robust: bad input


@pytest.mark.parametrize(
    ("controller", "key", "fragments"),
    [
        # empty bounds (lo >= hi): the core's check, section-qualified
        ({"q1": [-0.05, -0.13]}, "controller.q1", ["lo < hi"]),
        ({"q2": [-0.1, -0.1]}, "controller.q2", ["lo < hi"]),
        ({"q2_rel": [0.2, 0.2]}, "controller.q2_rel", ["lo < hi"]),
        # q3 bounds reaching 1
        ({"q3": [0.5, 1.0]}, "controller.q3", ["< 1"]),
        ({"q3_rel": [0.0, 1.0]}, "controller.q3_rel", ["< 1"]),
        # negative or non-finite lambda
        ({"lambda_p": [-1.0] + [30.0] * 6}, "controller.lambda_p", ["[0, inf)"]),
        ({"lambda_d": -1.0}, "controller.lambda_d", ["[0, inf)"]),
        ({"lambda_p": [math.inf] * 7}, "controller.lambda_p[0]", ["finite"]),
        ({"lambda_d": math.nan}, "controller.lambda_d", ["finite"]),
        # wrong list lengths
        ({"lambda_p": [30.0] * 6}, "controller.lambda_p", ["6 entries", "7 numbers"]),
        ({"lambda_d": [1.0, 2.0]}, "controller.lambda_d", ["3 numbers"]),
        ({"q1": [-0.13, -0.1, -0.05]}, "controller.q1", ["3 entries", "[lo, hi]"]),
        ({"hysteresis": [1e-7, 1e-7]}, "controller.hysteresis", ["3 numbers"]),
        ({"projection": True, "p_bounds": [[0.0, 1e4]] * 6, "projection_margin": 1.0}, "controller.p_bounds", ["7"]),
        (
            {"projection": True, "d_bounds": [[0.0, 1e4], [-100, 0, 1], [-200, 0]], "projection_margin": 1.0},
            "controller.d_bounds[1]",
            ["[lo, hi]"],
        ),
        # wrong types
        ({"q1": -0.1}, "controller.q1", ["[lo, hi]"]),
        ({"switching": 1}, "controller.switching", ["boolean"]),
        ({"hysteresis": True}, "controller.hysteresis", ["number"]),
        ({"variant": "fast"}, "controller.variant", ["'paper'", "'lyapunov'"]),
        ({"q3_rule": "printed"}, "controller.q3_rule", ["'derived'", "'lj08_printed'"]),
        # other ranges of the core
        ({"dwell_time": -0.1}, "controller.dwell_time", ["[0, inf)"]),
        ({"hysteresis": -1e-7}, "controller.hysteresis", ["[0, inf)"]),
        # one or the other
        ({"q1": [-0.13, -0.05], "q1_rel": [-0.5, 0.5]}, "controller.q1_rel", ["not both"]),
    ],
)
def test_robust_options_rejected(controller, key, fragments):
    rejects(robust(**controller), key, *fragments)


def test_projection_interval_must_contain_the_initial_estimate():
    model = Scenario(robust()).parameter_groups("controller")
    p_bounds = [sorted([v / 2, 2 * v]) for v in model["p"]]
    d_bounds = [sorted([v / 2, 2 * v]) for v in model["d"]]
    assert Scenario(robust(projection=True, p_bounds=p_bounds, d_bounds=d_bounds))  # valid
    bad_p = [list(b) for b in p_bounds]
    bad_p[3] = [0.0, 1.0]  # m_r q2 < 0 is outside
    err = rejects(robust(projection=True, p_bounds=bad_p, d_bounds=d_bounds), "controller.p_bounds", "initial")
    assert "entry 3" in err.message and "m_r_q2" in err.message
    bad_d = [list(b) for b in d_bounds]
    bad_d[1] = [-20.0, -10.0]  # X_uu = -35.4
    err = rejects(robust(projection=True, p_bounds=p_bounds, d_bounds=bad_d), "controller.d_bounds", "initial")
    assert "entry 1" in err.message and "X_uu" in err.message


def test_projection_keys():
    rejects(robust(p_bounds=[[0, 1]] * 7), "controller.p_bounds", "projection = true")
    rejects(robust(projection_margin=1.0), "controller.projection_margin", "projection = true")
    rejects(robust(projection=True), "controller.projection_margin", "missing", "p_bounds and d_bounds")
    rejects(robust(projection=True, projection_margin=0.0), "controller.projection_margin", "(0, inf)")
    rejects(robust(projection=True, projection_margin=-1.0), "controller.projection_margin", "(0, inf)")
    model = Scenario(robust()).parameter_groups("controller")
    p_bounds = [sorted([v / 2, 2 * v]) for v in model["p"]]
    d_bounds = [sorted([v / 2, 2 * v]) for v in model["d"]]
    both = robust(projection=True, p_bounds=p_bounds, d_bounds=d_bounds, projection_margin=1.0)
    rejects(both, "controller.projection_margin", "unused")
    # the margin fills whichever bounds are not given
    sc = Scenario(robust(projection=True, p_bounds=p_bounds, projection_margin=1.0))
    assert sc["controller.p_bounds"] == p_bounds and sc["controller.projection_margin"] == 1.0
    assert "d_bounds" not in sc["controller"]
    assert Scenario(sc.to_dict()) == sc


def test_margin_bounds_equal_explicit_bounds():
    """projection_margin = x is [v/(1+x), v(1+x)] sorted around each initial estimate."""
    base = load_scenario("lj08_robust_projection", simulation={"duration": 20.0})
    model = base.parameter_groups("controller")
    explicit = base.to_dict()
    del explicit["controller"]["projection_margin"]
    explicit["controller"]["p_bounds"] = [sorted([v / 3.0, v * 3.0]) for v in model["p"]]
    explicit["controller"]["d_bounds"] = [sorted([v / 3.0, v * 3.0]) for v in model["d"]]
    a, b = auvpath.simulate(base), auvpath.simulate(explicit)
    np.testing.assert_array_equal(a.d_hat, b.d_hat)
    np.testing.assert_array_equal(a.p_hat, b.p_hat)


def test_robust_options_only_for_the_robust_kind():
    for key, value in (("q1", [-0.1, -0.05]), ("lambda_p", 1.0), ("hysteresis", 0.0), ("projection", True)):
        config = robust(**{key: value})
        config["controller"]["kind"] = "dynamic"
        rejects(config, f"controller.{key}", "robust")


def test_scalar_and_vector_options_normalised():
    sc = Scenario(robust(lambda_p=5, lambda_d=[1, 2, 3], hysteresis=1e-7, dwell_time=0.05))
    assert sc["controller.lambda_p"] == [5.0] * 7 and sc["controller.lambda_d"] == [1.0, 2.0, 3.0]
    assert sc["controller.hysteresis"] == [1e-7] * 3
    assert all(isinstance(v, float) for v in sc["controller.lambda_p"])
    assert Scenario(sc.to_dict()) == sc


def test_changing_kind_drops_the_robust_options():
    sc = load_scenario("lj08_robust_hysteresis").with_overrides(controller={"kind": "dynamic"})
    assert sc["controller.kind"] == "dynamic" and "hysteresis" not in sc["controller"] and "q1" not in sc["controller"]
    assert sc["controller.model_error"] == MODEL_ERROR
    np.testing.assert_array_equal(
        auvpath.simulate(sc, simulation={"duration": 20.0}).y1,
        auvpath.simulate("lj08_fig7_14_misestimated", simulation={"duration": 20.0}).y1,
    )


# ------------------------------------------------------------- warnings


def test_bounds_not_containing_the_model_value_warn():
    # LJ08's q1 bounds [-0.1051, -0.0526] do not contain the misestimated q1 = -0.1222
    with pytest.warns(AuvPathWarning, match=r"controller\.q1 = \[-0\.1051, -0\.0526\].*-0\.1222") as record:
        sc = load_scenario("lj08_fig7_14_misestimated", controller={"kind": "robust"})
    assert len(record) == 1
    assert record[0].filename == __file__  # attributed to the caller, not to auvpath
    assert "q1" in str(record[0].message) and "Y_v/m_v" in str(record[0].message)
    assert sc["controller.q1"] == [-0.1051, -0.0526]  # allowed: the user may know better
    with pytest.warns(AuvPathWarning, match=r"controller\.q2_rel = \[0\.1, 0\.5\]"):
        Scenario(robust(q2_rel=[0.1, 0.5]))
    with pytest.warns(AuvPathWarning, match=r"controller\.q3 = \[0\.6, 0\.7\].*0\.5395"):
        Scenario(robust(q3=[0.6, 0.7]))


def test_the_warning_is_a_user_warning():
    assert issubclass(AuvPathWarning, UserWarning)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AuvPathWarning)
        assert Scenario(robust(q3=[0.6, 0.7]))["controller.q3"] == [0.6, 0.7]


# --------------------------------------------------------- richer plant


def test_richer_plant_scenario_keys():
    sc = load_scenario("lj08_robust_rich_plant")
    assert (sc["vehicle.munk"], sc["vehicle.N_rr"], sc["vehicle.surge_coriolis"]) == (150.0, -500.0, True)
    plant = sc.build().plant
    assert isinstance(plant, auvpath.InfanteRich)
    assert plant.params["munk"] == 150.0 and plant.params["surge_coriolis"] is True
    # the controller's model stays a plain Infante parameter set
    assert set(sc["controller.model"]) == {"model"} and isinstance(sc.build().model, auvpath.Infante)
    defaults = Scenario({"path": {"kind": "line", "start": [0, 0], "heading": 0}, "vehicle": {"model": "infante_rich"}})
    rich = _core.InfanteRich(_core.Infante()).params
    assert {k: defaults[f"vehicle.{k}"] for k in ("munk", "N_rr", "surge_coriolis")} == {
        k: rich[k] for k in ("munk", "N_rr", "surge_coriolis")
    }
    off = sc.with_overrides(vehicle={"surge_coriolis": False, "munk": 0.0, "N_rr": 0.0}, simulation={"duration": 20.0})
    assert off.build().plant.params["surge_coriolis"] is False
    # with every extra term off, the richer plant keeps only its sign-correct surge drag:
    # at u > 0 the same as the Infante plant
    plain = off.with_overrides(vehicle={"model": "infante"})
    assert "munk" not in plain["vehicle"]
    np.testing.assert_allclose(auvpath.simulate(off).y1, auvpath.simulate(plain).y1, rtol=0, atol=1e-9)


@pytest.mark.parametrize(
    ("vehicle", "controller", "key", "fragments"),
    [
        ({"munk": 100.0}, {}, "vehicle.munk", ["infante_rich"]),
        ({"model": "infante_rich", "munk": math.nan}, {}, "vehicle.munk", ["finite"]),
        ({"model": "infante_rich", "N_rr": "big"}, {}, "vehicle.N_rr", ["number"]),
        ({"model": "infante_rich", "surge_coriolis": 1}, {}, "vehicle.surge_coriolis", ["boolean"]),
        ({"model": "infante_rich", "N_rrr": 1.0}, {}, "vehicle.N_rrr", ["unknown key"]),
        ({"model": "infante_rich"}, {"kind": "kinematic"}, "controller.kind", ["infante"]),
        ({"model": "infante_rich"}, {"model": {"model": "infante_rich"}}, "controller.model.model", ["'infante'"]),
        ({"model": "infante_rich"}, {"model": {"munk": 1.0}}, "controller.model.munk", ["unknown key"]),
    ],
)
def test_richer_plant_rejected(vehicle, controller, key, fragments):
    config = {"path": {"kind": "line", "start": [0, 0], "heading": 0}, "vehicle": vehicle, "controller": controller}
    rejects(config, key, *fragments)


# ------------------------------------------------------ results and plots


def test_result_carries_estimates_and_switches(runs, tmp_path):
    result = runs["lj08_fig7_14_robust"]
    n = len(result)
    assert result.q_hat.shape == (n, 3) and result.p_hat.shape == (n, 7) and result.d_hat.shape == (n, 3)
    assert result.switches == tuple(result.info["switches"]) and len(result.switches) == 3
    m = result.metrics()
    assert m["switches"] == sum(result.switches)
    assert runs["lj08_fig7_14_exact"].switches is None and runs["lj08_fig7_14_exact"].metrics()["switches"] is None
    # each q-hat_i only takes its two bounds
    for i, q in enumerate(("q1", "q2", "q3")):
        assert set(np.unique(result.q_hat[:, i])) <= {*result.scenario[f"controller.{q}"]}
    result.to_npz(tmp_path / "r.npz")
    back = auvpath.Result.from_npz(tmp_path / "r.npz")
    assert back.switches == result.switches
    np.testing.assert_array_equal(back.p_hat, result.p_hat)


def test_estimate_errors(runs):
    exact = runs["lj08_fig7_14_exact"].estimate_errors()
    assert all(abs(v) < 1e-12 for group in exact.values() for v in group.values())
    mis = runs["lj08_fig7_14_misestimated"].estimate_errors()  # the model's constant values: e itself
    assert mis["d"]["X_uu"] == pytest.approx(-0.5) and mis["d"]["X_vv"] == pytest.approx(0.35)
    assert mis["p"]["N_v"] == pytest.approx(-0.4) and mis["p"]["N_r"] == pytest.approx(-0.45)
    rob = runs["lj08_fig7_14_robust"].estimate_errors()
    assert abs(rob["d"]["X_uu"]) < 0.05
    assert set(rob) == {"q", "p", "d"} and list(rob["p"]) == list(auvpath.PARAMETER_GROUPS["p"])


def test_chattering_in_steady_state(runs):
    """Gamma chatters in steady state (the switching), the dynamic controller's
    Gamma does not; F does not chatter (its law does not involve q-hat).
    Measured over the last half: TV Gamma 1348 N m robust vs 7.0 exact."""
    robust_m, exact = runs["lj08_fig7_14_robust"].metrics(), runs["lj08_fig7_14_exact"].metrics()
    assert robust_m["tv_Gamma_last_half"] > 50 * exact["tv_Gamma_last_half"]
    assert robust_m["tv_F_last_half"] < 2 * exact["tv_F_last_half"]


def test_cli_run_robust(tmp_path, capsys):
    from auvpath.cli import main

    out = tmp_path / "robust"
    assert main(["run", "lj08_fig7_14_robust", "--out", str(out), "--set", "simulation.duration=20"]) == 0
    stdout = capsys.readouterr().out
    assert "q-hat switches" in stdout
    for name in ("p_hat.png", "q_hat.png", "d_hat.png", "controls.png"):
        assert (out / name).stat().st_size > 1000, name
    report = json.loads((out / "metrics.json").read_text())
    assert report["metrics"]["switches"] > 0
    assert set(report["estimate_errors"]) == {"q", "p", "d"}
    assert report["config"]["controller"]["model_error"] == MODEL_ERROR


# ------------------------------------------------ the documentation's numbers
#
# Every number of the robust controller's page (docs/controllers/robust.md,
# "Options and measured results") is produced here and compared at the
# precision it is printed with: the measured table is read from the page
# itself, cell by cell; the prose numbers are formatted as the page prints
# them and looked up in its text.

DOCS_PAGE = (
    __import__("pathlib").Path(__file__).resolve().parents[1] / "docs" / "controllers" / "robust.md"
).read_text(encoding="utf-8")
ROBUST_SECTION = DOCS_PAGE[DOCS_PAGE.index("## Options and measured results") :]


def _printed(value: float | None, cell: str) -> bool:
    """Whether ``value`` rounds to the table ``cell`` at the cell's own
    precision ("—" for None; "1.9e−7": two significant digits; "14.73": two
    decimals; "2190": integer)."""
    cell = cell.strip().replace("\u2212", "-")
    if cell == "\u2014":
        return value is None
    if value is None:
        return False
    if "e" in cell:
        mantissa, exponent = cell.split("e")
        digits = len(mantissa.replace("-", "").replace(".", ""))
        ours_m, ours_e = f"{value:.{digits - 1}e}".split("e")
        return ours_m == mantissa and int(ours_e) == int(exponent)
    decimals = len(cell.split(".")[1]) if "." in cell else 0
    return f"{value:.{decimals}f}" == cell


def test_printed_helper():
    assert _printed(1.92e-7, "1.9e\u22127") and not _printed(1.96e-7, "1.9e\u22127")
    assert _printed(14.734, "14.73") and not _printed(14.736, "14.73")
    assert _printed(2190, "2190") and not _printed(2191, "2190") and _printed(None, "\u2014")


TABLE_COLUMNS = ("settling_time", "rms_y1_last_half", "final_u_error", "switches", "tv_Gamma_last_half")


def test_docs_robust_table(runs):
    """The page's measured table, every cell (auvpath compare of the
    seven bundled LJ08 scenarios: the same metrics as Result.metrics())."""
    lines = [line for line in ROBUST_SECTION.splitlines() if line.startswith("| `lj08_")]
    assert len(lines) == len(LJ08)
    seen = []
    for line in lines:
        cells = [c.strip() for c in line.strip("|").split("|")]
        name = cells[0].split("`")[1]
        seen.append(name)
        m = runs[name].metrics()
        for key, cell in zip(TABLE_COLUMNS, cells[1:], strict=True):
            assert _printed(m[key], cell), f"{name} {key}: measured {m[key]!r}, docs {cell!r}"
    assert sorted(seen) == sorted(LJ08)


def _in_docs(text: str) -> None:
    """``text`` is in the page's measured-results section (line breaks read as spaces)."""
    assert text in " ".join(ROBUST_SECTION.split()), f"docs/controllers/robust.md does not say {text!r}"


def test_docs_robust_prose_numbers(runs):
    """The numbers of the page's paragraph under the table."""
    robust_run, mis = runs["lj08_fig7_14_robust"], runs["lj08_fig7_14_misestimated"]
    rms = robust_run.metrics()["rms_y1_last_half"]
    # "removes the steady error ... (≈460× in RMS y1)": two significant digits
    _in_docs(f"(≈{_sig(mis.metrics()['rms_y1_last_half'] / rms, 2):.0f}× in RMS y1)")
    # "identifies X_uu (−35.39994 vs −35.4)": seven significant digits
    _in_docs(
        f"X_uu ({robust_run.d_hat[-1, 1]:.5f} vs {robust_run.scenario['vehicle.X_uu']:.1f})".replace("-", "\u2212")
    )
    # "the three q̂ switch together ≈5.6 times a second": switches per second
    # of each q̂ over the last half (steady state), every switch of one a
    # switch of all three
    t, q = robust_run.t, robust_run.q_hat
    late = t[1:] >= t[-1] / 2
    switched = np.diff(q, axis=0) != 0
    rates = switched[late].sum(axis=0) / (t[-1] / 2)
    assert np.all(switched[late].any(axis=1) == switched[late].all(axis=1)), "the q-hat switch together"
    assert np.ptp(rates) == 0.0
    _in_docs(f"together ≈{rates[0]:.1f} times a second")
    # "Γ jumps by ≈2 N·m peak-to-peak (the inset of controls.png)": max - min
    # of Γ over the last 5 s, one significant digit
    tail = t >= t[-1] - 5.0
    _in_docs(f"Γ jumps by ≈{np.ptp(robust_run.Gamma[tail]):.1g} N·m peak-to-peak")
    # "F does not chatter": its total variation over the last half is the
    # dynamic controller's (test_chattering_in_steady_state)
    # "Hysteresis cuts the switches 12× at a 400× larger |y1|": two and one
    # significant digits
    hyst = runs["lj08_robust_hysteresis"]
    cut = sum(robust_run.switches) / sum(hyst.switches)
    larger = hyst.metrics()["rms_y1_last_half"] / rms
    _in_docs(f"cuts the switches {_sig(cut, 2):.0f}× at a {_sig(larger, 1):.0f}× larger |y1|")
    # "On the richer plant the dynamic controller with the misestimated model
    # keeps 2.1e−4 m RMS; the robust one 9.5e−7 m."
    dyn = runs["rich_misestimated"].metrics()["rms_y1_last_half"]
    rich = runs["lj08_robust_rich_plant"].metrics()["rms_y1_last_half"]
    _in_docs(f"keeps {_sci(dyn)} m RMS; the robust one {_sci(rich)} m")


def _sig(value: float, digits: int) -> float:
    """``value`` rounded to ``digits`` significant digits."""
    return float(f"{value:.{digits}g}")


def _sci(value: float) -> str:
    """Two significant digits as the page writes them: 2.1e−4."""
    mantissa, exponent = f"{value:.1e}".split("e")
    return f"{mantissa}e{int(exponent)}".replace("-", "\u2212")


def test_docs_lambda_p_and_projection_margin_numbers():
    """The defaults table's reasons: the steady RMS y1 of lj08_fig7_14_robust
    at λ_p = 20, 30 (the default), 50; and the surge-speed error a projection
    margin below 1 leaves (it excludes the true X_uu, twice the model's)."""
    rms = {
        lp: auvpath.simulate("lj08_fig7_14_robust", controller={"lambda_p": lp}).metrics()["rms_y1_last_half"]
        for lp in (20.0, 30.0, 50.0)
    }
    _in_docs(f"{_sci(rms[20.0])} m (λ_p = 20), {_sci(rms[30.0])} (30), {_sci(rms[50.0])} (50)")
    ue = {
        margin: auvpath.simulate("lj08_robust_projection", controller={"projection_margin": margin}).metrics()[
            "final_u_error"
        ]
        for margin in (0.5, 0.9)
    }
    _in_docs(f"leaves a surge-speed error of {_sci(ue[0.5])} m/s at margin 0.5 ({_sci(ue[0.9])} at 0.9)")


def test_docs_default_bounds_and_misestimation(runs):
    """The defaults table: the q bounds are the true q scaled x1.2/x0.6 (q1)
    and x1.5/x0.4 (q2), to the printed four decimals; "every parameter is
    misestimated by 30-50 %"; "p-hat does not converge to the true values"
    (its relative errors at the end of lj08_fig7_14_robust stay above 10 %
    for some entries while d-hat's X_uu is identified)."""
    sc = load_scenario("lj08_fig7_14_exact", controller={"kind": "robust"})
    q1, q2, _ = sc.parameter_groups("vehicle")["q"]
    # within one unit of the fourth decimal (LJ08 scaled the q rounded to four)
    assert sc["controller.q1"] == pytest.approx([q1 * 1.2, q1 * 0.6], abs=1e-4)
    assert sc["controller.q2"] == pytest.approx([q2 * 1.5, q2 * 0.4], abs=1e-4)
    _in_docs("[−0.1051, −0.0526], [−0.2534, −0.0676], [0.5, 0.7]")
    assert all(0.3 <= abs(e) <= 0.5 for e in MODEL_ERROR.values())
    _in_docs("every parameter is misestimated by 30–50 %")
    errors = runs["lj08_fig7_14_robust"].estimate_errors()
    assert max(abs(v) for v in errors["p"].values()) > 0.1
    assert abs(errors["d"]["X_uu"]) < 1e-4
