"""The 3-D LOS controller in the scenario format (``controller.kind = "los"`` with
``vehicle.model = "do_pan"``, SPEC section 12); the law itself is tested in
crates/auv-core/tests/los3.rs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from auvpath import ConfigError, Scenario, _core, load_scenario, simulate
from helpers import rejects

LINE3 = {"kind": "line3d", "start": [0.0, 5.0, 50.0], "direction": [1.0, 0.0, 0.0]}
#: Z21 Case 1, start a (SPEC section 11).
CASE1 = {"x": 10.0, "y": 10.0, "z": 55.0, "u": 3.0, "varpi": 10.0}


def _scenario(controller: dict, **more) -> dict:
    return {
        "vehicle": {"model": "do_pan"},
        "path": LINE3,
        "controller": {"kind": "los", **controller},
        "initial": CASE1,
        **more,
    }


def test_defaults_come_from_the_core():
    sc = Scenario(_scenario({}))
    los3 = _core.presets()["controller"]["los3"]
    assert set(los3) == set(sc["controller"]) - {"kind", "model", "model_error"}
    for key, value in los3.items():
        assert sc[f"controller.{key}"] == value
    assert sc["controller.projection_bound"] == pytest.approx(math.radians(20))
    assert sc.controller_config() == "alos"


@pytest.mark.parametrize(("guidance", "estimates"), [("alos", ("beta_hat", "alpha_hat")), ("ilos", ("y_int", "z_int"))])
def test_results_carry_the_guidance(guidance, estimates):
    res = simulate(Scenario(_scenario({"guidance": guidance}, simulation={"duration": 100.0})))
    assert res.ok, res.message
    for key in ("psi_d", "theta_d", *estimates):
        assert res.arrays[key].shape == res.t.shape
    other = {"beta_hat", "alpha_hat", "y_int", "z_int"} - set(estimates)
    assert not other & set(res.arrays)
    # The autopilots track the LOS references and the vehicle is on the line.
    assert abs(res.psi[-1] - res.arrays["psi_d"][-1]) < 1e-3
    assert abs(res.theta[-1] - res.arrays["theta_d"][-1]) < 1e-3
    assert res.metrics()["final_cross_track"] < 0.05
    # The columns the LOS controller does not have are NaN, not zeros that look like data.
    for key in ("psi_app", "theta_app", "alphadot", "betadot", "V"):
        assert np.isnan(res.arrays[key]).all()


def test_the_binding_matches_its_stepping():
    """simulate_3d records what step() computes, tick by tick."""
    sc = Scenario(_scenario({"guidance": "alos"}, simulation={"dt": 0.05, "duration": 2.0}))
    built = sc.build()
    res = simulate(sc)
    ctrl = built.controller
    x = list(built.initial)
    for k in range(5):
        cmd = ctrl.step(x, 0.05)
        d = ctrl.diagnostics
        assert cmd == pytest.approx((res.tau_u[k], res.tau_q[k], res.tau_r[k]), rel=1e-12, abs=1e-9)
        assert d["beta_hat"] == res.arrays["beta_hat"][k] and d["psi_d"] == res.arrays["psi_d"][k]
        x = built.plant.step(x, cmd, 0.05, t=0.05 * k)


def test_bad_keys_are_named():
    rejects(_scenario({"guidance": "plos"}), "controller.guidance", "'alos'")
    rejects(_scenario({"lookahead_h": 0.0}), "controller.lookahead_h")
    rejects(_scenario({"gamma_v": -1.0}), "controller.gamma_v")
    rejects(_scenario({"projection_bound": 2.0}), "controller.projection_bound", "(0, pi/2)")
    rejects(_scenario({"k_i_theta": -1.0}), "controller.k_i_theta")
    rejects(_scenario({"config": "practical"}), "controller.config", "3-D LOS")
    rejects(_scenario({"lookahead": 10.0}), "controller.lookahead", "3-D LOS")
    rejects(_scenario({"model_error": {"m11": float("nan")}}), "controller.model_error.m11")
    with pytest.raises(ConfigError) as e:
        _core.Los3Controller(_core.DoPan(), _core.Line3([0, 0, 0], [1, 0, 0]), kappa_h=0.0)
    assert e.value.key == "kappa_h"


def test_the_2d_los_kind_is_still_2d():
    sc = Scenario({"path": {"kind": "line", "start": [0.0, 0.0], "heading": 0.0}, "controller": {"kind": "los"}})
    assert sc.dimension == 2 and isinstance(sc.build().controller, _core.LosController)
    assert isinstance(Scenario(_scenario({})).build().controller, _core.Los3Controller)


def test_overriding_the_kind_of_a_bundled_3d_scenario():
    """The fuzzy keys are dropped when an override switches a Z21 scenario to LOS."""
    sc = load_scenario("z21_case1_a_practical", **{"controller.kind": "los"})
    assert sc["controller.kind"] == "los" and "config" not in sc["controller"]
    assert sc["controller.u_d"] == 4.0


def test_metrics_3d_current_definitions():
    """steady_*, crab_* are means over the last 20 %; the estimates are the final ones
    (ILOS: the angles its integrators supply)."""
    n = 101
    t = np.arange(n, dtype=float)
    arrays = {name: np.zeros(n) for name in _core.COLUMNS_3D}
    arrays.update(t=t, u=np.full(n, 4.0), u_d=np.full(n, 4.0), vt=np.full(n, 4.0))
    arrays["ye"] = np.where(t >= 80.0, 0.2, 5.0)
    arrays["beta"] = np.where(t >= 80.0, 0.07, 1.0)
    arrays["y_int"] = np.linspace(0.0, 3.0, n)
    arrays["z_int"] = np.linspace(0.0, -1.0, n)
    from auvpath import Result

    sc = Scenario(_scenario({"guidance": "ilos"}))
    m = Result(arrays, scenario=sc).metrics()
    assert m["steady_ye"] == pytest.approx(0.2) and m["crab_beta"] == pytest.approx(0.07)
    assert m["steady_ze"] == 0.0 and m["crab_alpha"] == 0.0
    assert m["beta_hat"] == pytest.approx(math.atan(0.3 * 3.0 / 15.0))
    assert m["alpha_hat"] == pytest.approx(math.atan(-0.3 / 15.0))
    fuzzy = Result(arrays, scenario=load_scenario("z21_case1_a_practical")).metrics()
    assert fuzzy["beta_hat"] is None and fuzzy["alpha_hat"] is None


def test_the_current_table_only_under_a_current():
    import auvpath

    short = {"simulation.duration": 5.0}
    still = auvpath.compare("z21_case1_a_practical", **short).to_markdown()
    assert "Under a current" not in still
    cmp = auvpath.compare(["z21_case1_current_alos", "z21_case1_current_fuzzy"], **short)
    assert "## Under a current" in cmp.to_markdown()
    assert [row["config"] for row in cmp.table()] == ["alos", "practical"]


def test_figures_of_a_los_run(tmp_path):
    from auvpath.plots import save_figures

    res = simulate("z21_case1_current_alos", **{"simulation.duration": 5.0})
    names = {p.stem for p in save_figures(res, tmp_path, dpi=30)}
    assert "los" in names and "adaptive" not in names
    fuzzy = simulate("z21_case1_current_fuzzy", **{"simulation.duration": 1.0})
    assert "adaptive" in {p.stem for p in save_figures(fuzzy, tmp_path / "f", dpi=30)}
