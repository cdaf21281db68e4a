"""The HAISOR agent and its Table 3 ablations.

``haisor`` acts by MCTS over the Q-values of the network trained for the room type
(``assets/checkpoints/haisor-ROOM.pt``) and stops when the stop action wins or the step
budget ends. The variants are thin subclasses that change class attributes only: which
checkpoint they load, how they search, which reward terms their search (and training)
uses: the eight ablations of Table 3, and ``haisor-openings``, which also keeps doors and
windows clear. They are found through the ``haisor_bench.agents`` entry points of this
distribution, so that naming another agent does not import the network's libraries.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import ClassVar

import numpy as np

from haisor_bench.agents.haisor.config import SearchConfig
from haisor_bench.agents.haisor.mcts import MCTS, StateMemo
from haisor_bench.agents.haisor.qnet import QEvaluator, load_qnet
from haisor_bench.env import EnvConfig, RewardConfig
from haisor_bench.env.config import Extension
from haisor_bench.errors import InputError
from haisor_bench.manifest import checkpoints_dir


def qnet_checkpoint(variant: str, room_type: str, folder: Path | None = None) -> Path:
    return (folder or checkpoints_dir()) / f"{variant}-{room_type}.pt"


def train_command(variant: str, room_type: str) -> str:
    flag = "" if variant == "haisor" else f" --variant {variant.removeprefix('haisor-')}"
    return f"python -m haisor_bench train haisor --room {room_type}{flag} --out assets/checkpoints"


class HaisorAgent:
    """HAISOR (paper §6): MCTS over the Q-values of a GCN dueling double DQN.

    The Q-network reads the two-layer scene graph; the search values states by the real
    final reward (kinematic manipulation, regressor A).

    Args:
        checkpoint: a Q-network checkpoint, or a folder of ``VARIANT-ROOM.pt`` files
            (default: the shipped ones).
        iterations, rollout, exploration, widening: the search's budget, S, C (Eq. 13) and
            the progressive widening's exponent; by default the variant's (``SearchConfig``:
            20, 20, 1.4, 1).
        extensions: extra actions (§7.5): ``rotate`` (+π/2, reward −10) and ``remove``
            (reward −25·S, S the sum of the object's width, height and depth).
    """

    name = "haisor"
    variant: ClassVar[str] = "haisor"
    """The checkpoint's name, and the ``train haisor --variant`` that makes it."""
    search_config: ClassVar[SearchConfig] = SearchConfig()
    reward: ClassVar[RewardConfig] = RewardConfig()
    """The reward terms the variant was trained on and searches with."""

    def __init__(self, checkpoint: Path | None = None, iterations: int | None = None, rollout: int | None = None,
                 exploration: float | None = None, widening: float | None = None,
                 extensions: tuple[Extension, ...] = ()):
        self.checkpoint = checkpoint
        self.extensions = extensions
        given = {"iterations": iterations, "rollout": rollout, "exploration": exploration, "widening": widening}
        self.search = replace(self.search_config, **{k: v for k, v in given.items() if v is not None})
        if self.search.iterations < 1 or self.search.rollout < 0 or not 0 <= self.search.widening <= 1:
            raise InputError(f"agent {self.name!r}: iterations must be at least 1, rollout at least 0 "
                             f"and widening in [0, 1]")
        self._networks: dict[str, QEvaluator] = {}

    @property
    def needs_network(self) -> bool:
        return self.search.use_q or not self.search.search

    def setup(self, rooms: tuple[str, ...]) -> None:
        """Load the networks of the run's room types: a missing checkpoint stops the run
        before its first scene, naming the command that trains it."""
        for room in rooms:
            self._network(room)

    def checkpoints(self, rooms: tuple[str, ...]) -> list[Path]:
        """The Q-network files of ``rooms`` (none for pure MCTS)."""
        return [self._checkpoint_path(room) for room in rooms] if self.needs_network else []

    def _checkpoint_path(self, room: str) -> Path:
        given = Path(self.checkpoint) if self.checkpoint else None
        return given if given is not None and given.suffix == ".pt" else qnet_checkpoint(self.variant, room, given)

    def _network(self, room: str) -> QEvaluator | None:
        if not self.needs_network:
            return None
        if room not in self._networks:
            path = self._checkpoint_path(room)
            net, data = load_qnet(path, f" (train it with: {train_command(self.variant, room)})")
            if data["room_type"] != room:
                raise InputError(f"{path} was trained on {data['room_type']}s, not {room}s")
            if data.get("variant") != self.variant:
                raise InputError(f"{path} is the network of {data.get('variant')!r}, not of {self.variant!r} "
                                 f"(train it with: {train_command(self.variant, room)})")
            self._networks[room] = QEvaluator(net)
        return self._networks[room]

    def configure_env(self, config: EnvConfig) -> EnvConfig:
        """The action space the agent acts in: the task's, with the extensions asked for
        (``--agent-arg extensions=rotate,remove``, §7.5)."""
        return replace(config, extensions=self.extensions) if self.extensions else config

    def reset(self, env, seed: int) -> None:
        self.rng = np.random.default_rng(seed)
        self.q = self._network(env.room)
        if self.q is not None and self.q.net.max_objects != env.config.max_objects:
            raise InputError(f"{self._checkpoint_path(env.room)} acts on rooms of up to {self.q.net.max_objects} "
                             f"objects, the task on {env.config.max_objects} (EnvConfig.max_objects)")
        self.memo = StateMemo()  # the states this episode's searches evaluate, shared by its steps

    def act(self, env) -> int:
        if not self.search.search:
            return int(np.argmax(self.q([env])[0]))
        action, _ = MCTS(self.search, self.q, self.rng, memo=self.memo).search(env.replace(reward=self.reward))
        return action


class HaisorNoIL(HaisorAgent):
    """HAISOR trained without imitation of the heuristic (Table 3)."""

    name = variant = "haisor-no-il"


class HaisorNoMCTS(HaisorAgent):
    """HAISOR acting greedily on its Q-values, without the search (Table 3)."""

    name = "haisor-no-mcts"
    search_config = SearchConfig(search=False)


class HaisorPureMCTS(HaisorAgent):
    """MCTS without the Q-network: uniform expansion and random rollouts (Table 3)."""

    name = "haisor-pure-mcts"
    search_config = SearchConfig(use_q=False)


class HaisorNoGCN(HaisorAgent):
    """HAISOR on a plain MLP over the padded, concatenated object features (§7.4)."""

    name = variant = "haisor-no-gcn"


class HaisorNoFreeSpace(HaisorAgent):
    """HAISOR trained and searching without the free-space reward (Table 3)."""

    name = variant = "haisor-no-free-space"
    reward = RewardConfig(free_space=False)


class HaisorNoManipulation(HaisorAgent):
    """HAISOR trained and searching without the manipulation reward (Table 3)."""

    name = variant = "haisor-no-manipulation"
    reward = RewardConfig(manipulation=False)


class HaisorNoCollision(HaisorAgent):
    """HAISOR trained and searching without the collision reward (Table 3)."""

    name = variant = "haisor-no-collision"
    reward = RewardConfig(collision=False)


class HaisorNoRationality(HaisorAgent):
    """HAISOR trained and searching without the rationality reward (Table 3)."""

    name = variant = "haisor-no-rationality"
    reward = RewardConfig(rationality=False)


class HaisorOpenings(HaisorAgent):
    """HAISOR trained and searching with the opening score: doors, swings, windows kept clear.

    The score is ``RewardConfig.openings``; not in the paper, which names doors and windows
    as missing (§8 (d))."""

    name = variant = "haisor-openings"
    reward = RewardConfig(openings=True)


VARIANTS = (HaisorAgent, HaisorNoIL, HaisorNoMCTS, HaisorPureMCTS, HaisorNoGCN, HaisorNoFreeSpace,
            HaisorNoManipulation, HaisorNoCollision, HaisorNoRationality, HaisorOpenings)
"""Every registered HAISOR agent (``pyproject.toml``'s entry points name them)."""
