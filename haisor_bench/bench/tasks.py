"""Benchmark tasks: where the scenes come from, how many, and how they are scored.

A task file is TOML with the fields of ``Task`` (``tasks/*.toml``); a ``[reward]`` table
sets fields of ``RewardConfig`` (the ablation switches of Table 3). Unknown keys are errors.
"""

from __future__ import annotations

import tomllib
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path

from haisor_bench.env import RewardConfig
from haisor_bench.errors import InputError
from haisor_bench.metrics import FREE_SPACE_SAMPLING, MANIPULATION_LEVELS
from haisor_bench.paths import repo_root
from haisor_bench.registry import Registry
from haisor_bench.scene import ROOM_TYPES


@dataclass(frozen=True)
class Task:
    """One benchmark task."""

    name: str = "custom"
    generator: str = "designer"
    """Scene source (``--gen``)."""
    rooms: tuple[str, ...] = ROOM_TYPES
    """Room types, each with its own column group in the report."""
    scenes: int = 10
    """Scenes per room type: indices 0 … scenes − 1 of the source."""
    seed: int = 0
    """Seed of the scene source and of every agent episode."""
    steps: int = 80
    """Step budget of an episode (§7.2)."""
    manip: str = "physics"
    """Fidelity of movable manipulation in the evaluation and the final reward: the SAPIEN
    humanoid (physics, the reference) or the fast proxy (kinematic)."""
    free_space_sampling: str = "random"
    reward: RewardConfig = field(default_factory=RewardConfig)

    def __post_init__(self):
        bad = [r for r in self.rooms if r not in ROOM_TYPES]
        if bad:
            raise InputError(f"task {self.name}: unknown room type {bad[0]!r} (known: {', '.join(ROOM_TYPES)})")
        if self.scenes < 1 or self.steps < 1:
            raise InputError(f"task {self.name}: scenes and steps must be positive")
        if self.manip not in MANIPULATION_LEVELS:
            raise InputError(f"task {self.name}: manip must be one of {', '.join(MANIPULATION_LEVELS)}")
        if self.free_space_sampling not in FREE_SPACE_SAMPLING:
            raise InputError(f"task {self.name}: free_space_sampling must be random or center")

    def to_dict(self) -> dict:
        data = asdict(self)
        data["rooms"] = list(self.rooms)
        return data


def task_from_dict(data: dict, source: str = "<task>") -> Task:
    """A task from a decoded file, strictly: a misspelt key is an error."""
    data = dict(data)
    reward = data.pop("reward", {})
    known = {f.name for f in fields(Task)} - {"reward"}
    for key in data:
        if key not in known:
            raise InputError(f"{source}: unknown task key {key!r} (known: {', '.join(sorted(known))})")
    reward_known = {f.name for f in fields(RewardConfig)}
    for key in reward:
        if key not in reward_known:
            raise InputError(f"{source}: unknown [reward] key {key!r} (known: {', '.join(sorted(reward_known))})")
    if "rooms" in data:
        rooms = data["rooms"]
        data["rooms"] = (rooms,) if isinstance(rooms, str) else tuple(rooms)
    try:
        return Task(**data, reward=RewardConfig(**reward))
    except TypeError as exc:
        raise InputError(f"{source}: {exc}") from None


def tasks_dir() -> Path:
    return repo_root() / "tasks"


def _discover() -> Registry[Path]:
    registry: Registry[Path] = Registry("task")
    for path in sorted(tasks_dir().glob("*.toml")):
        registry.add(path.stem, path, _description(path))
    return registry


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
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise InputError(f"{path}: cannot read task: {exc}") from None
    data.setdefault("name", path.stem)
    return task_from_dict(data, str(path))


def available_tasks() -> dict[str, str]:
    registry = _discover()
    return {name: registry.description(name) for name in registry}


def override(task: Task, **changes) -> Task:
    """The task with the given fields replaced (None leaves a field as it is)."""
    return replace(task, **{k: v for k, v in changes.items() if v is not None})
