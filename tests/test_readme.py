"""The README's Python examples run as written, and what they compute is
compared: the quick start's files and runs, and each step-by-step loop
against ``simulate()`` of the same scenario, bit for bit."""

from __future__ import annotations

import re
from pathlib import Path

import auvpath
import numpy as np
import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
BLOCKS = re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), flags=re.DOTALL)


def _block(marker: str) -> str:
    """The one README Python block containing ``marker``."""
    found = [b for b in BLOCKS if marker in b]
    assert len(found) == 1, f"{marker!r} in {len(found)} blocks"
    return found[0]


def _exec(block: str, tmp_path, monkeypatch) -> dict:
    """Run a README block in a fresh namespace (in tmp_path: examples may
    write files) and return the namespace."""
    import matplotlib

    matplotlib.use("Agg")
    monkeypatch.chdir(tmp_path)
    namespace: dict = {"__name__": "__readme__"}
    exec(compile(block, "README.md python block", "exec"), namespace)  # noqa: S102
    return namespace


QUICK_START = "res.to_npz("
OWN_LOOP_2D = "DynamicController(plant"
OWN_LOOP_3D = "built.plant.step("


def test_every_python_block_is_compared_below():
    assert len(BLOCKS) == 3
    for block in BLOCKS:
        assert sum(marker in block for marker in (QUICK_START, OWN_LOOP_2D, OWN_LOOP_3D)) == 1


def test_quick_start(tmp_path, monkeypatch):
    ns = _exec(_block(QUICK_START), tmp_path, monkeypatch)
    res, faster = ns["res"], ns["faster"]
    assert res.ok and res.scenario.name == "ls07_fig3_6"
    assert res.metrics()["settling_time"] is not None
    back = auvpath.Result.from_npz(tmp_path / "ls07.npz")  # written by the block
    for name, values in res.arrays.items():
        np.testing.assert_array_equal(back.arrays[name], values, err_msg=name)
    assert faster.scenario["controller.k1"] == 2.0 and res.scenario["controller.k1"] == 1.0
    assert not np.array_equal(faster.y1, res.y1)


def test_own_loop_equals_simulate_bit_for_bit(tmp_path, monkeypatch):
    """The README's 2-D loop (10 000 ticks of DynamicController.step and
    Infante.step) is the bundled ls07_fig3_6 scenario: its final state is
    simulate()'s sample at t = 100 s, and the diagnostics of its last tick
    are simulate()'s at the sample before, to the bit."""
    ns = _exec(_block(OWN_LOOP_2D), tmp_path, monkeypatch)
    result = auvpath.simulate("ls07_fig3_6", simulation={"duration": 100.0})
    assert len(result) == 10_001
    names = ("x", "y", "psi", "u", "v", "r")
    assert tuple(ns["state"]) == tuple(float(getattr(result, k)[10_000]) for k in names)
    diagnostics = ns["ctrl"].diagnostics
    assert diagnostics["y1"] == result.y1[9_999]
    assert diagnostics["s1"] == result.s1[9_999]


def test_own_loop_3d_equals_simulate_bit_for_bit(tmp_path, monkeypatch):
    """The README's 3-D loop (200 ticks of z21_case2_practical with the
    plant's time argument): state and command equal simulate()'s."""
    ns = _exec(_block(OWN_LOOP_3D), tmp_path, monkeypatch)
    sc, dt = ns["sc"], ns["dt"]
    result = auvpath.simulate(sc, simulation={"duration": 200 * dt})
    names = ("x", "y", "z", "theta", "psi", "u", "v", "w", "q", "r")
    assert tuple(ns["state"]) == tuple(float(getattr(result, k)[200]) for k in names)
    assert tuple(ns["command"]) == (result.tau_u[199], result.tau_q[199], result.tau_r[199])
    assert ns["built"].controller.diagnostics["ze"] == result.ze[199]
    assert ns["res"].ok and ns["res"].t[-1] == pytest.approx(20.0)
