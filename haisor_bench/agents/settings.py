"""Agent settings: the keyword arguments an agent's constructor takes.

A setting is a constructor parameter (typed by its annotation, or by its default when it
has none) or a field of a parameter annotated with a config dataclass, e.g.

```python
@dataclass(frozen=True)
class SearchConfig:
    iterations: int = 20


class MyAgent:
    def __init__(self, checkpoint: Path | None = None, search: SearchConfig = SearchConfig()):
        ...
```

takes ``checkpoint`` and ``iterations``. Values come from ``--agent-arg KEY=VALUE`` (text,
parsed into the type) or a task file's ``[agent]`` table (TOML values, type-checked).
"""

from __future__ import annotations

import dataclasses
import inspect
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from haisor_bench.errors import InputError
from haisor_bench.typed import coerce, parse_pairs, to_plain


@dataclass(frozen=True)
class Setting:
    name: str
    annotation: Any
    default: Any
    parameter: str
    """the constructor parameter it fills: itself, or the config dataclass holding it."""

    @property
    def required(self) -> bool:
        return self.default is inspect.Parameter.empty


def agent_settings(cls: type) -> dict[str, Setting]:
    """Every setting ``cls`` accepts, by name."""
    out: dict[str, Setting] = {}

    def add(setting: Setting) -> None:
        if setting.name in out:
            raise TypeError(f"{cls.__name__}: two settings named {setting.name!r}")
        out[setting.name] = setting

    for name, annotation, default in _parameters(cls):
        if not dataclasses.is_dataclass(annotation):
            add(Setting(name, annotation, default, name))
            continue
        hints = typing.get_type_hints(annotation)
        for f in dataclasses.fields(annotation):
            value = getattr(default, f.name) if default is not inspect.Parameter.empty else _field_default(f)
            add(Setting(f.name, hints[f.name], value, name))
    return out


def parse_agent_args(pairs: list[str] | None) -> dict[str, str]:
    """``["KEY=VALUE", ...]`` of ``--agent-arg`` as a dict (the last of a repeated key wins)."""
    return parse_pairs(pairs, "--agent-arg")


def resolve_settings(cls: type, values: Mapping[str, Any] | None, label: str | None = None) -> dict[str, Any]:
    """``values`` typed as the settings of ``cls``: an unknown key, a value of the wrong
    type or a missing required setting is an ``InputError``."""
    label = label or getattr(cls, "name", None) or cls.__name__
    settings = agent_settings(cls)
    values = dict(values or {})
    for key in values:
        if key not in settings:
            accepted = ", ".join(settings) or "none"
            raise InputError(f"agent {label!r}: unknown setting {key!r} (accepted: {accepted})")
    missing = [s.name for s in settings.values() if s.required and s.name not in values]
    if missing:
        raise InputError(f"agent {label!r} needs the setting {missing[0]!r} (--agent-arg {missing[0]}=VALUE)")
    return {key: coerce(raw, settings[key].annotation, f"agent {label!r} setting {key!r}")
            for key, raw in values.items()}


def make_agent(cls: type, values: Mapping[str, Any] | None = None, label: str | None = None):
    """An instance of ``cls`` built from the settings ``values`` (``resolve_settings``)."""
    settings = agent_settings(cls)
    kwargs: dict[str, Any] = {}
    configs: dict[str, dict[str, Any]] = {}
    for key, value in resolve_settings(cls, values, label).items():
        parameter = settings[key].parameter
        if parameter == key:
            kwargs[key] = value
        else:
            configs.setdefault(parameter, {})[key] = value
    for name, annotation, default in _parameters(cls):
        if name in configs:
            kwargs[name] = (annotation(**configs[name]) if default is inspect.Parameter.empty
                            else dataclasses.replace(default, **configs[name]))
    try:
        return cls(**kwargs)
    except InputError:
        raise
    except Exception as exc:  # noqa: BLE001 - a plug-in's failing constructor is the user's input
        raise InputError(f"agent {getattr(cls, 'name', None) or cls.__name__}: its constructor failed: "
                         f"{type(exc).__name__}: {exc}") from exc


def describe_settings(cls: type) -> list[str]:
    """One line per setting: name, type and default, for ``agents NAME``."""
    lines = []
    for s in agent_settings(cls).values():
        kind = "" if s.annotation is inspect.Parameter.empty else f" ({_type_name(s.annotation)})"
        default = "required" if s.required else f"default {to_plain(s.default)!r}"
        lines.append(f"{s.name}{kind}: {default}")
    return lines


def _parameters(cls: type) -> list[tuple[str, Any, Any]]:
    """(name, annotation, default) of the constructor's keyword parameters; a parameter
    without an annotation is typed by its default."""
    init = cls.__init__
    if init is object.__init__:
        return []
    try:
        hints = typing.get_type_hints(init)
    except (NameError, TypeError):  # annotations that do not resolve: values pass untyped
        hints = {}
    out = []
    for name, param in inspect.signature(init).parameters.items():
        if name == "self" or param.kind in (param.VAR_POSITIONAL, param.VAR_KEYWORD):
            continue
        annotation = hints.get(name, inspect.Parameter.empty)
        if annotation is inspect.Parameter.empty and param.default not in (inspect.Parameter.empty, None):
            annotation = type(param.default)
        out.append((name, annotation, param.default))
    return out


def _field_default(f: dataclasses.Field) -> Any:
    if f.default is not dataclasses.MISSING:
        return f.default
    if f.default_factory is not dataclasses.MISSING:
        return f.default_factory()
    return inspect.Parameter.empty


def _type_name(annotation: Any) -> str:
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is typing.Literal:
        return " | ".join(map(str, args))
    if origin in (typing.Union, types.UnionType):
        return " | ".join(_type_name(a) for a in args)
    if origin in (tuple, list):
        return f"list of {_type_name(args[0]) if args else 'values'}"
    if annotation is type(None):
        return "none"
    return getattr(annotation, "__name__", str(annotation))
