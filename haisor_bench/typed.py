"""Typed settings from text and TOML: one mechanism for task-file tables (strict
dataclasses) and agent settings (a constructor's signature).

A value is checked against a field's annotation: ``bool``, ``int``, ``float``, ``str``,
``Path``, ``Literal[...]``, ``X | None``, ``tuple[X, ...]`` and ``list[X]``. ``Text`` (what
the command line gives) is parsed into the type: ``3``, ``true``, ``none``, ``a,b``;
decoded TOML must already have it, except that an integer is a float and a string a path.
Every problem is an ``InputError`` naming where the value came from, the key and what was
expected.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal, Union

from haisor_bench.errors import InputError


class Text(str):
    """A value typed on the command line, to be parsed into its setting's type."""


def parse_pairs(pairs: list[str] | None, option: str) -> dict[str, Text]:
    """``["KEY=VALUE", ...]`` from the command line's ``option`` as a dict (the last of a
    repeated key wins)."""
    out = {}
    for pair in pairs or []:
        key, sep, value = pair.partition("=")
        if not sep or not key.strip():
            raise InputError(f"{option} {pair!r}: expected KEY=VALUE")
        out[key.strip()] = Text(value)
    return out


_TRUE = ("true", "yes", "on", "1")
_FALSE = ("false", "no", "off", "0")
_NONE = ("none", "null")


def coerce(value: Any, annotation: Any, where: str) -> Any:
    """``value`` as ``annotation``; ``Text`` is parsed, anything else type-checked."""
    text = isinstance(value, Text)
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if annotation is Any or annotation is inspect.Parameter.empty:
        return str(value) if text else value
    if origin in (Union, types.UnionType):
        nullable = type(None) in args
        if nullable and (value is None or (text and value.lower() in _NONE)):
            return None
        errors = []
        for option in (a for a in args if a is not type(None)):
            try:
                return coerce(value, option, where)
            except InputError as exc:
                errors.append(str(exc))
        raise InputError(errors[0] if len(errors) == 1 else f"{where}: {value!r} fits none of {annotation}")
    if origin is Literal:
        if text:
            value = next((a for a in args if str(a) == value), value)
        if value not in args:
            raise InputError(f"{where}: {value!r} is not one of {', '.join(map(str, args))}")
        return value
    if origin in (tuple, list):
        item = args[0] if args else Any
        if text:
            value = [Text(v.strip()) for v in value.split(",") if v.strip()]
        if not isinstance(value, (list, tuple)):
            raise InputError(f"{where}: expected a list, not {value!r}")
        items = [coerce(v, item, f"{where}[{k}]") for k, v in enumerate(value)]
        return tuple(items) if origin is tuple else items
    if annotation is bool:
        if text and value.lower() in _TRUE + _FALSE:
            return value.lower() in _TRUE
        if not isinstance(value, bool):
            raise InputError(f"{where}: expected true or false, not {value!r}")
        return value
    if annotation in (int, float):
        expected = "an integer" if annotation is int else "a finite number"
        if text:
            try:
                value = annotation(value)
            except ValueError:
                raise InputError(f"{where}: expected {expected}, not {value!r}") from None
        if isinstance(value, bool) or not isinstance(value, int if annotation is int else (int, float)) \
                or not math.isfinite(value):
            raise InputError(f"{where}: expected {expected}, not {value!r}")
        return annotation(value)
    if annotation is str:
        if not isinstance(value, str):
            raise InputError(f"{where}: expected text, not {value!r}")
        return str(value)
    if annotation is Path:
        if not isinstance(value, (str, Path)):
            raise InputError(f"{where}: expected a path, not {value!r}")
        return Path(value)
    raise TypeError(f"{where}: settings of type {annotation!r} are not supported")


def dataclass_from_mapping(cls: type, data: Mapping[str, Any], where: str) -> Any:
    """An instance of dataclass ``cls`` from ``data``, strictly: an unknown key or a value
    of the wrong type is an error; missing keys keep their defaults."""
    if not isinstance(data, Mapping):
        raise InputError(f"{where}: expected a table, not {data!r}")
    hints = typing.get_type_hints(cls)
    known = [f.name for f in dataclasses.fields(cls) if f.init]
    values = {}
    for key, value in data.items():
        if key not in known:
            raise InputError(f"{where}: unknown key {key!r} (known: {', '.join(known)})")
        values[key] = coerce(value, hints[key], f"{where}.{key}")
    return cls(**values)


def to_plain(value: Any) -> Any:
    """A value as JSON can hold it: dataclasses as dicts, tuples as lists, paths as text."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: to_plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, Mapping):
        return {str(k): to_plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_plain(v) for v in value]
    if isinstance(value, Path):
        return str(value)
    return value

