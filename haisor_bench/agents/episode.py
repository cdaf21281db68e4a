"""The episode loop: one agent optimising one scene, every step recorded. ``run``,
``optimize``, the trainings and the tests all go through ``run_episode``."""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from typing import Any, Literal

StopReason = Literal["stop", "budget"]


@dataclass(frozen=True)
class Step:
    """One action and what it did. ``action`` is the env's action in plain values (an int;
    a dict in the continuous task). ``object`` is the moved object's id, ``"stop"`` for a
    stop action, or None for an action that names no object; ``direction`` is a discrete
    move's (``+x``, ``-x``, ``+z``, ``-z``), None for the rest. ``shift`` (metres) and
    ``turn`` (radians) are what a continuous move made, None in the discrete task."""

    step: int
    action: int | dict
    object: str | None
    direction: str | None
    reward: float
    collision: int
    free_space: float
    illegal: bool
    shift: tuple[float, float] | None = None
    turn: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """The step's fields; a discrete step's without the continuous ones."""
        out = asdict(self)
        for key in ("shift", "turn"):
            if out[key] is None:
                del out[key]
        return out


@dataclass
class Episode:
    scene_id: str
    seed: int
    initial: dict[str, Any]
    """The scene's collision, free space, … before the first action (the env's reset info)."""
    steps: list[Step] = field(default_factory=list)
    stop_reason: StopReason = "budget"
    """``stop``: the agent chose a stop action; ``budget``: the step budget ran out."""
    wall_time_s: float = 0.0
    """Time of ``agent.reset`` and every ``act`` and ``step``."""

    @property
    def actions(self) -> list[int | dict]:
        return [s.action for s in self.steps]

    @property
    def rewards(self) -> list[float]:
        return [s.reward for s in self.steps]

    @property
    def total_return(self) -> float:
        return float(sum(self.rewards))

    @property
    def illegal(self) -> int:
        return sum(s.illegal for s in self.steps)

    @property
    def moves(self) -> int:
        """Actions other than the final stop."""
        return len(self.steps) - (self.stop_reason == "stop")

    def log(self) -> list[dict[str, Any]]:
        """Every step as a JSON-ready dict (a run's ``actions/SCENE.json``)."""
        return [s.to_dict() for s in self.steps]


def run_episode(env, agent, seed: int) -> Episode:
    """Reset ``env`` and ``agent`` with ``seed`` and let the agent act until it stops or
    the step budget ends. Exceptions of the agent propagate: the caller decides what a
    failure costs."""
    _, info = env.reset(seed=seed)
    episode = Episode(scene_id=info["scene_id"], seed=seed,
                      initial={k: v for k, v in info.items() if k not in ("scene_id", "steps")})
    t0 = time.perf_counter()
    agent.reset(env, seed)
    while True:
        action = agent.act(env)
        plain = env.plain_action(action)
        obj, direction = env.describe_action(action)
        _, reward, terminated, truncated, info = env.step(action)
        episode.steps.append(Step(env.steps, plain, obj, direction, float(reward), int(info["collision"]),
                                  float(info["free_space"]), bool(info["illegal"]), info.get("shift"),
                                  info.get("turn")))
        if terminated or truncated:
            episode.stop_reason = "stop" if terminated else "budget"
            break
    episode.wall_time_s = time.perf_counter() - t0
    return episode
