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
BUILT_IN_DISTRIBUTION = "haisor-bench"
"""The distribution whose entry points are the built-in agents (the baselines, HAISOR)."""


def _check_agent_class(cls) -> None:
    if not isinstance(cls, type) or not all(callable(getattr(cls, m, None)) for m in ("reset", "act")):
        raise TypeError(f"{cls!r} is not an agent class (it needs reset(env, seed) and act(env))")


AGENTS: Registry[type] = Registry("agent", check=_check_agent_class)


def register_agent(name: str, description: str | None = None):
    """Class decorator: ``@register_agent("name")`` makes a built-in agent."""
    return AGENTS.register(name, description)


def _entry_points() -> tuple[dict, dict[str, str]]:
    """The agents' entry points by name, and the names refused for a collision with their
    one-line reasons: a plug-in may not take a built-in's name, nor one another plug-in has."""
    by_name: dict[str, list] = {}
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        by_name.setdefault(ep.name, []).append(ep)
    usable, refused = {}, {}
    for name, eps in by_name.items():
        dists = {_distribution(ep) for ep in eps}
        built_in = name in AGENTS or BUILT_IN_DISTRIBUTION in dists
        if len(dists) == 1 and name not in AGENTS:
            usable[name] = eps[0]
            continue
        others = ", ".join(sorted(f"{ep.value} of {_distribution(ep)}" for ep in eps
                                  if _distribution(ep) != BUILT_IN_DISTRIBUTION))
        refused[name] = (f"agent plug-in {others} takes the built-in name {name!r}: rename its entry point"
                         if built_in else f"agent name {name!r} is taken by several plug-ins ({others}): "
                                          "rename all but one's entry point")
        if BUILT_IN_DISTRIBUTION in dists:
            usable[name] = next(ep for ep in eps if _distribution(ep) == BUILT_IN_DISTRIBUTION)
    return usable, refused


def _distribution(ep) -> str:
    dist = getattr(ep, "dist", None)
    return dist.metadata["Name"] if dist is not None else "an unnamed distribution"


def name_collisions() -> list[str]:
    """One line per agent name that plug-ins contest (``agents`` and ``run`` refuse them)."""
    return sorted(_entry_points()[1].values())


def load_agent(spec: str) -> type:
    """The agent class named by ``spec``: a built-in, an installed plug-in, or
    ``package.module:ClassName``. A module that fails to import, a missing class and a name
    that plug-ins contest are bad input, one line naming the plug-in and its own error."""
    eps, refused = _entry_points()
    if spec in refused:
        raise InputError(refused[spec])
    if ":" in spec:
        module_name, _, attr = spec.partition(":")
        try:
            cls = getattr(importlib.import_module(module_name), attr)
        except Exception as exc:  # noqa: BLE001 - a broken plug-in module is the user's input
            raise InputError(f"cannot load agent {spec!r}: {type(exc).__name__}: {exc}") from exc
    elif spec in AGENTS:
        return AGENTS.get(spec)
    elif spec in eps:
        try:
            cls = eps[spec].load()
        except Exception as exc:  # noqa: BLE001 - a broken plug-in is the user's input
            raise InputError(f"cannot load agent plug-in {spec!r} ({eps[spec].value}): "
                             f"{type(exc).__name__}: {exc}") from exc
    else:
        known = sorted(set(AGENTS) | set(eps))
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
    for name, ep in _entry_points()[0].items():
        if name in out:
            continue
        try:
            doc = ep.load().__doc__ or ""
            out[name] = doc.strip().splitlines()[0] if doc.strip() else f"({ep.value})"
        except Exception as exc:  # noqa: BLE001 - listing must survive a broken plug-in
            out[name] = f"(cannot be loaded: {exc})"
    return dict(sorted(out.items()))
