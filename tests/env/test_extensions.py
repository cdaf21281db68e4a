"""The action-space extensions of §7.5: turning an object by +π/2 (reward −10) and removing
one (reward −25·S), in the environment and in the search."""

import math

import pytest

from haisor_bench.agents import load_agent, run_episode
from haisor_bench.env import EnvConfig, SceneOptEnv
from tests.conftest import RECT, make_scene


def env_of(scene, **kwargs):
    env = SceneOptEnv(scene=scene, config=EnvConfig(manip="kinematic", extensions=("rotate", "remove"), **kwargs),
                      rationality=lambda layout, room: 0.5)
    env.reset(seed=0)
    return env


def test_the_action_layout_grows_by_the_extensions():
    env = env_of(make_scene(RECT, [("cabinet", None, (1.0, 1.0), 0.0, (1.0, 1.0, 0.5)),
                                   ("shelf", None, (3.0, 1.5), 0.0, (0.8, 1.0, 0.4))]))
    assert env.per_object == 6 and env.action_space.n == 6 * 25
    assert env.stop_actions == list(range(12, 18))
    assert env.describe_action(env.encode(1, 4)) == ("shelf_1", "rotate")
    assert env.describe_action(env.encode(0, 5)) == ("cabinet_0", "remove")
    *_, info = env.step(env.encode(0, 4))
    assert env.scene.objects[0].yaw == pytest.approx(math.pi / 2) and info["reward_terms"]["extension"] == -10.0
    *_, info = env.step(env.encode(1, 5))
    assert env.n_objects == 1 and [o.id for o in env.scene.objects] == ["cabinet_0"]
    assert info["reward_terms"]["extension"] == pytest.approx(-25 * (0.8 + 1.0 + 0.4))
    assert env.stop_actions == list(range(6, 12))
    assert not env.action_mask()[env.encode(0, 5)]  # the last object stays


def test_a_turn_that_would_cross_a_wall_is_illegal():
    # A long shelf along the wall: turned about its centre it would stick through the wall.
    env = env_of(make_scene(RECT, [("shelf", None, (2.0, 0.25), 0.0, (2.0, 1.0, 0.4))]))
    assert not env.action_mask()[env.encode(0, 4)]
    assert env.action_mask()[env.encode(0, 0)]


def test_a_dresser_facing_a_wall_gets_turned():
    # Its drawers face the wall 0.25 m away: nobody stands in front of them (−5 each).
    # One turn (−10) faces them into the room, where every drawer opens; a second would
    # cost another −10 for nothing. Every search opens the drawers; the best of three takes
    # one turn.
    episodes = []
    for seed in range(3):
        scene = make_scene([(0, 0), (3, 0), (3, 3), (0, 3)],
                           [("dresser", "dresser-01", (1.5, 3 - 0.25 - 0.253), 0.0, (0.8, 0.85, 0.506))])
        env = env_of(scene, steps=6)
        assert env.final_reward_terms()["manipulation"] < 0
        agent = load_agent("haisor-pure-mcts")(iterations=48, rollout=3, extensions=("rotate", "remove"))
        episodes.append((run_episode(env, agent, seed=seed), env))
        assert env.final_reward_terms()["manipulation"] == 0.0  # 5·p − 5 with p = 1 for every drawer
    best, env = max(episodes, key=lambda pair: pair[0].total_return)
    assert [s.direction for s in best.steps].count("rotate") == 1
    assert env.scene.objects[0].yaw % math.pi == pytest.approx(math.pi / 2, abs=1e-9)


def test_of_two_identical_tables_in_one_place_one_is_removed():
    table = ("dining_table", "dining_table-01", (2.0, 1.5), 0.0, (1.6, 0.75, 0.9))
    env = env_of(make_scene(RECT, [table, table]), steps=4)
    agent = load_agent("haisor-pure-mcts")(iterations=24, rollout=2, extensions=("rotate", "remove"))
    episode = run_episode(env, agent, seed=0)
    assert env.n_objects == 1 and env.geometry.collision == 0
    assert any(s.direction == "remove" for s in episode.steps)
