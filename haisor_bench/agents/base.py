"""What an agent is.

An agent is a class with ``reset(self, env, seed)`` (a new episode on ``env``, a
``SceneOptEnv``) and ``act(self, env)`` (the next action: an int, a dict in the continuous
task). ``name`` labels it in reports. Its constructor's keyword arguments are its settings
(``agents/settings.py``): ``--agent-arg KEY=VALUE`` on the command line, the ``[agent]``
table of a task file.
Nothing needs to be inherited; ``Agent`` is the protocol the runner checks.

A run makes one instance per worker and calls ``reset`` before every episode, so ``reset``
clears whatever an episode leaves behind. An agent may also define ``setup(self, rooms)``,
called once with the run's room types before the first episode: the place to load
checkpoints, so that a missing one stops the run before it starts (exit status 2); and
``configure_env(self, config) -> config``, the ``EnvConfig`` it acts in (e.g. with the
action-space extensions of §7.5); and ``checkpoints(self, rooms) -> list[Path]``, the files
it loads for those room types, whose SHA-256 the run's ``config.json`` records beside the
regressors'; and ``make_env(self, **kwargs)``, the task it acts in, built from
``SceneOptEnv``'s keywords (the continuous agent's ``SceneOptContinuousEnv``); and
``report_note``, a sentence a reader of its results should know (how it
differs from the others), which the run records and reports print beside its name.

An agent reads the env and looks ahead on copies of it (``clone``, ``simulate``, ``replace``,
``search_copy``: the env's search interface, ``docs/agent-api.md``); it never writes an
attribute of an env.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Protocol, runtime_checkable

if TYPE_CHECKING:
    from haisor_bench.env import EnvConfig


@runtime_checkable
class Agent(Protocol):
    def reset(self, env, seed: int) -> None: ...

    def act(self, env) -> int: ...


def prepare(agent, rooms: tuple[str, ...], config: EnvConfig) -> EnvConfig:
    """Call the agent's optional hooks before a run: ``setup(rooms)``, then
    ``configure_env(config)``; returns the environment configuration it acts in."""
    if callable(getattr(agent, "setup", None)):
        agent.setup(rooms)
    configure_env = getattr(agent, "configure_env", None)
    return configure_env(config) if callable(configure_env) else config


def make_env(agent, **kwargs):
    """The task ``agent`` acts in, from ``SceneOptEnv``'s keywords: its optional
    ``make_env(**kwargs)`` hook, else ``SceneOptEnv(**kwargs)``."""
    hook = getattr(agent, "make_env", None)
    if callable(hook):
        return hook(**kwargs)
    from haisor_bench.env import SceneOptEnv  # the env's libraries load with the first episode

    return SceneOptEnv(**kwargs)


def agent_checkpoints(agent, rooms: tuple[str, ...]) -> list[Path]:
    """The files the agent loads for ``rooms`` (its optional ``checkpoints`` hook)."""
    hook = getattr(agent, "checkpoints", None)
    return [Path(path) for path in hook(rooms)] if callable(hook) else []


def agent_note(agent) -> str | None:
    """The agent's optional ``report_note``."""
    note = getattr(agent, "report_note", None)
    return str(note) if note else None
