"""docs/studies.md's table of the sweep numbers (issue 11) is the one
tools/bench_sweep.py writes and checks: every quantity there, each "met"
consistent with its value and target. (The numbers are measured by the
script, never by a timed test.)"""

from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "studies.md"


def _bench():
    spec = importlib.util.spec_from_file_location("bench_sweep", ROOT / "tools" / "bench_sweep.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_documented_numbers_are_the_scripts_table():
    bench = _bench()
    doc = bench.parse_doc(DOC)
    assert doc is not None
    assert set(doc) == {key for key, *_ in bench.ROWS}
    values = {key: float(cell) for key, (cell, _) in doc.items()}
    assert bench.check_doc(DOC, values, 0.0) == []
    # a negative control: a value on the other side of its target is caught
    key, *_, (_, bound) = next(r for r in bench.ROWS if r[0] == "peak_rss_mb")
    flipped = {**values, key: bound + 1.0 if values[key] < bound else bound - 1.0}
    problems = bench.check_doc(DOC, flipped, 1e9)
    assert len(problems) == 1 and "met" in problems[0]
    head = bench.read_doc(DOC)[1].group(1).splitlines()[0]
    assert head.startswith("Measured ") and "python tools/bench_sweep.py" in head and "load average" in head
