"""Value checkers shared by the scenario sections (2-D and 3-D).

Each checker takes the section-qualified key and the value as given and
returns the normalised value, or raises :class:`~auvpath.errors.ConfigError`
naming the key and what is expected. Types and shapes are checked here;
ranges are the Rust constructors' (one source of truth), whose errors
:func:`_requalify` re-raises with the section prefix.
"""

from __future__ import annotations

import copy
import math
import numbers
from collections.abc import Callable, Mapping
from typing import Any

from auvpath.errors import ConfigError


def _show(value: Any) -> str:
    """A value as the user wrote it (TOML spelling for booleans)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return repr(value)
    return str(value)


def _wrong_type(key: str, value: Any, expected: str) -> ConfigError:
    note = " (a boolean is not a number)" if isinstance(value, bool) and "number" in expected else ""
    return ConfigError(
        f"{key} = {_show(value)}: wrong type {type(value).__name__}{note}, expected {expected}",
        key=key,
    )


def _number(key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise _wrong_type(key, value, "a finite number")
    result = float(value)
    if not math.isfinite(result):
        raise ConfigError(f"{key} = {_show(value)}: not finite, expected a finite number", key=key)
    return result


def _integer(key: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise _wrong_type(key, value, "an integer")
    return int(value)


def _string(key: str, value: Any) -> str:
    if not isinstance(value, str):
        raise _wrong_type(key, value, "a string")
    return value


def _boolean(key: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise _wrong_type(key, value, "a boolean (true or false)")
    return value


def _sequence(key: str, value: Any, expected: str) -> list[Any]:
    if isinstance(value, (str, bytes, Mapping)) or not hasattr(value, "__iter__"):
        raise _wrong_type(key, value, expected)
    return list(value)


def _point(key: str, value: Any) -> list[float]:
    expected = "a point [x, y] of two numbers"
    items = _sequence(key, value, expected)
    if len(items) != 2:
        raise ConfigError(f"{key}: has {len(items)} entries, expected {expected}", key=key)
    return [_number(f"{key}[{i}]", v) for i, v in enumerate(items)]


def _point3(key: str, value: Any) -> list[float]:
    expected = "a 3-vector [x, y, z] of three numbers"
    items = _sequence(key, value, expected)
    if len(items) != 3:
        raise ConfigError(f"{key}: has {len(items)} entries, expected {expected}", key=key)
    return [_number(f"{key}[{i}]", v) for i, v in enumerate(items)]


def _points3(key: str, value: Any) -> list[list[float]]:
    items = _sequence(key, value, "a list of points [[x, y, z], ...]")
    return [_point3(f"{key}[{i}]", p) for i, p in enumerate(items)]


def _rows(n: int) -> Callable[[str, Any], list[list[float]]]:
    """A list of rows of ``n`` numbers each."""

    def check(key: str, value: Any) -> list[list[float]]:
        expected = f"a list of rows of {n} numbers [[...], ...]"
        rows = []
        for i, row in enumerate(_sequence(key, value, expected)):
            items = _sequence(f"{key}[{i}]", row, f"a row of {n} numbers")
            if len(items) != n:
                raise ConfigError(f"{key}[{i}]: has {len(items)} entries, expected a row of {n} numbers", key=key)
            rows.append([_number(f"{key}[{i}][{j}]", v) for j, v in enumerate(items)])
        return rows

    return check


def _numbers(key: str, value: Any) -> list[float]:
    """A list of numbers (possibly empty: the core checks the length)."""
    items = _sequence(key, value, "a list of numbers")
    return [_number(f"{key}[{i}]", v) for i, v in enumerate(items)]


def _coefficients(key: str, value: Any) -> list[float]:
    expected = "a non-empty list of coefficients [c0, c1, ...]"
    items = _sequence(key, value, expected)
    if not items:
        raise ConfigError(f"{key}: empty, expected {expected}", key=key)
    return [_number(f"{key}[{i}]", v) for i, v in enumerate(items)]


def _points(key: str, value: Any) -> list[list[float]]:
    items = _sequence(key, value, "a list of points [[x, y], ...]")
    return [_point(f"{key}[{i}]", p) for i, p in enumerate(items)]


def _interval(key: str, value: Any) -> list[float]:
    expected = "an interval [lo, hi] of two numbers"
    items = _sequence(key, value, expected)
    if len(items) != 2:
        raise ConfigError(f"{key}: has {len(items)} entries, expected {expected}", key=key)
    return [_number(f"{key}[{i}]", v) for i, v in enumerate(items)]


def _vector(n: int) -> Callable[[str, Any], list[float]]:
    """One number (used for all ``n`` entries) or a list of ``n`` numbers."""

    def check(key: str, value: Any) -> list[float]:
        if isinstance(value, numbers.Real) and not isinstance(value, bool):
            return [_number(key, value)] * n
        expected = f"a number or a list of {n} numbers"
        items = _sequence(key, value, expected)
        if len(items) != n:
            raise ConfigError(f"{key}: has {len(items)} entries, expected {expected}", key=key)
        return [_number(f"{key}[{i}]", v) for i, v in enumerate(items)]

    return check


def _intervals(n: int) -> Callable[[str, Any], list[list[float]]]:
    """A list of ``n`` intervals [lo, hi]."""

    def check(key: str, value: Any) -> list[list[float]]:
        expected = f"a list of {n} intervals [[lo, hi], ...]"
        items = _sequence(key, value, expected)
        if len(items) != n:
            raise ConfigError(f"{key}: has {len(items)} entries, expected {expected}", key=key)
        return [_interval(f"{key}[{i}]", v) for i, v in enumerate(items)]

    return check


def _positive(key: str, value: Any) -> float:
    number = _number(key, value)
    if not number > 0:
        raise ConfigError(f"{key} = {_show(value)}: out of range, allowed (0, inf)", key=key)
    return number


def _choice(allowed: tuple[str, ...]) -> Callable[[str, Any], str]:
    def check(key: str, value: Any) -> str:
        text = _string(key, value)
        if text not in allowed:
            names = ", ".join(repr(a) for a in allowed)
            raise ConfigError(f"{key} = {text!r}: unknown, allowed {names}", key=key)
        return text

    return check


_Checker = Callable[[str, Any], Any]


def _table(key: str, value: Any) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise _wrong_type(key, value, "a table")
    return value


def _reject_unknown(prefix: str, table: Mapping[str, Any], allowed: tuple[str, ...], what: str = "") -> None:
    for key in table:
        if key not in allowed:
            qualified = f"{prefix}.{key}" if prefix else str(key)
            raise ConfigError(
                f"{qualified}: unknown key{what}; allowed keys: {', '.join(allowed)}",
                key=qualified,
            )


def _requalify(error: ConfigError, prefix: str, rename: Mapping[str, str] | None = None) -> ConfigError:
    """A ConfigError from a Rust constructor (bare field name) with the section
    prefix (or the scenario key ``rename`` maps it to). A key the core already
    qualified (``"disturbance.t"``, ``"initial.theta"``) is kept."""
    bare = error.key or ""
    if "." in bare and bare not in (rename or {}):
        return ConfigError(error.message, key=bare)
    qualified = (rename or {}).get(bare) or (f"{prefix}.{bare}" if bare else prefix)
    message = error.message
    if bare and message.startswith(bare):
        message = qualified + message[len(bare) :]
    else:
        message = f"{qualified}: {message}"
    return ConfigError(message, key=qualified)


def _kind_section(
    section: str,
    table: Mapping[str, Any],
    keys: Mapping[str, Mapping[str, _Checker]],
    defaults: Mapping[str, Mapping[str, Any]],
    noun: str,
) -> dict[str, Any]:
    """A section whose ``kind`` selects its keys (``[path]``, ``[disturbance]``):
    ``keys[kind]`` are the checkers (required unless in ``defaults[kind]``)."""
    if "kind" not in table:
        kinds = ", ".join(repr(k) for k in keys)
        raise ConfigError(f"{section}.kind: missing; required, allowed {kinds}", key=f"{section}.kind")
    kind = _choice(tuple(keys))(f"{section}.kind", table["kind"])
    checkers = keys[kind]
    _reject_unknown(section, table, ("kind", *checkers), what=f" for a {kind} {noun}")
    out: dict[str, Any] = {"kind": kind}
    given_defaults = defaults.get(kind, {})
    for key, check in checkers.items():
        if key in table:
            out[key] = check(f"{section}.{key}", table[key])
        elif key in given_defaults:
            out[key] = copy.deepcopy(given_defaults[key])
        else:
            raise ConfigError(
                f"{section}.{key}: missing; required for a {kind} {noun} (keys: {', '.join(checkers)})",
                key=f"{section}.{key}",
            )
    return out


def _controller_model(
    model: Mapping[str, Any],
    errors: Mapping[str, Any],
    vehicle: Mapping[str, Any],
    names: tuple[str, ...],
    kind_name: str,
) -> tuple[dict[str, Any], dict[str, float]]:
    """``[controller.model]`` and ``[controller.model_error]``: the parameters
    ``names`` of model ``kind_name`` given or defaulted from the plant's
    (without those stated as errors), and the relative errors."""
    _reject_unknown("controller.model", model, ("model", *names))
    _reject_unknown("controller.model_error", errors, names)
    kind = _choice((kind_name,))("controller.model.model", model.get("model", kind_name))
    out_errors: dict[str, float] = {}
    for name in names:
        if name not in errors:
            continue
        key = f"controller.model_error.{name}"
        if name in model:
            raise ConfigError(
                f"{key}: controller.model.{name} is given as well; state the controller's {name} "
                f"either as a value ([controller.model]) or as a relative error of the plant's "
                f"([controller.model_error]), not both",
                key=key,
            )
        e = _number(key, errors[name])
        if not e > -1.0:
            raise ConfigError(
                f"{key} = {_show(errors[name])}: out of range, allowed (-1, inf) "
                f"(the controller's value is vehicle.{name} * (1 + e))",
                key=key,
            )
        out_errors[name] = e
    out: dict[str, Any] = {"model": kind}
    for name in names:
        if name not in out_errors:
            out[name] = _number(f"controller.model.{name}", model[name]) if name in model else float(vehicle[name])
    return out, out_errors
