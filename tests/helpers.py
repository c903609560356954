"""Assertion helpers shared by the test modules (not collected by pytest)."""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Any

import pytest
from auvpath import ConfigError, Scenario, load_scenario


def assert_config_error(build: Callable[[], Any], key: str, *fragments: str) -> ConfigError:
    """Assert that ``build()`` raises a ConfigError naming ``key`` (as its
    ``.key`` and in its message) and containing every fragment."""
    with pytest.raises(ConfigError) as info:
        build()
    err = info.value
    assert err.key == key, f"key {err.key!r} != {key!r}: {err.message}"
    assert key in err.message, err.message
    for fragment in fragments:
        assert fragment in err.message, f"{fragment!r} not in {err.message!r}"
    return err


def rejects(config: Any, key: str, *fragments: str) -> ConfigError:
    """Assert that the scenario ``config`` is rejected naming ``key`` and every fragment."""
    return assert_config_error(lambda: Scenario(config), key, *fragments)


def rejects_override(name: str, overrides: Any, key: str, *fragments: str) -> ConfigError:
    """Assert that the bundled scenario ``name`` with ``overrides`` is rejected naming ``key``."""
    return assert_config_error(lambda: load_scenario(name).with_overrides(overrides), key, *fragments)


def markdown_python_blocks(text: str) -> list[str]:
    """The ```python blocks of a markdown text, in order."""
    return re.findall(r"```python\n(.*?)```", text, flags=re.DOTALL)


def exec_block(block: str, where: str, tmp_path: Any, monkeypatch: pytest.MonkeyPatch) -> dict[str, Any]:
    """Run a documented Python block in a fresh namespace, in ``tmp_path``
    (examples may write files; figures on the Agg backend), and return the
    namespace so that what it computed can be compared."""
    import matplotlib

    matplotlib.use("Agg")
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, Any] = {"__name__": "__docs__"}
    exec(compile(block, where, "exec"), namespace)  # noqa: S102
    return namespace
