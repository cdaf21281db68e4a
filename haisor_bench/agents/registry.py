"""Where agents are found: built-ins registered with ``@register_agent``, installed
packages that declare an entry point in the ``haisor_bench.agents`` group, and
``package.module:ClassName`` given directly."""

from __future__ import annotations

import difflib
import importlib
from importlib.metadata import entry_points

from haisor_bench.errors import InputError
from haisor_bench.registry import Registry

ENTRY_POINT_GROUP = "haisor_bench.agents"


def _check_agent_class(cls) -> None:
    if not isinstance(cls, type) or not all(callable(getattr(cls, m, None)) for m in ("reset", "act")):
        raise TypeError(f"{cls!r} is not an agent class (it needs reset(env, seed) and act(env))")


AGENTS: Registry[type] = Registry("agent", check=_check_agent_class)


def register_agent(name: str, description: str | None = None):
    """Class decorator: ``@register_agent("name")`` makes a built-in agent."""
    return AGENTS.register(name, description)


def _entry_points() -> dict:
    return {ep.name: ep for ep in entry_points(group=ENTRY_POINT_GROUP)}


def load_agent(spec: str) -> type:
    """The agent class named by ``spec``: a built-in, an installed plug-in, or
    ``package.module:ClassName``."""
    if ":" in spec:
        module_name, _, attr = spec.partition(":")
        try:
            cls = getattr(importlib.import_module(module_name), attr)
        except (ImportError, AttributeError) as exc:
            raise InputError(f"cannot load agent {spec!r}: {exc}") from None
    elif spec in AGENTS:
        return AGENTS.get(spec)
    elif spec in (eps := _entry_points()):
        try:
            cls = eps[spec].load()
        except Exception as exc:  # noqa: BLE001 - a broken plug-in is the user's input
            raise InputError(f"cannot load agent plug-in {spec!r} ({eps[spec].value}): {exc}") from None
    else:
        known = sorted(set(AGENTS) | set(_entry_points()))
        close = difflib.get_close_matches(spec, known, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise InputError(f"unknown agent {spec!r}{hint} (known: {', '.join(known)}; "
                         "or give package.module:ClassName)")
    try:
        _check_agent_class(cls)
    except TypeError as exc:
        raise InputError(str(exc)) from None
    return cls


def agent_name(cls: type, spec: str) -> str:
    """The agent's label in reports: its ``name``, else how it was named."""
    return getattr(cls, "name", None) or spec


def available_agents() -> dict[str, str]:
    """Every agent that can be named, with a one-line description."""
    out = {name: AGENTS.description(name) for name in AGENTS}
    for name, ep in _entry_points().items():
        if name in out:
            continue
        try:
            doc = ep.load().__doc__ or ""
            out[name] = doc.strip().splitlines()[0] if doc.strip() else f"({ep.value})"
        except Exception as exc:  # noqa: BLE001 - listing must survive a broken plug-in
            out[name] = f"(cannot be loaded: {exc})"
    return dict(sorted(out.items()))
