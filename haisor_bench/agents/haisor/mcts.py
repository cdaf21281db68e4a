"""Monte Carlo Tree Search over learned Q-values (paper §6.3).

Every iteration has the paper's four steps:

1. **Selection** from the root by UCT, :math:`\\bar R + C\\sqrt{\\ln N / n}` (Eq. 13), with
   :math:`\\bar R` the child's mean value normalised to [0, 1] over the values this search
   has seen, until a node that may still grow;
2. **Expansion** by the best action the Q-network values that the node has not tried (or a
   random one without a network);
3. **Simulation** of S steps from the new node, each the Q-network's best action (random
   moves without a network), ending early when it stops;
4. **Back-propagation** of the real reward of the state reached to the new node and its
   ancestors: its final reward (collision, free space, kinematic manipulation and
   regressor A: ``SceneOptEnv.final_reward_terms``) with the rest of the episode's
   return, the shaping rewards still to come and the first-clear bonus
   (``final_values``); as the agent may stop at any moment, a simulation is worth at
   least the state it starts from.

A node with n visits may have ``1 + ⌊n^w⌋`` children (progressive widening). At the default
w = 1 a node tries a new action at every visit, so a few dozen iterations over some 50–100
actions value the network's best moves one by one, the rollouts looking further; a smaller w
trades those for a deeper tree. Stopping is one of the actions: its child is the node's own state, valued
without a simulation. The agent takes the root's child of the highest mean value, so it
stops when stopping is worth more than every move it tried. Iterations run in waves whose
simulations step together, so the network evaluates a whole wave's states in one batch.

States recur: the Q-network's rollouts are deterministic, so the next step's search walks
much of this step's tree and rollouts again. A ``StateMemo`` kept for the episode holds
the Q-values and stop values of every state met, keyed by where the objects are.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from haisor_bench.agents.haisor.config import SearchConfig
from haisor_bench.env.scene_opt import final_rewards

QFunction = Callable[[list], np.ndarray]
"""``q(envs) -> (B, A)`` Q-values of environment states, −∞ for illegal actions."""


def state_key(env) -> bytes:
    """The state as the search sees it: every object's category, position and yaw (the
    observation, the action mask and the final reward depend on nothing else)."""
    layout = env.geometry.layout
    return np.round(np.concatenate([layout.obj_category, layout.obj_pos.ravel(), layout.obj_yaw]), 6).tobytes()


@dataclass
class StateMemo:
    """Q-values and stop values (``final_values`` without the first-clear bonus) of the
    states an episode's searches have evaluated; valid for one room, network and reward."""

    q: dict[bytes, np.ndarray] = field(default_factory=dict)
    stop: dict[bytes, float] = field(default_factory=dict)
    hits: int = 0
    misses: int = 0

    def lookup(self, table: dict, envs: list, compute: Callable[[list], list]) -> list:
        """``table``'s value of each state, computing the missing ones in one call."""
        keys = [state_key(env) for env in envs]
        missing = {}
        for env, key in zip(envs, keys):
            if key not in table and key not in missing:
                missing[key] = env
        self.misses += len(missing)
        self.hits += len(keys) - len(missing)
        if missing:
            table.update(zip(missing, compute(list(missing.values()))))
        return [table[key] for key in keys]


@dataclass(eq=False)
class Node:
    env: object  # a SceneOptEnv clone in this node's state
    parent: Node | None = None
    action: int | None = None  # the action from the parent
    stopped: bool = False  # the stop action's child: the parent's state, final
    children: dict[int, Node] = field(default_factory=dict)
    untried: list[int] | None = None  # best first; None until the node's actions are ranked
    visits: int = 0
    value_sum: float = 0.0
    pending: int = 0  # selections of the current wave not yet valued

    @property
    def mean(self) -> float:
        return self.value_sum / self.visits if self.visits else 0.0

    def can_grow(self, widening: float) -> bool:
        return not self.stopped and bool(self.untried) and \
            len(self.children) < 1 + math.floor((self.visits + self.pending) ** widening)


