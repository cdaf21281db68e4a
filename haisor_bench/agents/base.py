"""What an agent is.

An agent is a class with ``reset(self, env, seed)`` (a new episode on ``env``, a
``SceneOptEnv``) and ``act(self, env) -> int`` (the next action). ``name`` labels it in
reports. Its constructor's keyword arguments are its settings (``agents/settings.py``):
``--agent-arg KEY=VALUE`` on the command line, the ``[agent]`` table of a task file.
Nothing needs to be inherited; ``Agent`` is the protocol the runner checks.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable


@runtime_checkable
class Agent(Protocol):
    def reset(self, env, seed: int) -> None: ...

    def act(self, env) -> int: ...
