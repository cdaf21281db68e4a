"""One small registry type for every extension point (agents, generators, tasks)."""

from __future__ import annotations

import difflib
from collections.abc import Callable, Iterator
from typing import Generic, TypeVar

from haisor_bench.errors import InputError

T = TypeVar("T")


class Registry(Generic[T]):
    """Maps names to entries of one kind, with a "did you mean …?" on a typo.

    Args:
        kind: what the entries are, used in messages ("agent", "generator").
        check: optional validator called on every entry at registration; it raises
            ``TypeError`` for an entry of the wrong type.
    """

    def __init__(self, kind: str, check: Callable[[T], None] | None = None):
        self.kind = kind
        self._check = check
        self._entries: dict[str, T] = {}
        self._descriptions: dict[str, str] = {}

    def register(self, name: str, description: str | None = None) -> Callable[[T], T]:
        """Decorator: ``@registry.register("name")`` adds the decorated entry."""

        def decorate(entry: T) -> T:
            self.add(name, entry, description)
            return entry

        return decorate

    def add(self, name: str, entry: T, description: str | None = None) -> None:
        if name in self._entries and self._entries[name] is not entry:
            raise ValueError(f"{self.kind} {name!r} is already registered")
        if self._check is not None:
            self._check(entry)
        self._entries[name] = entry
        self._descriptions[name] = description or _first_line(getattr(entry, "__doc__", None))

    def get(self, name: str) -> T:
        try:
            return self._entries[name]
        except KeyError:
            raise InputError(self.unknown_message(name)) from None

    def unknown_message(self, name: str) -> str:
        known = sorted(self._entries)
        close = difflib.get_close_matches(name, known, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        return f"unknown {self.kind} {name!r}{hint} (known: {', '.join(known) or 'none'})"

    def entries(self) -> list[T]:
        """The entries in the order they were registered."""
        return list(self._entries.values())

    def description(self, name: str) -> str:
        return self._descriptions[name]

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def __iter__(self) -> Iterator[str]:
        return iter(sorted(self._entries))

    def __len__(self) -> int:
        return len(self._entries)


def _first_line(doc: str | None) -> str:
    return doc.strip().splitlines()[0].strip() if doc and doc.strip() else ""
