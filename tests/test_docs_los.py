"""The comparison table of ``docs/controllers/los.md`` is what its command
prints: every row must be a row of the ``metrics.md`` that ``auvpath compare``
writes, character for character (so every number at the precision shown);
the README's sentence about the same runs states their numbers at the
precision it writes them."""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path

import pytest
from auvpath.cli import main

ROOT = Path(__file__).resolve().parents[1]
TEXT = (ROOT / "docs" / "controllers" / "los.md").read_text(encoding="utf-8")
README = " ".join((ROOT / "README.md").read_text(encoding="utf-8").split())
TABLES = re.findall(r"^`auvpath (compare [^`]+)`\n\n((?:\|.*\n)+)", TEXT, flags=re.MULTILINE)


@pytest.fixture(scope="module")
def output(tmp_path_factory):
    out = tmp_path_factory.mktemp("los")
    assert main([*shlex.split(TABLES[0][0]), "--out", str(out)]) == 0
    return (out / "metrics.md").read_text(encoding="utf-8").splitlines(), json.loads(
        (out / "metrics.json").read_text(encoding="utf-8")
    )


def test_the_page_has_its_table():
    assert len(TABLES) == 1


def test_docs_table_is_the_commands_output(output):
    written, _ = output
    lines = TABLES[0][1].strip().splitlines()
    assert lines[0] in written, "header"
    assert len(lines) == 7
    for row in lines[2:]:
        assert row in written, f"docs row not in the output of `auvpath {TABLES[0][0]}`:\n{row}"


def test_readme_numbers_are_the_runs(output):
    _, metrics = output
    rows = {row["run"]: row for row in metrics["runs"]}
    assert f"Δ tan(asin(V⊥/u)) = {rows['line_current_plos']['steady_y1']:.4g} m" in README
    assert f"keeps {rows['line_current_dynamic_water']['steady_y1']:.4g} m with the water velocity" in README
    for run in ("line_current_ilos", "line_current_alos", "line_current_dynamic_ground"):
        assert abs(rows[run]["steady_y1"]) <= 0.01
    assert "ILOS and ALOS end within 1 cm of the line" in README
