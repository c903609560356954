"""The documentation's Python examples run as written (as the README's do)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[1] / "docs"
BLOCKS = [
    (path.relative_to(DOCS).as_posix(), i, block)
    for path in sorted(DOCS.rglob("*.md"))
    for i, block in enumerate(re.findall(r"```python\n(.*?)```", path.read_text(encoding="utf-8"), flags=re.DOTALL))
]


def test_docs_have_python_examples():
    assert {page for page, _, _ in BLOCKS} >= {"getting-started.md", "controllers/fuzzy.md"}


@pytest.mark.parametrize(("page", "index", "block"), BLOCKS, ids=[f"{p}:{i}" for p, i, _ in BLOCKS])
def test_docs_example_runs(page, index, block, tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    monkeypatch.chdir(tmp_path)
    exec(compile(block, f"docs/{page} python block {index}", "exec"), {"__name__": "__docs__"})  # noqa: S102
