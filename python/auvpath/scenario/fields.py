"""The value types of the scenario format, for the pydantic schema.

Each type is an ``Annotated`` pydantic type: a plain validator that takes the
value as the user wrote it and returns the normalised value (``1`` becomes
``1.0``, one number for an ``n``-vector becomes ``n`` copies), and the JSON
Schema of what it accepts. A rejection is a :class:`PydanticCustomError` of
type ``"auvpath"`` whose context holds the message after the key (``rest``)
and, for an entry of a list, the index suffix (``at = "[1][0]"``); the error
converter (:mod:`auvpath.scenario.issues`) puts the dotted key in front.

Ranges that the Rust constructors check are not repeated here: the core is
their one source of truth (its errors are re-raised with the scenario key).
The few ranges only the scenario format has (``simulation.dt > 0``, a model
error ``e > -1``, …) are declared with the field that has them.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Mapping
from typing import Annotated, Any

from pydantic import PlainValidator, WithJsonSchema
from pydantic_core import PydanticCustomError

__all__ = [
    "Boolean",
    "Coefficients",
    "Integer",
    "Interval",
    "Number",
    "NumberOrNumbers",
    "Numbers",
    "Point2",
    "Point3",
    "Points2",
    "Points3",
    "String",
    "choice",
    "fail",
    "finite",
    "integer",
    "intervals",
    "number",
    "rows",
    "show",
    "vector",
    "windows",
]


def fail(rest: str, at: str = "") -> PydanticCustomError:
    """A rejection: ``rest`` follows the key in the message (``" = 2: ..."``
    or ``": ..."``), ``at`` is appended to the key (``"[3]"``)."""
    return PydanticCustomError("auvpath", "{rest}", {"rest": rest, "at": at})


def show(value: Any) -> str:
    """A value as the user wrote it (TOML spelling for booleans)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return repr(value)
    return str(value)


def _wrong_type(value: Any, expected: str, at: str = "") -> PydanticCustomError:
    note = " (a boolean is not a number)" if isinstance(value, bool) and "number" in expected else ""
    return fail(f" = {show(value)}: wrong type {type(value).__name__}{note}, expected {expected}", at)


def _number(value: Any, at: str = "") -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise _wrong_type(value, "a finite number", at)
    result = float(value)
    if not math.isfinite(result):
        raise fail(f" = {show(value)}: not finite, expected a finite number", at)
    return result


def _sequence(value: Any, expected: str, at: str = "") -> list[Any]:
    if isinstance(value, (str, bytes, Mapping)) or not hasattr(value, "__iter__"):
        raise _wrong_type(value, expected, at)
    return list(value)


def _fixed(n: int, expected: str) -> Callable[[Any, str], list[float]]:
    """A list of exactly ``n`` numbers."""

    def check(value: Any, at: str = "") -> list[float]:
        items = _sequence(value, expected, at)
        if len(items) != n:
            raise fail(f": has {len(items)} entries, expected {expected}", at)
        return [_number(v, f"{at}[{i}]") for i, v in enumerate(items)]

    return check


def _list_of(item: Callable[[Any, str], Any], expected: str) -> Callable[[Any], list[Any]]:
    def check(value: Any) -> list[Any]:
        return [item(v, f"[{i}]") for i, v in enumerate(_sequence(value, expected))]

    return check


def _type(check: Callable[..., Any], schema: dict[str, Any]) -> Any:
    return Annotated[Any, PlainValidator(check), WithJsonSchema(schema)]


_NUMBER_SCHEMA: dict[str, Any] = {"type": "number"}


def _array(item: dict[str, Any], n: int | None = None, min_items: int | None = None) -> dict[str, Any]:
    out: dict[str, Any] = {"type": "array", "items": item}
    if n is not None:
        out["minItems"] = out["maxItems"] = n
    elif min_items is not None:
        out["minItems"] = min_items
    return out


