"""The scene-optimisation task (paper §5.2) as a Gymnasium environment."""

from __future__ import annotations

import copy
import math
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.spaces import GraphInstance

from haisor_bench.assets import AssetLibrary
from haisor_bench.env.config import EnvConfig, Extension, RewardConfig
from haisor_bench.errors import InputError
from haisor_bench.generators import DEFAULT_GENERATOR, SceneSource, make_source
from haisor_bench.geometry import (
    DIRECTION_NAMES, MOVE_DIRECTIONS, FreeSpaceSampling, GraphBuilder, Layout, SceneGeometry, body_named,
)
from haisor_bench.geometry.graph import OBJECT_FEATURES, PART_FEATURES
from haisor_bench.geometry.openings import opening_states
from haisor_bench.metrics import Fidelity, Rationality, manipulation_trials
from haisor_bench.scene.categories import RoomType
from haisor_bench.scene.model import Scene
from haisor_bench.sim.config import PhysicsConfig, TrialConfig

N_DIRECTIONS = len(MOVE_DIRECTIONS)
EXTENSIONS: tuple[Extension, ...] = ("rotate", "remove")


class SceneOptEnv(gym.Env):
    """Move furniture to make a room collision-free, open and usable.

    **Description.** An episode starts from a scene (given, or drawn from a scene source at
    reset). Action ``a = i·4 + d`` moves object ``i`` by 0.1 m in direction ``d`` (0: +x,
    1: −x, 2: +z, 3: −z; Eq. 3); after the ``n`` real objects a virtual stop object has the
    four actions ``4n … 4n + 3`` (``stop_actions``), which end the episode. Moves that
    would push an object through a wall are illegal (``action_mask``), as are the padded
    actions of objects beyond ``n``: they leave the scene as it is. An action outside
    ``action_space`` is an ``InputError``.

    **Observation.** A dict: ``objects`` and ``parts``, graphs of the two-layer scene graph
    (§4.1: node features, edge features p₁ − p₂, edge links), ``part_owner`` (the object of
    every part node, Eq. 2) and ``wall`` (each object's distances to the walls, §4.3).

    **Rewards** (``RewardConfig``). Every step: the discounted difference of the collision
    score (−80 × mean part IoU) and of the free-space reward (15 × free space), and +20 the
    first time the collision count reaches 0. At the end (stop or truncation): the collision
    score, the free-space reward, the manipulation reward (−5 per part nobody can stand at,
    else 5p − 5) and the rationality reward (100 · p_real from regressor A).

    **Termination.** A stop action terminates; ``steps`` (80) actions truncate.

    The keywords are the command line's words (``gym.make("haisor_bench/SceneOpt-v0",
    gen="atiss", room="livingroom", manip="kinematic")`` passes them here); each given
    one overrides its field of ``config``.

    Args:
        scene: the scene every episode starts from; without it, every reset draws a scene
            of ``gen``.
        gen: a scene source's name (``--gen``: ``atiss``, ``designer``, ``file:PATH``, …) or a
            source object; default ``atiss``.
        room: the room type drawn from ``gen``.
        seed: the source's seed; a reset draws scene ``0 … scene_pool − 1`` from the reset seed.
        steps, manip, free_space_sampling, body: ``EnvConfig`` fields (``--steps``, ``--manip``,
            ``--free-space-sampling``, ``--body``).
        assets: an asset library folder (``--assets``), or ``library`` an ``AssetLibrary``
            (default: the bundled library).
        reward: the reward terms and their ablation switches.
        physics, trial: the SAPIEN trial's settings when ``manip`` is "physics".
        rationality: ``(layout, room_type) → p_real``; by default the shipped regressors
            A (``haisor_bench.metrics.Rationality("A")``), loaded at the first episode end.
        options of ``reset``: ``{"scene": Scene}`` or ``{"index": int}``.
    """

    metadata = {"render_modes": []}

    def __init__(self, scene: Scene | None = None, *, gen: str | SceneSource | None = None,
                 room: RoomType = "bedroom", seed: int = 0, scene_pool: int = 1000, steps: int | None = None,
                 manip: Fidelity | None = None, free_space_sampling: FreeSpaceSampling | None = None,
                 body: str | None = None,
                 assets: str | Path | None = None, library: AssetLibrary | None = None,
                 config: EnvConfig = EnvConfig(), reward: RewardConfig = RewardConfig(),
                 physics: PhysicsConfig = PhysicsConfig(), trial: TrialConfig = TrialConfig(),
                 rationality: Callable[[Layout, str], float] | None = None):
        if assets is not None and library is not None:
            raise InputError("SceneOptEnv takes assets (a folder) or library, not both")
        self.library = library or (AssetLibrary(assets) if assets is not None else AssetLibrary.bundled())
        words = {"steps": steps, "manip": manip, "free_space_sampling": free_space_sampling, "body": body}
        self._config = replace(config, **{k: v for k, v in words.items() if v is not None})
        self._reward_config = reward
        self.physics = physics
        self.trial = trial
        self.rationality = rationality if rationality is not None else Rationality("A")
        if scene is None:
            gen = DEFAULT_GENERATOR if gen is None else gen
            self.source = make_source(gen, self.library) if isinstance(gen, str) else gen
        else:
            self.source = None
        self.room = scene.room_type if scene is not None else room
        self.source_seed = seed
        self.scene_pool = scene_pool
        self._initial = scene
        unknown = [e for e in self.config.extensions if e not in EXTENSIONS]
        if unknown or len(set(self.config.extensions)) < len(self.config.extensions):
            raise InputError(f"extensions must be distinct names of {', '.join(EXTENSIONS)}, not "
                             f"{', '.join(self.config.extensions)}")
        self.per_object = N_DIRECTIONS + len(self.config.extensions)
        """K: the actions of every object, the four moves and then the extensions."""
        v = self.config.max_objects
        self.action_space = spaces.Discrete(self.per_object * (v + 1))
        box = lambda n: spaces.Box(-np.inf, np.inf, (n,), np.float32)  # noqa: E731
        self.observation_space = spaces.Dict({
            "objects": spaces.Graph(node_space=box(OBJECT_FEATURES), edge_space=box(3)),
            "parts": spaces.Graph(node_space=box(PART_FEATURES), edge_space=box(3)),
            "part_owner": spaces.Sequence(spaces.Discrete(v), stack=True),
            "wall": spaces.Sequence(spaces.Box(0.0, np.inf, (4,), np.float32), stack=True),
        })
        self.geometry: SceneGeometry | None = None

    # -- the episode ------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        options = options or {}
        scene = options.get("scene")
        if scene is None and "index" not in options and self._initial is not None:
            scene = self._initial
        if scene is None:
            index = int(options.get("index", self.np_random.integers(self.scene_pool)))
            scene = self.source.scene(self.room, self.source_seed, index)
        if len(scene.objects) > self.config.max_objects:
            raise InputError(f"{scene.id}: {len(scene.objects)} objects, the action space has room "
                             f"for {self.config.max_objects} (EnvConfig.max_objects)")
        self._rebuild(scene)
        self._steps = 0
        self._collisions = self.geometry.collision
        self._cleared = False
        self._phi_collision = self._collision_potential()
        self._phi_free = self._free_potential()
        self._phi_openings = self._openings_potential()
        return self.observation(), self._info()

    def step(self, action):
        if self.geometry is None:
            raise RuntimeError("call reset() before step()")
        action = self._checked(action)
        stop = action in self.stop_actions
        return self._transition(stop, lambda: self._move(action), 0.0 if stop else self.extension_cost(action))

    def _transition(self, stop: bool, apply: Callable[[], bool], cost: float):
        """``step``'s rewards, termination and observation around ``apply``, which changes
        the state unless ``stop`` and says whether the action was legal; ``cost`` is the
        action's own reward when legal (an extension's)."""
        self._steps += 1
        rc = self.reward_config
        terms = {"collision": 0.0, "free_space": 0.0, "first_clear": 0.0}
        terminated = stop
        legal = True
        if not terminated:
            legal = apply()
            if legal and cost:
                terms["extension"] = cost
            phi_c, phi_f = self._collision_potential(), self._free_potential()
            terms["collision"] = rc.gamma * phi_c - self._phi_collision
            terms["free_space"] = rc.gamma * phi_f - self._phi_free
            self._phi_collision, self._phi_free = phi_c, phi_f
            if rc.openings:
                phi_o = self._openings_potential()
                terms["openings"] = rc.gamma * phi_o - self._phi_openings
                self._phi_openings = phi_o
            collisions = self.geometry.collision
            if rc.first_clear and not self._cleared and self._collisions > 0 and collisions == 0:
                terms["first_clear"] = rc.first_clear_bonus
                self._cleared = True
            self._collisions = collisions
        truncated = not terminated and self.steps >= self.config.steps
        if terminated or truncated:
            terms.update(self.final_reward_terms())
        info = self._info()
        info["reward_terms"] = terms
        info["illegal"] = not legal
        return self.observation(), float(sum(terms.values())), terminated, truncated, info

    def _move(self, action: int) -> bool:
        """Apply a move's (or an extension's) action if it is legal; whether it was."""
        if not (0 <= action < self.per_object * self.n_objects) or not self.action_mask()[action]:
            return False
        i, d = divmod(action, self.per_object)
        if d < N_DIRECTIONS:
            dx, dz = MOVE_DIRECTIONS[d] * self.config.step_size
            self.geometry.move(i, float(dx), float(dz))
        elif self.config.extensions[d - N_DIRECTIONS] == "rotate":
            objects = list(self.scene.objects)
            objects[i] = replace(objects[i], yaw=math.remainder(objects[i].yaw + math.pi / 2, 2 * math.pi))
            self._rebuild(replace(self._scene, objects=tuple(objects)))
        else:
            self._rebuild(replace(self._scene, objects=tuple(o for k, o in enumerate(self.scene.objects) if k != i)))
        return True

    def _checked(self, action) -> int:
        """``action`` as an int of the action space; anything else is bad input naming both."""
        try:
            number = int(action)
        except (TypeError, ValueError):
            number = None
        if number is None or number != action or not 0 <= number < self.action_space.n:
            raise InputError(f"action {action!r} is not in the action space Discrete({self.action_space.n})")
        return number

    def extension_cost(self, action: int) -> float:
        """The reward of an extension's action (§7.5), 0 for the rest."""
        i, d = divmod(int(action), self.per_object)
        if d < N_DIRECTIONS or i >= self.n_objects:
            return 0.0
        if self.config.extensions[d - N_DIRECTIONS] == "rotate":
            return self.reward_config.rotate_cost
        return self.reward_config.remove_cost * float(np.sum(self._scene.objects[i].size))

    def final_reward_terms(self, rationality: bool = True) -> dict[str, float]:
        """The end-of-episode rewards of the current state (§5.2); ``rationality=False``
        leaves regressor A's term at 0, for callers that score many states in one batch."""
        rc = self.reward_config
        terms = {"final_collision": self._collision_potential(), "final_free_space": self._free_potential(),
                 "manipulation": 0.0, "rationality": 0.0}
        if rc.openings:
            terms["final_openings"] = self._openings_potential()
        if rc.manipulation:
            scene = self.scene if self.config.manip == "physics" else None
            for trial in manipulation_trials(self.geometry.layout, self.config.manip, scene, self.library,
                                             self.physics, self.trial, self.geometry.grid.body):
                terms["manipulation"] += (rc.manipulation_scale * trial.p + rc.manipulation_offset
                                          if trial.stand_ok else rc.stand_fail)
        if rc.rationality and rationality:
            terms["rationality"] = rc.rationality_weight * self.rationality_score()
        return terms

    def potential(self) -> float:
        """Φ(s), the collision score plus the free-space reward (plus the opening score when
        it is on): the per-step rewards are its discounted differences, so an episode's
        shaping sums to about Φ(end) − Φ(start)."""
        return self._collision_potential() + self._free_potential() + self._openings_potential()

    @property
    def cleared(self) -> bool:
        """Whether this episode has earned its first-clear bonus (§5.2 (4))."""
        return self._cleared

    # -- the search interface ---------------------------------------------------------
    def clone(self) -> SceneOptEnv:
        """An independent copy in the same state (step count, first-clear bonus, random
        stream included), for look-ahead and tree search."""
        twin = copy.copy(self)
        twin.geometry = self.geometry.copy()
        twin._np_random = copy.deepcopy(self._np_random)
        return twin

    def simulate(self, action: int) -> bool:
        """What ``step`` does to the state, counting the step, without rewards or an
        observation: a search's move. Returns whether the action was legal (an illegal or
        stop action leaves the scene as it is)."""
        action = self._checked(action)
        self._steps += 1
        return self._move(action)

    def replace(self, *, reward: RewardConfig | None = None, **config: Any) -> SceneOptEnv:
        """A clone with other reward terms and ``EnvConfig`` fields (``manip``, ``steps`` …),
        e.g. a search valuing states by its own reward. The action space stays the same."""
        changed = replace(self.config, **config)
        if (changed.extensions, changed.max_objects) != (self.config.extensions, self.config.max_objects):
            raise InputError("SceneOptEnv.replace keeps the action space: extensions and max_objects stay")
        twin = self.clone()
        twin._config = changed
        twin._reward_config = self.reward_config if reward is None else reward
        return twin

    def search_copy(self) -> SceneOptEnv:
        """A clone whose final reward uses the kinematic proxy instead of physics (a search
        values thousands of states; a physics trial takes 0.1–0.3 s a part)."""
        return self.replace(manip="kinematic" if self.config.manip != "none" else "none")

    def rationality_score(self) -> float:
        """p_real of the current state by the env's rationality scorer (regressor A by default)."""
        return float(self.rationality(self.geometry.layout, self.room))

    # -- what agents read -------------------------------------------------------------
    @property
    def config(self) -> EnvConfig:
        return self._config

    @property
    def reward_config(self) -> RewardConfig:
        return self._reward_config

    @property
    def steps(self) -> int:
        """Actions taken (``step`` and ``simulate``) since the reset."""
        return self._steps

    def observation(self) -> dict[str, Any]:
        """What ``reset`` and ``step`` return: the two-layer scene graph of the current
        state (§4.1), as described in the class docstring."""
        g = self._graphs.build(self.geometry.layout, self.geometry.wall_distances())
        f32 = np.float32
        return {
            "objects": GraphInstance(g.obj_x.astype(f32), g.obj_edge_attr.astype(f32), g.obj_edge_index.T.copy()),
            "parts": GraphInstance(g.part_x.astype(f32), g.part_edge_attr.astype(f32), g.part_edge_index.T.copy()),
            "part_owner": g.part_owner.copy(),
            "wall": g.wall.astype(f32),
        }

    @property
    def n_objects(self) -> int:
        return self.geometry.layout.n_objects

    @property
    def stop_actions(self) -> list[int]:
        """The four actions of the virtual stop object, after the real objects'."""
        n = self.n_objects
        return [self.per_object * n + d for d in range(self.per_object)]

    def action_mask(self) -> np.ndarray:
        """(K·(V + 1),) bool, the discrete action space's: moves that create no new wall collision, the extensions'
        actions likewise (a removal always, but of the last object), and stop."""
        mask = np.zeros(self.per_object * (self.config.max_objects + 1), dtype=bool)
        n, k = self.n_objects, self.per_object
        legal = np.zeros((n, k), dtype=bool)
        legal[:, :N_DIRECTIONS] = self.geometry.legal_moves(self.config.step_size)
        for column, extension in enumerate(self.config.extensions, start=N_DIRECTIONS):
            legal[:, column] = self.geometry.legal_turns() if extension == "rotate" else n > 1
        mask[: k * n] = legal.ravel()
        mask[self.stop_actions] = True
        return mask

    def encode(self, i: int, action: int) -> int:
        """The action number of object ``i``'s action ``action`` (0–3 the moves of
        ``MOVE_DIRECTIONS``, then the extensions in ``EnvConfig.extensions``' order)."""
        return i * self.per_object + action

    def plain_action(self, action) -> int:
        """``action`` as JSON-ready plain values (an action log's ``action``)."""
        return int(action)

    def describe_action(self, action: int) -> tuple[str | None, str | None]:
        """(object id, direction or extension name) of an object's action, ("stop", None)
        of a stop action, (None, None) of an action that names no object."""
        i, d = divmod(int(action), self.per_object)
        if action < 0 or i > self.n_objects:
            return None, None
        if i == self.n_objects:
            return "stop", None
        return self._scene.objects[i].id, (DIRECTION_NAMES + self.config.extensions)[d]

    @property
    def scene(self) -> Scene:
        """The current scene (objects where the episode has moved them)."""
        pos = self.geometry.layout.obj_pos
        objects = tuple(replace(o, position=tuple(float(v) for v in pos[i]))
                        for i, o in enumerate(self._scene.objects))
        return replace(self._scene, objects=objects)

    # -- internals --------------------------------------------------------------------
    def _rebuild(self, scene: Scene) -> None:
        """The geometry and graphs of ``scene`` (at reset, and after an object turns or is
        removed: objects otherwise only translate, which the geometry follows itself)."""
        self._scene = scene
        self.geometry = SceneGeometry.from_scene(scene, self.library.parts, self.config.free_space_sampling,
                                                 body=body_named(self.config.body))
        self._graphs = GraphBuilder(self.geometry.layout)

    def _collision_potential(self) -> float:
        rc = self.reward_config
        return rc.collision_weight * self.geometry.iou() if rc.collision else 0.0

    def _free_potential(self) -> float:
        rc = self.reward_config
        return rc.free_space_weight * self.geometry.free_space if rc.free_space else 0.0

    def _openings_potential(self) -> float:
        rc = self.reward_config
        if not rc.openings or not self._scene.openings:
            return 0.0
        states = opening_states(self.geometry.layout, self._scene.room, self._scene.openings)
        return sum((rc.door_blocked_weight if s.kind == "door" else rc.window_blocked_weight) * s.blocked
                   + rc.swing_blocked_weight * bool(s.swing_blocked) for s in states)

    def _info(self) -> dict[str, Any]:
        geo = self.geometry
        return {"scene_id": self._scene.id, "steps": self.steps, "collision": geo.collision,
                "n_obj": geo.n_obj, "n_wall": geo.n_wall, "iou": geo.iou(), "free_space": geo.free_space}


def final_rewards(envs: list[SceneOptEnv]) -> list[float]:
    """The final reward (§5.2) of each state, ``sum(env.final_reward_terms().values())``,
    with regressor A scoring each room type's states in one batch: what searches over many
    states call."""
    values = [sum(env.final_reward_terms(rationality=False).values()) for env in envs]
    by_room: dict[str, list[int]] = {}
    for k, env in enumerate(envs):
        if env.reward_config.rationality:
            by_room.setdefault(env.room, []).append(k)
    for room, ks in by_room.items():
        rationality = envs[ks[0]].rationality
        if isinstance(rationality, Rationality):  # the shipped regressors score a batch at once
            scores = rationality.regressor(room).score_layouts([envs[k].geometry.layout for k in ks])
        else:
            scores = [rationality(envs[k].geometry.layout, room) for k in ks]
        for k, p in zip(ks, scores):
            values[k] += envs[k].reward_config.rationality_weight * float(p)
    return values
