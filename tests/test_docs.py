"""The documentation's Python examples run as written, and what they compute
is compared (as the README's are, test_readme.py): the getting-started
runs, and the 3-D loop of the adaptive fuzzy page against ``simulate()`` of
the same scenario, bit for bit."""

from __future__ import annotations

from pathlib import Path

import auvpath
import numpy as np
import pytest
from helpers import exec_block, markdown_python_blocks

DOCS = Path(__file__).resolve().parents[1] / "docs"
BLOCKS = [
    (path.relative_to(DOCS).as_posix(), block)
    for path in sorted(DOCS.rglob("*.md"))
    for block in markdown_python_blocks(path.read_text(encoding="utf-8"))
]

#: Each documented block, by page and a marker only it contains.
GETTING_STARTED = ("getting-started.md", 'auvpath.simulate("ls07_fig3_6")')
OWN_LOOP_3D = ("controllers/fuzzy.md", "built.plant.step(")
SWEEP = ("studies.md", "sweep.Record(")
SWEEP_POOL = ("studies.md", "ThreadPoolExecutor")
TURNING_CIRCLE = ("vehicles.md", 'auvpath.simulate("remus100_turning_circle")')


def _run(which: tuple[str, str], tmp_path, monkeypatch) -> dict:
    """Run the one block of page ``which[0]`` containing ``which[1]``; its namespace."""
    page, marker = which
    found = [b for p, b in BLOCKS if p == page and marker in b]
    assert len(found) == 1, f"{marker!r} in {len(found)} blocks of {page}"
    return exec_block(found[0], f"docs/{page} block {marker!r}", tmp_path, monkeypatch)


def test_every_python_block_is_compared_below():
    assert len(BLOCKS) == 5
    for page, block in BLOCKS:
        assert sum(p == page and m in block for p, m in (GETTING_STARTED, OWN_LOOP_3D, SWEEP, SWEEP_POOL, TURNING_CIRCLE)) == 1, page


def test_getting_started(tmp_path, monkeypatch):
    ns = _run(GETTING_STARTED, tmp_path, monkeypatch)
    res, faster = ns["res"], ns["faster"]
    assert res.ok and res.scenario.name == "ls07_fig3_6" and res.metrics()["settling_time"] is not None
    assert faster.scenario["controller.k1"] == 2.0 and res.scenario["controller.k1"] == 1.0
    assert not np.array_equal(faster.y1, res.y1)


def test_own_loop_3d_equals_simulate_bit_for_bit(tmp_path, monkeypatch):
    """The fuzzy page's 3-D loop (200 ticks of z21_case2_practical with the
    plant's time argument): state, command and the last tick's diagnostics
    equal simulate()'s; its first run is a completed 20 s Case 1 a."""
    ns = _run(OWN_LOOP_3D, tmp_path, monkeypatch)
    sc, dt = ns["sc"], ns["dt"]
    result = auvpath.simulate(sc, simulation={"duration": 200 * dt})
    names = ("x", "y", "z", "theta", "psi", "u", "v", "w", "q", "r")
    assert tuple(ns["state"]) == tuple(float(getattr(result, k)[200]) for k in names)
    assert tuple(ns["command"]) == (result.tau_u[199], result.tau_q[199], result.tau_r[199])
    assert ns["built"].controller.diagnostics["ze"] == result.ze[199]
    assert ns["res"].ok and ns["res"].t[-1] == pytest.approx(20.0)
    assert ns["res"].scenario.name == "z21_case1_a_practical"


def test_the_studies_page_sweep(tmp_path, monkeypatch):
    ns = _run(SWEEP, tmp_path, monkeypatch)
    table, traces, again = ns["table"], ns["traces"], ns["again"]
    assert len(table) == 16 and (table["status"] == "ok").all()
    assert table["controller.u_d"].between(0.5, 1.5).all()  # u_d = 1 m/s in ls07_fig3_6
    assert set(table["initial.y"]) == {10.0, 30.0}
    assert traces["y1"].shape == (16, 201)  # 2,001 samples, every 10th
    np.testing.assert_array_equal(traces["y1"].sel(run=5), again.y1[::10])
    assert again.metrics()["rms_y1_last_half"] == table["rms_y1_last_half"][5]
    assert len(ns["fig"].axes) == 2


def test_the_studies_page_executor(tmp_path, monkeypatch):
    ns = _run(SWEEP_POOL, tmp_path, monkeypatch)
    import pandas as pd

    pd.testing.assert_frame_equal(ns["on_pool"].table, ns["in_process"].table, check_exact=True)


def test_turning_circle_block(tmp_path, monkeypatch, capsys):
    """The vehicles page's example prints the 10 deg turning diameter its comment states (32.31 m)."""
    ns = _run(TURNING_CIRCLE, tmp_path, monkeypatch)
    d = ns["r"].metrics()["turning_diameter"]
    assert float(capsys.readouterr().out) == d
    assert round(d, 2) == 32.31
