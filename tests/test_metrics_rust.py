"""The 2-D metrics are computed in Rust (``auv_core::metrics``), once, for
``Result.metrics()`` and for the sweep's batch kernel (issue 11).

The reference here is an independent numpy transcription of the
definitions (the metrics' docstring): the Rust values must agree to the
rounding of a different summation order, and the batch kernel's metric
columns must equal ``Result.metrics()`` exactly (one implementation).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from auvpath import Result, _core, load_scenario, simulate
from auvpath.results.result import METRIC_ORDER_2D

SHORT = {"simulation.duration": 20.0}
CASES = [
    ("ls07_fig3_6", SHORT),
    ("lj08_fig7_14_misestimated", SHORT),
    ("lj08_fig7_14_robust", SHORT),
    ("ls07_fig3_6", {**SHORT, "controller.kind": "kinematic"}),
    ("line_current_alos", {}),
    ("line_current_ilos", {}),
    # fails in flight: a truncated run (no settling time, the samples before)
    ("ls07_fig3_6", {"simulation.duration": 5.0, "simulation.dt": 0.05, "controller.k3": 1000.0}),
]


def _reference(r: Result, threshold: float = 0.1) -> dict[str, object]:
    """The definitions in numpy (pairwise sums: equal to the Rust values
    within a few ulps, not bit for bit)."""
    a = r.arrays
    t, n = a["t"], len(r)
    inside = (np.abs(a["y1"]) < threshold) & (np.abs(a["s1"]) < threshold)
    settling = None
    if r.ok and inside[-1]:
        out = np.flatnonzero(~inside)
        settling = float(t[out[-1] + 1 if out.size else 0])
    half = t >= 0.5 * (t[0] + t[-1])
    tail = t >= t[0] + 0.8 * (t[-1] - t[0])
    u_d = r.scenario["controller.u_d"]
    estimate = None
    if "beta_hat" in a:
        estimate = float(a["beta_hat"][-1])
    elif "y_int" in a:
        sc = r.scenario
        estimate = float(np.arctan(sc["controller.kappa"] * a["y_int"][-1] / sc["controller.lookahead"]))
    min_vt, min_den = float(np.min(a["vt"])), float(np.min(a["denominator"]))
    assert n
    return {
        "settling_time": settling,
        "final_s1": float(a["s1"][-1]),
        "final_y1": float(a["y1"][-1]),
        "final_u_error": float(abs(a["u"][-1] - u_d)),
        "rms_y1_last_half": float(np.sqrt(np.mean(a["y1"][half] ** 2))),
        "rms_u_error_last_half": float(np.sqrt(np.mean((a["u"] - u_d)[half] ** 2))),
        "peak_F": float(np.max(np.abs(a["F"]))),
        "peak_Gamma": float(np.max(np.abs(a["Gamma"]))),
        "tv_F": float(np.sum(np.abs(np.diff(a["F"])))),
        "tv_Gamma": float(np.sum(np.abs(np.diff(a["Gamma"])))),
        "tv_F_last_half": float(np.sum(np.abs(np.diff(a["F"][half])))),
        "tv_Gamma_last_half": float(np.sum(np.abs(np.diff(a["Gamma"][half])))),
        "steady_y1": float(np.mean(a["y1"][tail])),
        "crab_angle": float(-np.mean(a["psi_e"][tail])),
        "crab_estimate": estimate,
        "min_vt": min_vt,
        "min_denominator": min_den,
        "vt_positive": min_vt > 0,
        "denominators_positive": min_den > 0,
    }


@pytest.fixture(scope="module", params=range(len(CASES)), ids=[f"{c[0]}-{i}" for i, c in enumerate(CASES)])
def run(request):
    name, over = CASES[request.param]
    return simulate(name, **over)


def test_rust_metrics_follow_the_definitions(run):
    m, ref = run.metrics(), _reference(run)
    for k, want in ref.items():
        got = m[k]
        if want is None or isinstance(want, bool):
            assert got == want, k
        else:
            assert got == pytest.approx(want, rel=1e-12, abs=1e-12), k
    assert m["samples"] == len(run) and m["status"] == run.status


def test_the_cases_cover_the_branches():
    runs = [simulate(name, **over) for name, over in CASES]
    ms = [r.metrics() for r in runs]
    assert any(m["settling_time"] is not None for m in ms)
    assert any(not r.ok for r in runs)
    with_estimate = [r for r, m in zip(runs, ms, strict=True) if m["crab_estimate"] is not None]
    assert sorted("beta_hat" in r.arrays for r in with_estimate) == [False, True]  # ILOS and ALOS


def test_the_batch_kernel_metrics_are_result_metrics():
    scenarios = [load_scenario(name, **over) for name, over in CASES]
    built = [sc.build() for sc in scenarios]
    sims = [sc["simulation"] for sc in scenarios]
    ilos = [
        (sc["controller.kappa"], sc["controller.lookahead"]) if sc["controller.kind"] == "los" else None
        for sc in scenarios
    ]
    kw = {
        "currents": [b.current for b in built],
        "u_d": [sc["controller.u_d"] for sc in scenarios],
        "ilos": ilos,
    }
    args = (
        [b.plant for b in built],
        [b.controller for b in built],
        [b.initial for b in built],
        [s["dt"] for s in sims],
        [s["duration"] for s in sims],
        [s["substeps"] for s in sims],
    )
    out = _core.simulate_batch_2d(*args, threads=2, **kw)
    lean = _core.simulate_batch_2d(*args, threads=1, arrays=False, **kw)
    assert "t" not in lean and list(lean["offsets"]) == [0] * (len(CASES) + 1)
    assert list(lean["samples"]) == list(np.diff(out["offsets"]))
    # The metrics-only runs record nothing (the metrics are accumulated as
    # they go): what they keep of the loop is still the recorded runs'.
    for k in ("status", "message", "fail_step", "psi_wraps", "switches"):
        assert lean[k] == out[k], k
    assert any(s is not None and sum(s) for s in lean["switches"])  # a robust run that switched
    assert sorted(out["metrics"]) == sorted(METRIC_ORDER_2D) == sorted([*_core.METRICS_2D, *_core.METRIC_FLAGS_2D])
    for j, (name, over) in enumerate(CASES):
        m = simulate(name, **over).metrics()
        for k in METRIC_ORDER_2D:
            for table in (out["metrics"], lean["metrics"]):
                got = table[k][j]
                if m[k] is None:
                    assert math.isnan(got), (name, k)
                else:
                    assert got == float(m[k]), (name, k)  # the one implementation: exact


def test_metrics_of_partial_arrays():
    # A Result made of some arrays: the metrics of the missing ones are None.
    r = Result({"t": [0.0, 1.0, 2.0], "y1": [1.0, 0.05, 0.0]})
    m = r.metrics()
    assert m["final_y1"] == 0.0 and m["settling_time"] is None  # no s1
    assert m["rms_y1_last_half"] == pytest.approx(math.sqrt(0.05**2 / 2))
    assert m["peak_F"] is None and m["final_u_error"] is None and m["vt_positive"] is False
    empty = Result({"t": [], "y1": []}).metrics()
    assert empty["samples"] == 0 and empty["final_y1"] is None
    with pytest.raises(ValueError, match="samples"):
        _core.metrics_2d({"t": np.zeros(3)}, 4, True)
