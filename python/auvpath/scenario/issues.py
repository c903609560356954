"""pydantic's validation errors as one :class:`~auvpath.errors.ConfigError`.

Every problem pydantic found becomes one ``(key, message)`` pair: the key is
dotted and indexed as the user wrote it (``controller.k1``,
``path.points[3][1]``), the message starts with the key and says what is
allowed. The section models (:mod:`auvpath.scenario.schema`) word their own
unknown and missing keys; the value types (:mod:`auvpath.scenario.fields`)
word their rejections. The union tags in pydantic's error locations
(``"=path:line"``) identify the model a location is in and are dropped from
the key.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Union, get_args, get_origin

from pydantic import BaseModel, ValidationError

from auvpath.errors import ConfigError
from auvpath.scenario import schema
from auvpath.scenario.fields import show

__all__ = ["combine", "problems"]


def _model_of(annotation: Any) -> type[BaseModel] | None:
    """The section model an annotation holds (through Annotated / Optional),
    or None for a union of several (a tag follows in the location)."""
    while get_origin(annotation) is not None and get_origin(annotation) is not Union:
        if hasattr(annotation, "__metadata__"):
            annotation = get_args(annotation)[0]
            continue
        break
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    return None


def _walk(loc: Sequence[int | str]) -> tuple[str, type[BaseModel] | None]:
    """The dotted key of ``loc`` and the model its last element is a key of."""
    key = ""
    model: type[BaseModel] | None = None
    parent: type[BaseModel] | None = None
    for part in loc:
        if isinstance(part, str) and part.startswith("="):
            model = schema.TAGGED.get(part)
            continue
        parent = model
        if isinstance(part, int):
            key += f"[{part}]"
            model = None
            continue
        key = f"{key}.{part}" if key else part
        field = model.model_fields.get(part) if model is not None else None
        model = _model_of(field.annotation) if field is not None else None
    return key, parent


def _join(key: str, at: str) -> str:
    if not at:
        return key
    if not key:
        return at.lstrip(".")
    return key + at if at[0] in ".[" else f"{key}.{at}"


def problems(error: ValidationError) -> list[tuple[str, str]]:
    """Every problem of ``error`` as (dotted key, message)."""
    out = []
    for e in error.errors(include_url=False):
        key, parent = _walk(e["loc"])
        kind = e["type"]
        ctx = e.get("ctx") or {}
        name = key.rsplit(".", 1)[-1]
        if kind == "auvpath":
            key = _join(key, ctx.get("at", ""))
            rest = ctx["rest"]
        elif kind == "extra_forbidden" and parent is not None and issubclass(parent, schema.Section):
            rest = parent.unknown_key(name, e["input"])
        elif kind == "missing" and parent is not None and issubclass(parent, schema.Section):
            rest = parent.missing_key(name)
        elif kind in ("model_type", "model_attributes_type", "dict_type"):
            value = e["input"]
            rest = f" = {show(value)}: wrong type {type(value).__name__}, expected a table"
        elif kind == "literal_error":
            rest = f" = {show(e['input'])}: unknown, allowed {ctx.get('expected', '')}"
        else:  # pragma: no cover - a pydantic check the schema does not use
            rest = f": {e['msg']}"
        out.append((key, key + rest))
    return out


def combine(found: Sequence[tuple[str | None, str]]) -> ConfigError:
    """One ConfigError for several problems: ``key`` is the first problem's,
    the message lists all of them, ``errors`` holds each as a ConfigError."""
    errors = [ConfigError(message, key=key) for key, message in found]
    if len(errors) == 1:
        return errors[0]
    more = len(errors) - 1
    message = f"{errors[0].message}\nand {more} more problem{'s' if more > 1 else ''}:"
    message += "".join(f"\n- {e.message}" for e in errors[1:])
    return ConfigError(message, key=errors[0].key, errors=errors)
