"""What an agent is.

An agent is a class with ``reset(self, env, seed)`` (a new episode on ``env``, a
``SceneOptEnv``) and ``act(self, env) -> int`` (the next action). ``name`` labels it in
reports. Its constructor's keyword arguments are its settings (``agents/settings.py``):
``--agent-arg KEY=VALUE`` on the command line, the ``[agent]`` table of a task file.
Nothing needs to be inherited; ``Agent`` is the protocol the runner checks.

A run makes one instance per worker and calls ``reset`` before every episode, so ``reset``
clears whatever an episode leaves behind. An agent may also define ``setup(self, rooms)``,
called once with the run's room types before the first episode: the place to load
checkpoints, so that a missing one stops the run before it starts (exit status 2).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable


@runtime_checkable
class Agent(Protocol):
    def reset(self, env, seed: int) -> None: ...

    def act(self, env) -> int: ...
