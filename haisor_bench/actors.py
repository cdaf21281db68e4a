"""Actors: long-lived workers addressed one by one, for work that must return to the same
worker (environments stepping in lockstep, as a vectorized environment's).

``group.call(fn, args)`` runs ``fn(state_i, args[i])`` on every worker ``i`` at once, where
``state_i = setup(setup_arg)`` was built when the group started, and returns the results in
worker order. ``LocalActors`` keeps its workers in this process; the executors of
``haisor_bench.bench.executors`` give groups in other processes or on a Ray cluster.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

Setup = Callable[[Any], Any]
Job = Callable[[Any, Any], Any]


class ActorGroup(Protocol):
    size: int

    def call(self, fn: Job, args: list) -> list:
        """``fn(state_i, args[i])`` on every worker ``i``, all at once; results in worker order."""
        ...

    def close(self) -> None:
        ...


class LocalActors:
    """Actors as objects of this process (the serial executor's)."""

    def __init__(self, n: int, setup: Setup, setup_arg: Any):
        self.states = [setup(setup_arg) for _ in range(n)]
        self.size = n

    def call(self, fn: Job, args: list) -> list:
        return [fn(state, arg) for state, arg in zip(self.states, args)]

    def close(self) -> None:
        self.states = []
