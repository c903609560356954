"""The 2-D LOS controller in the scenario format (``controller.kind = "los"``,
SPEC section 12); the law itself is tested in crates/auv-core/tests/los.rs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from auvpath import Scenario, _core, simulate
from helpers import rejects

LINE = {"kind": "line", "start": [0.0, 0.0], "heading": 0.0}


def _cross_current(guidance: str, **controller) -> object:
    return simulate(
        Scenario(
            {
                "path": LINE,
                "controller": {"kind": "los", "guidance": guidance, "u_d": 1.5, **controller},
                "disturbance": {"kind": "current", "velocity": [0.0, 0.3]},
                "initial": {"y": -20.0},
                "simulation": {"dt": 0.05, "duration": 400.0},
            }
        )
    )


def test_defaults_come_from_the_core():
    sc = Scenario({"path": LINE, "controller": {"kind": "los"}})
    los = _core.presets()["controller"]["los"]
    for key, value in los.items():
        assert sc[f"controller.{key}"] == value
    assert sc["controller.lookahead"] == 10.0 and sc["controller.beta_max"] == pytest.approx(math.radians(20))


@pytest.mark.parametrize(("guidance", "estimate"), [("plos", None), ("ilos", "y_int"), ("alos", "beta_hat")])
def test_results_carry_the_guidance(guidance, estimate):
    res = simulate(Scenario({"path": LINE, "controller": {"kind": "los", "guidance": guidance}, "initial": {"y": 3.0}}))
    assert res.ok
    for key in ("psi_d", "r_d"):
        assert res.arrays[key].shape == res.t.shape
    assert [k for k in ("y_int", "beta_hat") if k in res.arrays] == ([estimate] if estimate else [])
    # ψ̃ → 0: the autopilot tracks the LOS heading.
    assert abs(res.psi[-1] - res.arrays["psi_d"][-1]) < 1e-3


def test_cross_current_numbers_through_the_scenario_format():
    """The issue's straight-line numbers, as the core test measures them."""
    plos = _cross_current("plos")
    tail = plos.t >= 320.0
    want = 10.0 * math.tan(math.asin(0.3 / np.mean(plos.u[tail])))
    assert np.mean(plos.y1[tail]) == pytest.approx(want, rel=0.05)
    alos = _cross_current("alos")
    assert abs(np.mean(alos.y1[alos.t >= 320.0])) <= 0.01
    assert alos.arrays["beta_hat"][-1] == pytest.approx(math.asin(0.3 / 1.5), rel=0.05)


def test_bad_los_keys_are_named():
    rejects({"path": LINE, "controller": {"kind": "los", "guidance": "pure"}}, "controller.guidance")
    rejects({"path": LINE, "controller": {"kind": "los", "lookahead": 0.0}}, "controller.lookahead")
    rejects({"path": LINE, "controller": {"kind": "los", "beta_max": 3.0}}, "controller.beta_max", "(0, pi/2)")
    rejects({"path": LINE, "controller": {"kind": "los", "k1": 1.0}}, "controller.k1", "not used by the los")
