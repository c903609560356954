"""The README's Z21 tables are what their commands print: each
``auvpath compare ...`` line of the "Measured (Z21 Case 1 and 2)" section is
run and every row of the table below it must be a row of the ``metrics.md``
it writes, character for character (so every number at the precision shown);
and the numbers of the section's prose about the paper configuration and
``practical_si`` are checked at the precision they are written with."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import auvpath
import numpy as np
import pytest
from auvpath.cli import main

README = Path(__file__).resolve().parents[1] / "README.md"
TEXT = README.read_text(encoding="utf-8")
SECTION = TEXT[TEXT.index("### Measured (Z21 Case 1 and 2)") : TEXT.index("## Rust\n")]
# A command line in backticks, a blank line, then the table's lines.
TABLES = re.findall(r"^`auvpath (compare [^`]+)`\n\n((?:\|.*\n)+)", SECTION, flags=re.MULTILINE)


def test_the_section_has_its_tables():
    assert len(TABLES) == 6


@pytest.mark.parametrize(("command", "table"), TABLES, ids=[f"table {i}" for i in range(len(TABLES))])
def test_readme_table_is_the_commands_output(command, table, tmp_path, capsys):
    args = shlex.split(command)
    assert main([*args, "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    written = (tmp_path / "metrics.md").read_text(encoding="utf-8").splitlines()
    lines = table.strip().splitlines()
    assert lines[0] in written, "header"
    rows = [line for line in lines[2:]]
    assert rows, "no rows"
    for row in rows:
        assert row in written, f"README row not in the output of `auvpath {command}`:\n{row}\noutput:\n" + "\n".join(
            w for w in written if w.startswith("| z21")
        )


def test_paper_configuration_numbers():
    """q_d ≈ 14 rad/s, r_d ≈ −12 rad/s at the start of Case 1 a; ĝ_q = 0.1 →
    98 → 9e10 → 9e37 → 7e118 → inf; the pitch reaches only 0.04 rad."""
    result = auvpath.simulate("z21_case1_a_paper")
    assert round(result.q_d[0]) == 14 and round(result.r_d[0]) == -12
    g_q = result.g_hat[:, 1]  # after each of the four recorded ticks
    assert round(float(g_q[0])) == 98
    for value, (mantissa, exponent) in zip(g_q[1:], [(9, 10), (9, 37), (7, 118)], strict=True):
        assert round(float(value) / 10.0**exponent) == mantissa
    assert round(float(np.max(np.abs(result.theta))), 2) == 0.04


def test_practical_si_numbers():
    """practical_si: ĝ at its bound 1 from t = 2 s on (every channel, Case 1 a
    and Case 2); the steady surge command of Case 2 ≈ 330 N."""
    for name in ("z21_case1_a_practical", "z21_case2_practical"):
        result = auvpath.simulate(name, **{"controller.config": "practical_si"})
        assert np.all(result.g_hat[result.t >= 2.0] == 1.0), name
        assert np.any(result.g_hat[result.t < 2.0] < 1.0), name
    r = auvpath.simulate("z21_case2_practical_si")
    window = (r.t >= 60.0) & (r.t < 100.0)
    assert float(np.mean(r.tau_u[window])) == pytest.approx(330.0, rel=0.05)
