"""The README's Python examples run as written, and what they compute is
compared: the quick start's files and runs, and the step-by-step loop
against ``simulate()`` of the same scenario, bit for bit. (The
documentation's examples, the 3-D loop among them: test_docs.py.)"""

from __future__ import annotations

from pathlib import Path

import auvpath
import numpy as np
from helpers import exec_block, markdown_python_blocks

README = Path(__file__).resolve().parents[1] / "README.md"
BLOCKS = markdown_python_blocks(README.read_text(encoding="utf-8"))

QUICK_START = "res.to_npz("
OWN_LOOP_2D = "DynamicController(plant"


def _run(marker: str, tmp_path, monkeypatch) -> dict:
    """Run the one README Python block containing ``marker``; its namespace."""
    found = [b for b in BLOCKS if marker in b]
    assert len(found) == 1, f"{marker!r} in {len(found)} blocks"
    return exec_block(found[0], f"README.md block {marker!r}", tmp_path, monkeypatch)


def test_every_python_block_is_compared_below():
    assert len(BLOCKS) == 2
    for block in BLOCKS:
        assert sum(marker in block for marker in (QUICK_START, OWN_LOOP_2D)) == 1


def test_quick_start(tmp_path, monkeypatch):
    ns = _run(QUICK_START, tmp_path, monkeypatch)
    res, faster = ns["res"], ns["faster"]
    assert res.ok and res.scenario.name == "ls07_fig3_6"
    assert res.scenario["controller.u_d"] == 1.0  # "LS07 Fig. 3–6 (Table I path, u_d = 1 m/s)"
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
    ns = _run(OWN_LOOP_2D, tmp_path, monkeypatch)
    result = auvpath.simulate("ls07_fig3_6", simulation={"duration": 100.0})
    assert len(result) == 10_001
    names = ("x", "y", "psi", "u", "v", "r")
    assert tuple(ns["state"]) == tuple(float(getattr(result, k)[10_000]) for k in names)
    diagnostics = ns["ctrl"].diagnostics
    assert diagnostics["y1"] == result.y1[9_999]
    assert diagnostics["s1"] == result.s1[9_999]
