"""Benchmark tasks: where the scenes come from, how many, and how they are scored.

A task file is TOML (``tasks/*.toml``): the top-level keys are the fields of ``Task``
(``generator``, ``rooms``, ``scenes``, ``seed``), and strict tables set the configs passed
down: ``[env]`` (``EnvConfig``: step budget, manipulation fidelity, free-space sampling),
``[reward]`` (``RewardConfig``: the ablation switches of Table 3), ``[physics]``
(``PhysicsConfig``), ``[trial]`` (``TrialConfig``) and ``[agent]`` (the agent's settings,
checked against the agent when a run starts). A misspelt key is an error.
"""

from __future__ import annotations

import tomllib
import typing
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

from haisor_bench.env import EnvConfig, RewardConfig
from haisor_bench.errors import InputError
from haisor_bench.generators import DEFAULT_GENERATOR
from haisor_bench.paths import repo_root
from haisor_bench.registry import Registry
from haisor_bench.scene import ROOM_TYPES, RoomType
from haisor_bench.sim.config import PhysicsConfig, TrialConfig
from haisor_bench.typed import coerce, dataclass_from_mapping, to_plain

TABLES = {"env": EnvConfig, "reward": RewardConfig, "physics": PhysicsConfig, "trial": TrialConfig}


@dataclass(frozen=True)
class Task:
    """One benchmark task."""

    name: str = "custom"
    generator: str = DEFAULT_GENERATOR
    """Scene source (``--gen``)."""
    rooms: tuple[RoomType, ...] = ROOM_TYPES
    """Room types, each with its own column group in the report."""
    scenes: int = 10
    """Scenes per room type: indices 0 … scenes − 1 of the source."""
    seed: int = 0
    """Seed of the scene source and of every agent episode."""
    env: EnvConfig = field(default_factory=EnvConfig)
    reward: RewardConfig = field(default_factory=RewardConfig)
    physics: PhysicsConfig = field(default_factory=PhysicsConfig)
    trial: TrialConfig = field(default_factory=TrialConfig)
    agent: dict[str, Any] = field(default_factory=dict)
    """Settings of the agent that runs the task (``--agent-arg`` adds to and overrides them)."""

    def __post_init__(self):
        bad = [r for r in self.rooms if r not in ROOM_TYPES]
        if bad:
            raise InputError(f"task {self.name}: unknown room type {bad[0]!r} (known: {', '.join(ROOM_TYPES)})")
        if self.scenes < 1:
            raise InputError(f"task {self.name}: scenes must be positive (got {self.scenes})")
        if self.env.steps < 1:
            raise InputError(f"task {self.name}: [env] steps must be positive (got {self.env.steps})")

    def to_dict(self) -> dict:
        return to_plain(self)


def task_from_dict(data: dict, source: str = "<task>") -> Task:
    """A task from a decoded file, strictly: a misspelt key is an error."""
    data = dict(data)
    values: dict[str, Any] = {}
    for table, cls in TABLES.items():
        if table in data:
            values[table] = dataclass_from_mapping(cls, data.pop(table), f"{source}: [{table}]")
    agent = data.pop("agent", {})
    if not isinstance(agent, dict):
        raise InputError(f"{source}: [agent] must be a table of settings")
    values["agent"] = agent
    if isinstance(data.get("rooms"), str):
        data["rooms"] = [data["rooms"]]
    hints = typing.get_type_hints(Task)
    known = [f.name for f in fields(Task) if f.name not in TABLES and f.name != "agent"]
    for key, value in data.items():
        if key not in known:
            tables = ", ".join(f"[{t}]" for t in (*TABLES, "agent"))
            raise InputError(f"{source}: unknown task key {key!r} (known: {', '.join(known)}; tables: {tables})")
        values[key] = coerce(value, hints[key], f"{source}: {key}")
    try:
        return Task(**values)
    except InputError as exc:  # checks across fields name the file too
        raise InputError(f"{source}: {exc}") from None


def tasks_dir() -> Path:
    return repo_root() / "tasks"


def _discover() -> Registry[Path]:
    registry: Registry[Path] = Registry("task")
    for path in sorted(tasks_dir().glob("*.toml")):
        if not _is_suite_file(path):
            registry.add(path.stem, path, _description(path))
    return registry


def _is_suite_file(path: Path) -> bool:
    """A suite (``bench.suites``) rather than a task: its ``[suite]`` table says so. An
    unreadable file counts as a task, whose loading reports what is wrong."""
    try:
        return "suite" in tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        return False


def _description(path: Path) -> str:
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("#"):
            return line.lstrip("# ").strip()
    return ""


def load_task(spec: str | Path) -> Task:
    """A task by file path or by the name of a file in ``tasks/``."""
    path = Path(spec)
    if not path.is_file():
        path = _discover().get(str(spec))
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise InputError(f"{path}: cannot read task: {exc}") from None
    data.setdefault("name", path.stem)
    return task_from_dict(data, str(path))


def available_tasks() -> dict[str, str]:
    """The task files of ``tasks/`` (suites apart) and their first comment lines."""
    registry = _discover()
    return {name: registry.description(name) for name in registry}


def recorded_task(task: dict | None) -> dict | None:
    """A task as a run's or suite's record holds it, with today's defaults for the fields
    it predates (a run made before bodies is the adult's), so that such a run resumes."""
    try:
        return task_from_dict(task, "the recorded task").to_dict() if isinstance(task, dict) else task
    except InputError:
        return task


def override(task: Task, **changes) -> Task:
    """The task with the given fields replaced (None leaves a field as it is); ``steps``,
    ``manip``, ``free_space_sampling`` and ``body`` go to its ``env``, ``agent`` settings are
    added to the task's own."""
    changes = {k: v for k, v in changes.items() if v is not None}
    env = {k: changes.pop(k) for k in ("steps", "manip", "free_space_sampling", "body") if k in changes}
    if env:
        changes["env"] = replace(task.env, **env)
    if "agent" in changes:
        changes["agent"] = {**task.agent, **changes["agent"]}
    return replace(task, **changes)
