"""The continuous task: its space, its clipping at walls, and rewards equal to the discrete task's."""

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import haisor_bench  # noqa: F401 - registers the environments
from haisor_bench.env import EnvConfig, RewardConfig, SceneOptContinuousEnv, SceneOptEnv
from haisor_bench.errors import InputError
from tests.conftest import RECT, make_scene

CONFIG = EnvConfig(free_space_sampling="center", manip="kinematic")
TWO_BOXES = make_scene(RECT, [("cabinet", None, (1.0, 1.5), 0.0, (1.0, 1.0, 1.0)),
                              ("cabinet", None, (1.9, 1.5), 0.0, (1.0, 1.0, 1.0))])


def pair(scene):
    """The discrete and the continuous task on ``scene``, reset alike, rationality fixed."""
    envs = [cls(scene=scene, config=CONFIG, reward=RewardConfig(gamma=1.0), rationality=lambda layout, room: 0.5)
            for cls in (SceneOptEnv, SceneOptContinuousEnv)]
    for env in envs:
        env.reset(seed=0)
    return envs


def act(i, dx=0.0, dz=0.0, turn=0.0, max_shift=0.5, max_turn=math.pi / 4):
    return {"object": i, "shift": np.array([dx / max_shift, dz / max_shift], np.float32),
            "turn": np.array([turn / max_turn], np.float32)}


def test_gym_make_passes_the_env_checker():
    env = gym.make("haisor_bench/SceneOptContinuous-v0", room="bedroom", gen="perturbed:designer", manip="kinematic")
    check_env(env.unwrapped)
    env.close()


def test_a_move_both_tasks_can_make_has_the_same_reward_and_state():
    discrete, continuous = pair(TWO_BOXES)
    bonuses = []
    for direction, (dx, dz) in ((0, (0.1, 0.0)), (2, (0.0, 0.1)), (1, (-0.1, 0.0))):
        *_, info_d = out_d = discrete.step(discrete.encode(1, direction))
        *_, info_c = out_c = continuous.step(act(1, dx, dz))
        assert out_c[1] == pytest.approx(out_d[1], abs=1e-5)
        assert info_c["reward_terms"] == pytest.approx(info_d["reward_terms"], abs=1e-5)
        assert np.allclose(continuous.geometry.layout.obj_pos, discrete.geometry.layout.obj_pos, atol=1e-6)
        assert info_c["collision"] == info_d["collision"] and info_c["kept"] == (1.0, 1.0)
        bonuses.append(info_c["reward_terms"]["first_clear"])
    assert bonuses == [20, 0, 0]  # the boxes part at the first move and meet again at the last
    assert discrete.geometry.collision > 0
    # Stopping: the final terms of the same state.
    _, reward_d, done_d, _, end_d = discrete.step(discrete.stop_actions[0])
    _, reward_c, done_c, _, end_c = continuous.step(continuous.stop_action)
    assert done_d and done_c and reward_c == pytest.approx(reward_d, abs=1e-5)
    assert end_c["reward_terms"] == pytest.approx(end_d["reward_terms"], abs=1e-5)


def test_a_shift_into_a_wall_stops_at_the_wall():
    # A 1 m box 0.2 m from the +x wall (x = 4) asked to move 0.5 m: it keeps 0.2 m of it.
    scene = make_scene(RECT, [("cabinet", None, (3.3, 1.5), 0.0, (1.0, 1.0, 1.0))])
    _, env = pair(scene)
    *_, info = env.step(act(0, 0.5, 0.1))
    x, _, z = env.geometry.layout.obj_pos[0]
    assert info["kept"][0] == pytest.approx(0.4, abs=1e-3) and not info["illegal"]
    assert x == pytest.approx(3.5, abs=5e-4) and z == pytest.approx(1.54, abs=5e-4)
    assert not env.geometry.wall_colliding().any()
    # Along the wall it moves freely; into it, not at all.
    assert env.step(act(0, 0.0, 0.3))[-1]["kept"][0] == 1.0
    env.step(act(0, 0.2))
    assert env.geometry.layout.obj_pos[0, 0] == pytest.approx(3.5, abs=5e-4)


def test_a_turn_into_a_wall_stops_at_the_wall_and_a_free_one_turns_fully():
    # A 2 m × 0.4 m sofa along the −z wall (z = 0): turning it sweeps its ends into the wall.
    scene = make_scene(RECT, [("sofa", None, (2.0, 0.25), 0.0, (2.0, 0.5, 0.4))])
    _, env = pair(scene)
    *_, info = env.step(act(0, turn=math.pi / 4))
    assert 0 < info["kept"][1] < 1 and not env.geometry.wall_colliding().any()
    turned = env.scene.objects[0].yaw
    assert 0 < turned < math.pi / 4
    # In the middle of the room the same turn is made in full.
    _, free = pair(make_scene(RECT, [("sofa", None, (2.0, 1.5), 0.0, (2.0, 0.5, 0.4))]))
    *_, info = free.step(act(0, turn=-math.pi / 6))
    assert info["kept"] == (1.0, 1.0) and free.scene.objects[0].yaw == pytest.approx(-math.pi / 6, abs=1e-6)


def test_padding_is_a_no_op_and_actions_outside_the_space_are_bad_input():
    _, env = pair(TWO_BOXES)
    before = env.geometry.layout.obj_pos.copy()
    *_, info = env.step(act(5, 0.1))
    assert info["illegal"] and np.array_equal(env.geometry.layout.obj_pos, before)
    for bad in ({"object": 0, "shift": [2.0, 0.0], "turn": [0.0]}, {"object": 0, "shift": [0.0, 0.0]},
                {"object": 1.5, "shift": [0.0, 0.0], "turn": [0.0]}, {"object": 99, "shift": [0, 0], "turn": [0]}, 3):
        with pytest.raises(InputError, match="not in the action space"):
            env.step(bad)
    with pytest.raises(InputError, match="extensions"):
        SceneOptContinuousEnv(scene=TWO_BOXES, config=EnvConfig(extensions=("rotate",)))
