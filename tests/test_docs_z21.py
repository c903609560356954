"""The Z21 tables of the documentation are what their commands print: each
``auvpath compare ...`` line of the "Measured (Z21 Case 1 and 2)" section of
``docs/controllers/fuzzy.md`` is run and every row of the table below it must
be a row of the ``metrics.md`` it writes, character for character (so every
number at the precision shown); the numbers of the page's prose about the
paper configuration and ``practical_si``, and the comparison of the FSMC page
(``docs/controllers/fsmc.md``) with its table, are checked at the precision
they are written with."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import auvpath
import numpy as np
import pytest
from auvpath.cli import main

DOCS = Path(__file__).resolve().parents[1] / "docs" / "controllers"
TEXT = (DOCS / "fuzzy.md").read_text(encoding="utf-8")
SECTION = TEXT[TEXT.index("### Measured (Z21 Case 1 and 2)") :]
# A command line in backticks, a blank line, then the table's lines.
TABLES = re.findall(r"^`auvpath (compare [^`]+)`\n\n((?:\|.*\n)+)", SECTION, flags=re.MULTILINE)
FSMC_TEXT = " ".join((DOCS / "fsmc.md").read_text(encoding="utf-8").split())


def test_the_section_has_its_tables():
    assert len(TABLES) == 6


@pytest.mark.parametrize(("command", "table"), TABLES, ids=[f"table {i}" for i in range(len(TABLES))])
def test_docs_table_is_the_commands_output(command, table, tmp_path, capsys):
    args = shlex.split(command)
    assert main([*args, "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    written = (tmp_path / "metrics.md").read_text(encoding="utf-8").splitlines()
    lines = table.strip().splitlines()
    assert lines[0] in written, "header"
    rows = [line for line in lines[2:]]
    assert rows, "no rows"
    for row in rows:
        assert row in written, f"docs row not in the output of `auvpath {command}`:\n{row}\noutput:\n" + "\n".join(
            w for w in written if w.startswith("| z21")
        )


def _rows(table: str) -> dict[str, dict[str, str]]:
    """A markdown table's rows by their first cell, each a dict header -> cell."""
    lines = table.strip().splitlines()
    header = [c.strip() for c in lines[0].strip("|").split("|")]
    cells = ([c.strip() for c in line.strip("|").split("|")] for line in lines[2:])
    return {row[0]: dict(zip(header, row, strict=True)) for row in cells}


def test_fsmc_comparison_prose_is_its_table():
    """The prose of both pages on Case 2 at dt = 0.01 s against the FSMC (its
    table is the command's output, checked above): the same steady
    cross-track, a disturbance peak more than 10x larger, a 7.2 s recovery
    where the fuzzy controller never leaves the band, a larger surge offset,
    tau_r's total variation more than 100x larger."""
    tables = [t for c, t in TABLES if "z21_case2_fsmc" in c]
    assert len(tables) == 1
    rows = _rows(tables[0])
    fuzzy, fsmc = rows["z21_case2_practical"], rows["z21_case2_fsmc"]

    def ratio(column: str) -> float:
        return float(fsmc[column]) / float(fuzzy[column])

    assert ratio("RMS cross-track, last 40 % [m]") == pytest.approx(1.0, abs=0.02)
    assert ratio("disturbance peak [m]") > 10.0
    assert float(fuzzy["recovery [s]"]) == 0.0 and round(float(fsmc["recovery [s]"]), 1) == 7.2
    assert ratio("final abs(u_r − u_d) [m/s]") > 1.0
    assert ratio("TV τ_r [N·m]") > 100.0
    fuzzy_page = " ".join(SECTION.split())
    for phrase in ("the same steady cross-track", "more than 10× larger", "a 7.2 s recovery", "more than 100× larger"):
        assert phrase in fuzzy_page, phrase
    for phrase in ("is the same", "more than 10× larger", "its recovery 7.2 s"):
        assert phrase in FSMC_TEXT, phrase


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
    """practical_si: ĝ at its bound 1 from t = 2 s on (every channel, Case 1
    a–d and Case 2); the steady surge command of Case 2 ≈ 330 N."""
    for name in [f"z21_case1_{s}_practical" for s in "abcd"] + ["z21_case2_practical"]:
        result = auvpath.simulate(name, **{"controller.config": "practical_si"})
        assert np.all(result.g_hat[result.t >= 2.0] == 1.0), name
        assert np.any(result.g_hat[result.t < 2.0] < 1.0), name
    r = auvpath.simulate("z21_case2_practical_si")
    window = (r.t >= 60.0) & (r.t < 100.0)
    assert float(np.mean(r.tau_u[window])) == pytest.approx(330.0, rel=0.05)


MISMATCH = {
    "vehicle.m11": 1.3 * 1116.0,
    "vehicle.m22": 1.3 * 2133.0,
    "vehicle.m33": 1.3 * 2133.0,
    "vehicle.m55": 1.25 * 4061.0,
    "vehicle.m66": 1.25 * 4061.0,
    "vehicle.d22": 1.5 * 138.0,
    "controller.model": {"m11": 1116.0, "m22": 2133.0, "m33": 2133.0, "m55": 4061.0, "m66": 4061.0, "d22": 138.0},
}
FROZEN = {f"controller.zeta_{a}{c}": 0.0 for a in ("xi", "D") for c in "uqr"}


def test_practical_si_is_the_same_with_its_adaptation_frozen():
    """issue 7's finding: with xi-hat and D-hat frozen practical_si gives the
    same settling time, RMS cross-track, disturbance peak and max pitch to
    within 0.1 % (its surge error is 1.5-3 % larger)."""
    for name in [f"z21_case1_{s}_practical" for s in "abcd"] + ["z21_case2_practical"]:
        on = auvpath.simulate(name, **{"controller.config": "practical_si"}).metrics()
        off = auvpath.simulate(name, **{"controller.config": "practical_si"}, **FROZEN).metrics()
        assert on["settling_time"] == off["settling_time"], name
        for key in ("rms_cross_track_last_40", "disturbance_peak", "max_abs_theta"):
            if on[key] is not None:
                assert on[key] == pytest.approx(off[key], rel=1e-3), (name, key)
        assert 1.01 < off["final_u_error"] / on["final_u_error"] < 1.04, name


def test_mismatched_start_b_limit_cycle():
    """On the mismatched plant at dt = 0.05 s Case 1 start b settles in
    neither practical configuration (a yaw limit cycle); at 0.01 s it does."""
    for config in ("practical", "practical_si"):
        coarse = auvpath.simulate("z21_case1_b_practical", **{"controller.config": config}, **MISMATCH)
        assert coarse.ok and coarse.metrics()["settling_time"] is None, config
    fine = auvpath.simulate("z21_case1_b_practical", **{"simulation.dt": 0.01}, **MISMATCH).metrics()
    assert fine["settling_time"] <= 30.0


def test_half_the_pitch_actuator():
    """tau_q_max = 8000 N m: both practical configurations settle every case;
    6000 N m: neither settles Case 2 (nor Case 1 a)."""
    for config in ("practical", "practical_si"):
        for name in ("z21_case1_a_practical", "z21_case1_b_practical", "z21_case2_practical"):
            m = auvpath.simulate(name, **{"controller.config": config, "vehicle.tau_q_max": 8000.0}).metrics()
            assert m["status"] == "ok" and m["settling_time"] <= 30.0, (config, name)
            if name != "z21_case1_b_practical":
                low = auvpath.simulate(name, **{"controller.config": config, "vehicle.tau_q_max": 6000.0}).metrics()
                assert low["settling_time"] is None or low["settling_time"] > 30.0, (config, name)
