"""Shared fixtures of the pytest suite (runs against the installed package)."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest

# Plots render off-screen; set before anything imports matplotlib.pyplot.
os.environ.setdefault("MPLBACKEND", "Agg")

#: A short, quick scenario: straight line, vehicle 5 m off it.
SHORT_TOML = """\
name = "short_line"
description = "test: a straight line, 5 m cross-track offset, 3 s"

[path]
kind = "line"
start = [0.0, 0.0]
heading = 0.0

[initial]
y = 5.0

[simulation]
dt = 0.01
duration = 3.0
"""


@pytest.fixture
def short_toml(tmp_path: Path) -> Path:
    """A TOML file of a 3 s scenario."""
    path = tmp_path / "short_line.toml"
    path.write_text(SHORT_TOML, encoding="utf-8")
    return path


@pytest.fixture
def write_toml(tmp_path: Path):
    """Write TOML text to a temporary file and return its path."""

    def write(text: str, name: str = "scenario.toml") -> Path:
        path = tmp_path / name
        path.write_text(text, encoding="utf-8")
        return path

    return write


@pytest.fixture(autouse=True)
def _close_figures() -> Iterator[None]:
    """Close every figure a test left open (matplotlib warns beyond 20)."""
    yield
    import sys

    if "matplotlib.pyplot" in sys.modules:
        sys.modules["matplotlib.pyplot"].close("all")
