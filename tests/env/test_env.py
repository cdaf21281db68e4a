from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import haisor_bench  # noqa: F401 - registers the environment
from benchmarks import shapely_reference as ref
from haisor_bench.env import EnvConfig, RewardConfig, SceneOptEnv
from haisor_bench.errors import InputError
from haisor_bench.scene import Opening
from tests.conftest import RECT, make_scene

TWO_BOXES = make_scene(RECT, [("cabinet", None, (1.0, 1.5), 0.0, (1.0, 1.0, 1.0)),
                              ("cabinet", None, (1.9, 1.5), 0.0, (1.0, 1.0, 1.0))])


def env_of(scene, **config):
    reward = config.pop("reward", RewardConfig(gamma=1.0))
    env = SceneOptEnv(scene=scene, config=EnvConfig(free_space_sampling="center", manip="kinematic", **config),
                      reward=reward)
    env.reset(seed=0)
    return env


def test_gym_make_passes_the_env_checker_and_seeded_resets_repeat():
    env = gym.make("haisor_bench/SceneOpt-v0", room="bedroom", gen="perturbed:designer", manip="kinematic")
    check_env(env.unwrapped)
    a, _ = env.reset(seed=11)
    b, _ = env.reset(seed=11)
    assert np.array_equal(a["objects"].nodes, b["objects"].nodes)
    c, _ = env.reset(seed=12)
    assert c["objects"].nodes.shape != a["objects"].nodes.shape or not np.array_equal(c["objects"].nodes, a["objects"].nodes)
    env.close()


def test_action_layout_and_mask():
    scene = make_scene(RECT, [("cabinet", None, (0.55, 1.5), 0.0, (1.0, 1.0, 1.0)),
                              ("cabinet", None, (2.5, 1.5), 0.0, (1.0, 1.0, 1.0))])
    env = env_of(scene)
    assert env.action_space.n == 4 * (24 + 1)
    assert env.stop_actions == [8, 9, 10, 11]
    mask = env.action_mask()
    assert mask[env.encode(0, 1)] == False  # noqa: E712 - −x would cross the wall at x = 0
    assert mask[[0, 2, 3, 4, 5, 6, 7]].all() and mask[8:12].all() and not mask[12:].any()


def test_reward_terms_by_hand():
    """Boxes overlapping by 0.1 m: IoU = 0.1 / 1.9 for each part, collision score
    −80 × 0.1/1.9. Moving the second box +x clears it: +80 × 0.1/1.9, +20 first clear."""
    env = env_of(TWO_BOXES)
    fs0 = ref.free_space(TWO_BOXES, env.library, "center")[1]
    _, reward, terminated, truncated, info = env.step(env.encode(1, 0))
    terms = info["reward_terms"]
    assert terms["collision"] == pytest.approx(80 * 0.1 / 1.9)
    assert terms["first_clear"] == 20.0
    moved = env.scene
    fs1 = ref.free_space(moved, env.library, "center")[1]
    assert terms["free_space"] == pytest.approx(15 * fs1 - 15 * fs0, abs=15 * 0.02)
    assert reward == pytest.approx(sum(terms.values()))
    assert not (terminated or truncated) and info["collision"] == 0
    # Back into collision and out again: no second bonus.
    env.step(env.encode(1, 1))
    _, _, _, _, info = env.step(env.encode(1, 0))
    assert info["reward_terms"]["first_clear"] == 0.0
    # Stop: the final terms, with no movable parts; the shipped regressor A scores the room.
    _, reward, terminated, _, info = env.step(env.stop_actions[2])
    terms = info["reward_terms"]
    assert terminated
    assert terms["final_collision"] == 0.0 and terms["manipulation"] == 0.0
    assert terms["rationality"] == pytest.approx(100 * env.rationality(env.geometry.layout, env.room), abs=1e-4)
    assert 0.0 < terms["rationality"] < 100.0
    assert terms["final_free_space"] == pytest.approx(15 * fs1, abs=15 * 0.02)


def test_the_opening_score_is_off_by_default_and_shaped_like_the_collision_score():
    """A cabinet 0.6 m deep against wall 0, across a door that swings in: blocked door −20 and
    blocked swing −10. Eight moves along +x take it past the door's far side."""
    door = Opening("door_0", "door", 0, 1.0, 0.8, 2.1, swing="in", hinge="start")
    scene = replace(make_scene(RECT, [("cabinet", None, (1.4, 0.3), 0.0, (0.6, 0.9, 0.6))]), openings=(door,))
    plain = env_of(scene)
    _, _, _, _, info = plain.step(plain.encode(0, 0))
    assert "openings" not in info["reward_terms"] and plain.potential() == pytest.approx(
        plain._collision_potential() + plain._free_potential())
    env = env_of(scene, reward=RewardConfig(gamma=1.0, openings=True))
    assert env.potential() - env._collision_potential() - env._free_potential() == pytest.approx(-30.0)
    gained = 0.0
    for _ in range(8):  # x 1.1–1.7 → 1.9–2.5, clear of the door's 1.0–1.8, its box and its swing
        _, _, _, _, info = env.step(env.encode(0, 0))
        gained += info["reward_terms"]["openings"]
    assert gained == pytest.approx(30.0)
    _, _, terminated, _, info = env.step(env.stop_actions[0])
    assert terminated and info["reward_terms"]["final_openings"] == 0.0


