"""Property tests (hypothesis): random mutations of every bundled scenario —
deleted keys, wrong types, NaN/inf, out-of-range numbers, unknown keys, wrong
kinds — give either a Result or a ConfigError whose every problem names a key
of the format in a section the mutated input has; never another exception."""

from __future__ import annotations

import copy
import math
import tomllib
import warnings
from typing import Any

import auvpath
import pytest
from auvpath import AuvPathWarning, ConfigError, Scenario
from auvpath.scenario import schema
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

BUNDLED = sorted(auvpath.bundled_scenarios())
SOURCES = {}
for _name in BUNDLED:
    with auvpath.scenario_path(_name).open("rb") as _f:
        SOURCES[_name] = tomllib.load(_f)

#: Every key of the format (any section, any kind), and the names the core
#: gives a derived quantity (q3 = m_ur/m_v; the total masses m - X_udot, …).
FORMAT_KEYS = {
    key
    for model in {*schema.TAGGED.values(), schema.Initial2, schema.Initial3, schema.Simulation}
    for key in model.model_fields
} | {"q3"}

WRONG_TYPES = st.sampled_from(["text", True, [1.0, "x"], {"a": 1}, [], -1, 0, [[0.0, 0.0]]])
BAD_NUMBERS = st.sampled_from([math.nan, math.inf, -math.inf, 0.0, -1.0, 1e308, -1e308, 1e-300, 2.0])
KINDS = st.sampled_from(["line", "helix", "robust", "fuzzy", "do_pan", "infante_rich", "paper", "none", "zz"])


def _paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    """Every path (tuple of keys/indices) of a nested dict/list."""
    out = []
    if isinstance(node, dict):
        for k, v in node.items():
            out.append((*prefix, k))
            out.extend(_paths(v, (*prefix, k)))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out.append((*prefix, i))
            out.extend(_paths(v, (*prefix, i)))
    return out


def _parent(node: Any, path: tuple) -> Any:
    for part in path[:-1]:
        node = node[part]
    return node


@st.composite
def mutated(draw: Any) -> tuple[str, dict]:
    name = draw(st.sampled_from(BUNDLED))
    config = copy.deepcopy(SOURCES[name])
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(config)
        op = draw(st.sampled_from(["delete", "type", "number", "unknown", "kind"]))
        if op == "unknown" or not paths:
            tables = [()] + [p for p in paths if isinstance(_parent(config, (*p, None)), dict)]
            where = draw(st.sampled_from(tables))
            _parent(config, (*where, None))[draw(st.sampled_from(["gain", "k9", "radius", "z", "sudden"]))] = 1.0
            continue
        path = draw(st.sampled_from(paths))
        parent = _parent(config, path)
        if op == "delete":
            if isinstance(parent, dict):
                del parent[path[-1]]
            else:
                parent.pop(path[-1])
        elif op == "type":
            parent[path[-1]] = copy.deepcopy(draw(WRONG_TYPES))  # the samples are shared objects
        elif op == "number":
            parent[path[-1]] = draw(BAD_NUMBERS)
        else:
            parent[path[-1]] = draw(KINDS)
    return name, config


def _parts(key: str) -> list[str | int]:
    """``"path.points[3][1]"`` -> ``["path", "points", 3, 1]``."""
    out: list[str | int] = []
    for part in key.split("."):
        name, *indices = part.split("[")
        out.append(name)
        out.extend(int(i.rstrip("]")) for i in indices)
    return out


def _exists(config: Any, parts: list[str | int]) -> bool:
    node = config
    for part in parts:
        if (isinstance(node, dict) and part in node) or (
            isinstance(node, list) and isinstance(part, int) and part < len(node)
        ):
            node = node[part]
        else:
            return False
    return True


def _check_error(err: ConfigError, config: dict) -> None:
    """Every problem names a key of the mutated input; or, for a missing key,
    one whose table is in the input; or a value the format derives from keys
    of a section in the input (``controller.model.m`` defaults to
    ``vehicle.m``, ``initial.u`` to ``controller.u_d``, the core's ``q3`` of
    the vehicle parameters)."""
    assert err.errors, err
    for problem in err.errors:
        key = problem.key
        assert isinstance(key, str) and key, problem.message
        assert key in problem.message, problem.message
        parts = _parts(key)
        if _exists(config, parts) or key == "scenario":
            continue
        if "missing" in problem.message:
            assert _exists(config, parts[:-1]), (key, problem.message)
            continue
        assert parts[0] in config and parts[-1] in FORMAT_KEYS, (key, problem.message)


# derandomized: CI sees the same 300 examples every run (a failure is reproducible)
@settings(
    max_examples=300,
    deadline=None,
    database=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(mutated())
def test_mutated_bundled_scenarios_give_a_result_or_a_config_error(case):
    _name, config = case
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AuvPathWarning)  # a valid but suspicious scenario
        try:
            sc = Scenario(config)
        except ConfigError as err:
            _check_error(err, config)
            return
        _run(sc)


def _run(sc: Scenario) -> None:
    # a valid mutation runs: capped at 200 periods (the property is about the
    # outcome, not the length; a mutated duration or dt can ask for 1e9 periods)
    sim = sc["simulation"]
    steps = min(sim["duration"] / sim["dt"], 200.0)
    if steps * sim["substeps"] > 2e5:
        return
    result = auvpath.simulate(sc, **{"simulation.duration": max(steps, 1.0) * sim["dt"]})
    assert isinstance(result, auvpath.Result)
    assert result.ok or result.message


@pytest.mark.parametrize("name", BUNDLED)
def test_every_bundled_scenario_unmutated_is_valid(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AuvPathWarning)
        assert Scenario(copy.deepcopy(SOURCES[name])).name == name


def test_not_a_table_is_a_config_error():
    for bad in ([1, 2], "text", 3.0, None):
        with pytest.raises(ConfigError) as info:
            Scenario(bad)  # type: ignore[arg-type]
        assert info.value.key == "scenario"