def number(*, gt: float | None = None, ge: float | None = None, unit: str = "", note: str = "") -> Any:
    """A finite number, optionally with a range of its own (one the core does
    not check): ``gt`` / ``ge`` the exclusive / inclusive lower bound."""

    def check(value: Any) -> float:
        x = _number(value)
        if (gt is not None and not x > gt) or (ge is not None and not x >= ge):
            low = f"({gt:g}" if gt is not None else f"[{ge:g}"
            raise fail(f" = {show(value)}: out of range, allowed {low}, inf){unit}{note}")
        return x

    schema = dict(_NUMBER_SCHEMA)
    if gt is not None:
        schema["exclusiveMinimum"] = gt
    if ge is not None:
        schema["minimum"] = ge
    return _type(check, schema)


def _integer(value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise _wrong_type(value, "an integer")
    return int(value)


def _string(value: Any) -> str:
    if not isinstance(value, str):
        raise _wrong_type(value, "a string")
    return value


def _boolean(value: Any) -> bool:
    if not isinstance(value, bool):
        raise _wrong_type(value, "a boolean (true or false)")
    return value


def _coefficients(value: Any) -> list[float]:
    expected = "a non-empty list of coefficients [c0, c1, ...]"
    items = _sequence(value, expected)
    if not items:
        raise fail(f": empty, expected {expected}")
    return [_number(v, f"[{i}]") for i, v in enumerate(items)]


def vector(n: int) -> Any:
    """One number (used for all ``n`` entries) or a list of ``n`` numbers."""
    expected = f"a number or a list of {n} numbers"
    items = _fixed(n, expected)

    def check(value: Any) -> list[float]:
        if isinstance(value, numbers.Real) and not isinstance(value, bool):
            return [_number(value)] * n
        return items(value)

    return _type(check, {"anyOf": [_NUMBER_SCHEMA, _array(_NUMBER_SCHEMA, n)]})


_interval = _fixed(2, "an interval [lo, hi] of two numbers")
_INTERVAL_SCHEMA = _array(_NUMBER_SCHEMA, 2)


def matrix(n: int) -> Any:
    """An n x n matrix: ``n`` rows of ``n`` numbers, or ``n`` numbers (its
    diagonal); normalised to the rows."""
    expected = f"{n} rows of {n} numbers, or a list of {n} numbers (the diagonal)"
    row = _fixed(n, f"a row of {n} numbers")

    def check(value: Any) -> list[list[float]]:
        items = _sequence(value, expected)
        if len(items) != n:
            raise fail(f": has {len(items)} entries, expected {expected}")
        if all(isinstance(v, numbers.Real) and not isinstance(v, bool) for v in items):
            diagonal = [_number(v, f"[{i}]") for i, v in enumerate(items)]
            return [[diagonal[i] if i == j else 0.0 for j in range(n)] for i in range(n)]
        return [row(_sequence(r, f"a row of {n} numbers", f"[{i}]"), f"[{i}]") for i, r in enumerate(items)]

    square = _array(_array(_NUMBER_SCHEMA, n), n)
    return _type(check, {"anyOf": [square, _array(_NUMBER_SCHEMA, n)]})


def intervals(n: int) -> Any:
    """A list of ``n`` intervals [lo, hi]."""
    expected = f"a list of {n} intervals [[lo, hi], ...]"

    def check(value: Any) -> list[list[float]]:
        items = _sequence(value, expected)
        if len(items) != n:
            raise fail(f": has {len(items)} entries, expected {expected}")
        return [_interval(v, f"[{i}]") for i, v in enumerate(items)]

    return _type(check, _array(_INTERVAL_SCHEMA, n))


def windows(most: int, unit: str = "s") -> Any:
    """A list of at most ``most`` time windows [start, end) with
    0 <= start < end (start finite; end may be ``inf``)."""
    expected = f"a list of windows [[start, end], ...] ({unit})"

    def window(value: Any, at: str) -> list[float]:
        items = _sequence(value, f"a window [start, end] ({unit})", at)
        if len(items) != 2:
            raise fail(f": has {len(items)} entries, expected a window [start, end] ({unit})", at)
        start = _number(items[0], f"{at}[0]")
        end = items[1]
        if isinstance(end, bool) or not isinstance(end, numbers.Real):
            raise _wrong_type(end, "a number (inf allowed)", f"{at}[1]")
        end = float(end)
        if math.isnan(end):
            raise fail(" = nan: not a number, expected a number (inf allowed)", f"{at}[1]")
        if not 0.0 <= start < end:
            raise fail(f" = [{show(items[0])}, {show(items[1])}]: out of range, allowed 0 <= start < end ({unit})", at)
        return [start, end]

    def check(value: Any) -> list[list[float]]:
        items = _sequence(value, expected)
        if len(items) > most:
            raise fail(f": has {len(items)} windows, allowed at most {most}")
        return [window(v, f"[{i}]") for i, v in enumerate(items)]

    schema = _array(_array({"type": "number"}, 2))
    schema["maxItems"] = most
    return _type(check, schema)


def rows(n: int) -> Any:
    """A list of rows of ``n`` numbers each."""
    row = _fixed(n, f"a row of {n} numbers")

    def check(value: Any) -> list[list[float]]:
        out = []
        for i, r in enumerate(_sequence(value, f"a list of rows of {n} numbers [[...], ...]")):
            items = _sequence(r, f"a row of {n} numbers", f"[{i}]")
            if len(items) != n:
                # the row's length is a problem of the table (its key), as the core reports it
                raise fail(f"[{i}]: has {len(items)} entries, expected a row of {n} numbers")
            out.append(row(items, f"[{i}]"))
        return out

    return _type(check, _array(_array(_NUMBER_SCHEMA, n)))


_point2 = _fixed(2, "a point [x, y] of two numbers")
_point3 = _fixed(3, "a 3-vector [x, y, z] of three numbers")

Number = _type(_number, _NUMBER_SCHEMA)
Integer = _type(_integer, {"type": "integer"})
String = _type(_string, {"type": "string"})
Boolean = _type(_boolean, {"type": "boolean"})
Point2 = _type(_point2, _array(_NUMBER_SCHEMA, 2))
Point3 = _type(_point3, _array(_NUMBER_SCHEMA, 3))
Points2 = _type(_list_of(_point2, "a list of points [[x, y], ...]"), _array(_array(_NUMBER_SCHEMA, 2)))
Points3 = _type(_list_of(_point3, "a list of points [[x, y, z], ...]"), _array(_array(_NUMBER_SCHEMA, 3)))
Interval = _type(_interval, _INTERVAL_SCHEMA)
Coefficients = _type(_coefficients, _array(_NUMBER_SCHEMA, min_items=1))
Numbers = _type(
    _list_of(lambda v, at: _number(v, at), "a list of numbers"),
    _array(_NUMBER_SCHEMA),
)


def _number_or_numbers(value: Any) -> float | list[float]:
    if isinstance(value, (list, tuple)):
        return [_number(v, f"[{i}]") for i, v in enumerate(value)]
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise _wrong_type(value, "a finite number or a list of numbers")
    return _number(value)


#: A number, or a list of numbers (a time series).
NumberOrNumbers = _type(_number_or_numbers, {"anyOf": [_NUMBER_SCHEMA, _array(_NUMBER_SCHEMA)]})


def choice(*allowed: str) -> Any:
    """One of the strings ``allowed``."""

    def check(value: Any) -> str:
        text = _string(value)
        if text not in allowed:
            raise fail(f" = {text!r}: unknown, allowed {', '.join(repr(a) for a in allowed)}")
        return text

    return _type(check, {"type": "string", "enum": list(allowed)})


def finite(value: Any) -> float:
    """A finite number (not a boolean) as a float, or a rejection."""
    return _number(value)


def integer(value: Any) -> int:
    """An integer (not a boolean), or a rejection."""
    return _integer(value)
