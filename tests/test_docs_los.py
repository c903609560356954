"""The comparison tables of ``docs/controllers/los.md`` are what their commands
print: every row must be a row of the ``metrics.md`` that ``auvpath compare``
writes, character for character (so every number at the precision shown);
the README's sentences about the same runs state their numbers at the
precision they write them, and the page's prose its claims about the 3-D runs."""

from __future__ import annotations

import json
import math
import re
import shlex
from pathlib import Path

import pytest
from auvpath import load_scenario
from auvpath.cli import main

ROOT = Path(__file__).resolve().parents[1]
TEXT = (ROOT / "docs" / "controllers" / "los.md").read_text(encoding="utf-8")
README = " ".join((ROOT / "README.md").read_text(encoding="utf-8").split())
#: (command, the tables right after it: table rows and blank lines).
TABLES = re.findall(r"^`auvpath (compare [^`]+)`\n\n((?:(?:\|.*)?\n)+)", TEXT, flags=re.MULTILINE)
LINE_2D, Z21_3D = 0, 1


def _run(index: int, tmp_path_factory) -> tuple[list[str], dict]:
    out = tmp_path_factory.mktemp(f"los{index}")
    assert main([*shlex.split(TABLES[index][0]), "--out", str(out)]) == 0
    return (out / "metrics.md").read_text(encoding="utf-8").splitlines(), json.loads(
        (out / "metrics.json").read_text(encoding="utf-8")
    )


@pytest.fixture(scope="module")
def output(tmp_path_factory):
    return _run(LINE_2D, tmp_path_factory)


@pytest.fixture(scope="module")
def output3(tmp_path_factory):
    return _run(Z21_3D, tmp_path_factory)


def _rows(block: str) -> list[str]:
    return [line for line in block.splitlines() if line.startswith("|")]


def test_the_page_has_its_tables():
    assert len(TABLES) == 2
    assert "line_current_plos" in TABLES[LINE_2D][0] and "z21_case1_current_alos" in TABLES[Z21_3D][0]


def test_docs_table_is_the_commands_output(output):
    written, _ = output
    lines = _rows(TABLES[LINE_2D][1])
    assert lines[0] in written, "header"
    assert len(lines) == 7
    for row in lines[2:]:
        assert row in written, f"docs row not in the output of `auvpath {TABLES[LINE_2D][0]}`:\n{row}"


def test_3d_docs_tables_are_the_commands_output(output3):
    written, _ = output3
    lines = _rows(TABLES[Z21_3D][1])
    assert len(lines) == 14, "the performance table and the table under a current, 5 runs each"
    for row in lines:
        assert row in written, f"docs row not in the output of `auvpath {TABLES[Z21_3D][0]}`:\n{row}"


def test_readme_numbers_are_the_runs(output):
    _, metrics = output
    rows = {row["run"]: row for row in metrics["runs"]}
    assert f"Δ tan(asin(V⊥/u)) = {rows['line_current_plos']['steady_y1']:.4g} m" in README
    assert f"keeps {rows['line_current_dynamic_water']['steady_y1']:.4g} m with the water velocity" in README
    for run in ("line_current_ilos", "line_current_alos", "line_current_dynamic_ground"):
        assert abs(rows[run]["steady_y1"]) <= 0.01
    assert "ILOS and ALOS end within 1 cm of the line" in README


def test_3d_claims_are_the_runs(output3):
    _, metrics = output3
    rows = {row["run"]: row for row in metrics["runs"]}
    alos1, fuzzy1 = rows["z21_case1_current_alos"], rows["z21_case1_current_fuzzy"]
    ground1 = rows["z21_case1_current_fuzzy_ground"]
    alos2, fuzzy2 = rows["z21_case2_current_alos"], rows["z21_case2_current_fuzzy"]
    page = " ".join(TEXT.split())
    assert f"β̂_c = {alos1['beta_hat']:.4g} rad against the crab angle {alos1['crab_beta']:.4g} rad" in README
    assert f"ALOS keeps {alos2['rms_cross_track']:.4g} m RMS" in README
    assert f"the fuzzy controller (water velocity) keeps {fuzzy2['rms_cross_track']:.4g} m" in README
    # The fuzzy controller on the line: 0.262 m with the water velocity, below 1 mm with the ground one.
    assert f"keeps {fuzzy1['steady_ye']:.3g} m with the water velocity" in README
    assert f"balances the current, {fuzzy1['steady_ye']:.3g} m on the line" in page
    assert abs(ground1["steady_ye"]) < 1e-3 and "below 1 mm with the ground velocity" in README
    assert "holds the line within 1 mm" in page
    # ALOS "steady offset below 3 mm" (README and page), every steady z_e below 1 cm, β̂_c within 0.1 %.
    assert abs(alos1["steady_ye"]) < 3e-3 and abs(alos1["steady_ze"]) < 3e-3
    for row in (fuzzy1, ground1, fuzzy2, alos1):
        assert abs(row["steady_ze"]) < 0.02
    assert abs(alos1["beta_hat"] / alos1["crab_beta"] - 1.0) < 1e-3
    # "5.6 to 29 times ALOS's total variation of each command (water velocity)".
    ratios = [
        fuzzy[f"tv_{c}"] / alos[f"tv_{c}"]
        for fuzzy, alos in ((fuzzy1, alos1), (fuzzy2, alos2))
        for c in ("tau_u", "tau_q", "tau_r")
    ]
    assert f"{min(ratios):.2g} to {max(ratios):.2g} times ALOS's total variation" in page
    # The water-mode target runs at the speed through the water: the helix run never settles.
    assert fuzzy2["settling_time"] is None and ground1["settling_time"] is not None
    # The helix: "RMS cross-track error of 0.70 m (mean y_e −0.05 m)", one turn of the path in ≈ 126 s.
    assert round(alos2["rms_cross_track"], 2) == 0.70 and round(alos2["steady_ye"], 2) == -0.05
    assert "an RMS cross-track error of 0.70 m remains (mean y_e −0.05 m)" in " ".join(TEXT.split())
    # Every 3-D surge loop regulates the speed through the water: the final |u_r − u_d| is the
    # loop's error (at most 1.0 cm/s), not the current's surge component.
    for row in (fuzzy1, ground1, alos1, fuzzy2, alos2):
        assert row["final_u_error"] <= 0.0101, row["run"]
    helix = load_scenario("z21_case2_current_alos")["path"]
    speed = math.hypot(helix["radius"] * helix["c"], helix["dz"])
    period = 2.0 * math.pi / (helix["c"] * 4.0 / speed)
    assert round(period) == 126