def test_manipulation_and_rationality_final_terms():
    # A dresser facing a wall 0.25 m away: nobody stands at its 4 drawers (−5 each).
    scene = make_scene(RECT, [("dresser", "dresser-01", (2.0, 3 - 0.25 - 0.253), 0.0, (0.8, 0.85, 0.506))])
    env = SceneOptEnv(scene=scene, manip="kinematic", rationality=lambda layout, room: 0.25)
    env.reset(seed=0)
    _, _, _, _, info = env.step(env.stop_actions[0])
    assert info["reward_terms"]["manipulation"] == pytest.approx(-20.0)
    assert info["reward_terms"]["rationality"] == pytest.approx(25.0)
    off = SceneOptEnv(scene=scene, manip="kinematic", reward=RewardConfig(manipulation=False, rationality=False),
                      rationality=lambda layout, room: 0.25)
    off.reset(seed=0)
    _, _, _, _, info = off.step(off.stop_actions[0])
    assert info["reward_terms"]["manipulation"] == 0.0 and info["reward_terms"]["rationality"] == 0.0


def test_truncation_illegal_actions_and_switches():
    env = env_of(TWO_BOXES, steps=3)
    _, reward, terminated, truncated, info = env.step(99)  # beyond the objects: a no-op
    assert info["illegal"] and not (terminated or truncated)
    assert info["reward_terms"]["collision"] == pytest.approx(0.0)
    env.step(env.encode(0, 2))
    _, _, terminated, truncated, info = env.step(env.encode(0, 3))
    assert truncated and not terminated and "final_collision" in info["reward_terms"]
    quiet = env_of(TWO_BOXES, reward=RewardConfig(collision=False, free_space=False, first_clear=False))
    _, reward, *_ = quiet.step(quiet.encode(1, 0))
    assert reward == 0.0


def test_clone_is_independent_and_equal():
    env = env_of(TWO_BOXES)
    twin = env.clone()
    a = twin.step(twin.encode(1, 0))
    assert env.geometry.layout.obj_pos[1, 0] == pytest.approx(1.9)
    b = env.step(env.encode(1, 0))
    assert a[1] == pytest.approx(b[1]) and a[4]["collision"] == b[4]["collision"]


def test_same_seed_same_episode():
    runs = []
    for _ in range(2):
        env = gym.make("haisor_bench/SceneOpt-v0", room="livingroom", gen="perturbed:designer",
                       manip="kinematic").unwrapped
        env.reset(seed=5)
        rng = np.random.default_rng(0)
        rewards = []
        for _ in range(10):
            rewards.append(env.step(int(rng.choice(np.flatnonzero(env.action_mask()))))[1])
        runs.append(rewards)
    assert runs[0] == runs[1]


def test_the_constructor_takes_the_command_line_words():
    env = SceneOptEnv(gen="perturbed:designer", room="livingroom", seed=3, steps=5, manip="kinematic",
                      free_space_sampling="center")
    assert (env.config.steps, env.config.manip, env.config.free_space_sampling) == (5, "kinematic", "center")
    _, info = env.reset(seed=1)
    assert info["scene_id"].startswith("designer-livingroom-3-") and env.room == "livingroom"
    assert SceneOptEnv().source.name == "atiss"  # the one default generator
    made = gym.make("haisor_bench/SceneOpt-v0", gen="designer", steps=7).unwrapped
    assert isinstance(made, SceneOptEnv) and made.config.steps == 7 and made.config.manip == EnvConfig().manip


def test_observation_and_action_descriptions():
    env = env_of(TWO_BOXES)
    first, _ = env.reset(seed=0)
    again = env.observation()
    assert np.array_equal(first["objects"].nodes, again["objects"].nodes)
    assert np.array_equal(first["parts"].edge_links, again["parts"].edge_links)
    obs, *_ = env.step(env.encode(1, 2))
    assert np.array_equal(obs["objects"].nodes, env.observation()["objects"].nodes)
    assert env.describe_action(env.encode(1, 3)) == ("cabinet_1", "-z")
    assert env.describe_action(env.stop_actions[1]) == ("stop", None)
    assert env.describe_action(env.stop_actions[-1] + 1) == (None, None)
    _, _, terminated, _, info = env.step(env.stop_actions[-1] + 1)  # a padded object's: an illegal no-op
    assert info["illegal"] and not terminated
    for outside in (10_000, -1, 2.5, "3"):
        with pytest.raises(InputError, match=r"not in the action space Discrete\(100\)"):
            env.step(outside)
    steps = env.steps
    with pytest.raises(InputError):
        env.simulate(10_000)
    assert env.steps == steps


def test_too_many_objects_is_bad_input():
    crowd = make_scene([(0, 0), (10, 0), (10, 10), (0, 10)],
                       [("stool", None, (0.5 + k % 5 * 2, 0.5 + k // 5 * 2), 0.0, (0.4, 0.4, 0.4)) for k in range(25)])
    with pytest.raises(InputError, match="25 objects, the action space has room for 24"):
        SceneOptEnv(scene=crowd).reset(seed=0)
