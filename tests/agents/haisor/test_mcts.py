"""MCTS on a tiny scene whose best first move is known: two cabinets overlapping by 0.1 m
along x; moving either apart clears the collision. A Q-function that prefers a useless
move is overruled by the simulated final rewards."""

import math

import numpy as np

from haisor_bench.agents.haisor.config import SearchConfig
from haisor_bench.agents.haisor.mcts import MCTS
from haisor_bench.env import SceneOptEnv
from tests.conftest import RECT, make_scene

SCENE = make_scene(RECT, [("cabinet", None, (1.5, 1.0), 0.0, (1.0, 1.0, 1.0)),
                          ("cabinet", None, (2.4, 1.0), 0.0, (1.0, 1.0, 1.0))])
SEPARATING = {0 * 4 + 1, 1 * 4 + 0}  # cabinet 0 along −x, cabinet 1 along +x


def env():
    e = SceneOptEnv(scene=SCENE, manip="kinematic", free_space_sampling="center", rationality=lambda layout, room: 0.5)
    e.reset(seed=0)
    return e


def misleading_q(envs):
    """Prefers moving cabinet 0 along +z (no use), then the separating moves, then the rest."""
    out = []
    for e in envs:
        q = np.where(e.action_mask(), 0.0, -np.inf)
        q[e.stop_actions] = np.where(np.isfinite(q[e.stop_actions]), 1.0, -np.inf)
        if np.isfinite(q[2]):
            q[2] = 10.0
        for a in SEPARATING:
            if np.isfinite(q[a]):
                q[a] = 5.0
        out.append(q)
    return np.array(out)


def test_the_search_finds_the_separating_move_the_q_function_ranks_second():
    start = env()
    assert start.geometry.collision == 1
    action, root = MCTS(SearchConfig(iterations=30, rollout=2), misleading_q, np.random.default_rng(0)).search(start)
    assert action in SEPARATING
    assert root.visits == 30 and sum(c.visits for c in root.children.values()) == 30
    assert start.geometry.collision == 1  # the search never touches the real environment


def test_pure_mcts_without_a_network_finds_it_too():
    action, _ = MCTS(SearchConfig(iterations=60, rollout=2, use_q=False), None, np.random.default_rng(3)).search(env())
    assert action in SEPARATING


def test_an_episodes_memo_changes_no_decision_and_saves_evaluations():
    """Searching step after step with one ``StateMemo`` takes the actions that searching
    with none takes, evaluating fewer states."""
    from haisor_bench.agents.haisor.mcts import StateMemo

    config = SearchConfig(iterations=12, rollout=3)
    counted = {"states": 0}

    def q(envs):
        counted["states"] += len(envs)
        return misleading_q(envs)

    def actions(memo_per_episode: bool) -> list[int]:
        e, memo, out = env(), StateMemo(), []
        for _ in range(4):
            search = MCTS(config, q, np.random.default_rng(len(out)), memo=memo if memo_per_episode else None)
            action, _ = search.search(e)
            out.append(action)
            e.step(action)
        return out

    without = actions(False)
    fresh = counted["states"]
    counted["states"] = 0
    assert actions(True) == without
    assert counted["states"] < fresh


def _depth(node) -> int:
    return 1 + max((_depth(c) for c in node.children.values()), default=0) if node.children else 0


def test_widening_sets_how_many_children_a_node_may_grow():
    """At the default w = 1 every iteration tries a new action of the root (a one-move-deep
    search); at 0.5 a node of n visits has at most 1 + ⌊√n⌋ children and the tree goes deeper."""
    wide = MCTS(SearchConfig(iterations=6, rollout=2), misleading_q, np.random.default_rng(0))
    _, root = wide.search(env())
    assert len(root.children) == 6 and _depth(root) == 1  # of the root's 9 legal actions
    assert {2} | SEPARATING <= set(root.children)  # the Q-function's best three come first

    narrow = MCTS(SearchConfig(iterations=12, rollout=2, widening=0.5), misleading_q, np.random.default_rng(0))
    _, root = narrow.search(env())
    assert len(root.children) <= 1 + math.isqrt(12) and _depth(root) >= 2

    def children_and_visits(node):
        yield len(node.children), node.visits
        for child in node.children.values():
            yield from children_and_visits(child)

    assert all(k <= 1 + math.isqrt(n) for k, n in children_and_visits(root))