class MCTS:
    """The search of one agent step. ``q`` is None for pure MCTS (uniform expansion,
    random rollouts).

    Args:
        config: iterations, rollout length S, exploration constant C, widening w, wave size.
        q: the Q-function, or None.
        rng: the episode's random stream (ties, pure MCTS).
        memo: the episode's memo of evaluated states (a new one by default).
    """

    def __init__(self, config: SearchConfig, q: QFunction | None, rng: np.random.Generator,
                 memo: StateMemo | None = None):
        self.config, self.q, self.rng = config, q, rng
        self.memo = memo if memo is not None else StateMemo()

    def search(self, env) -> tuple[int, Node]:
        """The action to take from ``env``'s state, and the search tree."""
        root = Node(env.search_copy())
        self._root_collision = env.geometry.collision
        self._lo, self._hi = math.inf, -math.inf
        done = 0
        while done < self.config.iterations:
            wave = min(self.config.wave, self.config.iterations - done)
            leaves = [self._select_and_expand(root) for _ in range(wave)]
            for leaf, value in zip(leaves, self._values(leaves)):
                self._lo, self._hi = min(self._lo, value), max(self._hi, value)
                node = leaf
                while node is not None:
                    node.visits += 1
                    node.pending -= 1
                    node.value_sum += value
                    node = node.parent
            done += len(leaves)
        best = max((c for c in root.children.values() if c.visits), key=lambda c: (c.mean, c.visits))
        return best.action, root

    # -- the four steps -----------------------------------------------------------------
    def _select_and_expand(self, root: Node) -> Node:
        node = root
        node.pending += 1
        self._rank_if_new(node)
        while not node.can_grow(self.config.widening) and node.children:
            node = max(node.children.values(), key=lambda c: self._uct(c, node.visits + node.pending))
            node.pending += 1
            self._rank_if_new(node)
        if not node.can_grow(self.config.widening):
            return node  # a stop child (or a node with nothing to try): revalued as it is
        action = node.untried.pop(0)
        stop = action in node.env.stop_actions
        child_env = node.env if stop else node.env.clone()
        if not stop:
            child_env.simulate(action)
        child = Node(child_env, node, action, stopped=stop or child_env.steps >= child_env.config.steps, pending=1)
        node.children[action] = child  # its actions are ranked with the rest of the wave's (``_values``)
        return child

    def _rank_if_new(self, node: Node) -> None:
        """Rank a node's actions when a selection reaches it before its wave ranked them."""
        if node.untried is None and not node.stopped:
            node.untried = self._ranked([node.env])[0]

    def _uct(self, child: Node, parent_visits: int) -> float:
        """Eq. 13 on values normalised over the search; a wave's pending selections count
        as visits worth the lowest value (a virtual loss), so one wave spreads out."""
        visits = child.visits + child.pending
        if visits == 0:
            return math.inf
        span = self._hi - self._lo
        mean = ((child.mean - self._lo) / span if span > 0 else 0.5) if child.visits else 0.0
        mean *= child.visits / visits
        return mean + self.config.exploration * math.sqrt(math.log(max(parent_visits, 1)) / visits)

    def _values(self, leaves: list[Node]) -> list[float]:
        """Each leaf's value: the final reward after S steps of the rollout policy from it,
        all leaves stepping together, or the leaf's own final reward when that is higher
        (the agent may stop at any moment, so going on is worth at least stopping here)."""
        fresh = list({id(leaf): leaf for leaf in leaves if not leaf.stopped and leaf.untried is None}.values())
        for leaf, ranked in zip(fresh, self._ranked([leaf.env for leaf in fresh]) if fresh else []):
            leaf.untried = ranked
        envs = [leaf.env if leaf.stopped else leaf.env.clone() for leaf in leaves]
        here = final_values([leaf.env for leaf in leaves], self._root_collision, self.memo)
        active = [k for k, leaf in enumerate(leaves) if not leaf.stopped]
        for _ in range(self.config.rollout):
            active = [k for k in active if envs[k].steps < envs[k].config.steps]
            if not active:
                break
            actions = self._rollout_actions([envs[k] for k in active])
            still = []
            for k, action in zip(active, actions):
                if action in envs[k].stop_actions:
                    continue
                envs[k].simulate(action)
                still.append(k)
            active = still
        return [max(a, b) for a, b in zip(here, final_values(envs, self._root_collision, self.memo))]

    # -- policies -------------------------------------------------------------------------
    def _ranked(self, envs: list) -> list[list[int]]:
        """Every legal action of each state, best first: by Q, or shuffled without a
        network; of the four equal stop actions only the first."""
        if self.q is None:
            ranked = [self.rng.permutation(np.flatnonzero(env.action_mask())) for env in envs]
        else:
            ranked = []
            for values in self._q(envs):
                legal = np.flatnonzero(np.isfinite(values))
                ranked.append(legal[np.argsort(-values[legal], kind="stable")])
        return [[int(a) for a in actions if a not in env.stop_actions[1:]] for env, actions in zip(envs, ranked)]

    def _rollout_actions(self, envs: list) -> list[int]:
        if self.q is None:  # random legal moves (a random rollout does not choose to stop)
            out = []
            for env in envs:
                legal = np.flatnonzero(env.action_mask()[: env.per_object * env.n_objects])
                moves = legal[legal % env.per_object < 4]
                out.append(int(self.rng.choice(moves)) if len(moves) else env.stop_actions[0])
            return out
        return [int(np.argmax(values)) for values in self._q(envs)]

    def _q(self, envs: list) -> list[np.ndarray]:
        return self.memo.lookup(self.memo.q, envs, lambda missing: list(self.q(missing)))


def final_values(envs: list, root_collision: int = 0, memo: StateMemo | None = None) -> list[float]:
    """What the rest of the episode earns if it stops in each state, up to a constant of
    the search: the final reward (regressor A scoring all states in one batch), the
    shaping rewards still to come (telescoped to the potential Φ of the state), and the
    first-clear bonus where the collisions of the root (``root_collision``) are gone."""
    stops = memo.lookup(memo.stop, envs, stop_values) if memo is not None else stop_values(envs)
    values = []
    for env, value in zip(envs, stops):
        rc = env.reward_config
        bonus = rc.first_clear and not env.cleared and root_collision > 0 and env.geometry.collision == 0
        values.append(value + (rc.first_clear_bonus if bonus else 0.0))
    return values


def stop_values(envs: list) -> list[float]:
    """The final reward and the potential Φ of each state (``final_values`` but the bonus)."""
    return [value + env.potential() for env, value in zip(envs, final_rewards(envs))]
