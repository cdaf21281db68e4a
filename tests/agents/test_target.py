"""Planned agents and the way from a target layout to legal moves."""

import numpy as np
import pytest

from haisor_bench.agents import moves_toward
from haisor_bench.env import SceneOptEnv
from tests.conftest import RECT, make_scene


def env_of(objects, steps=80):
    env = SceneOptEnv(scene=make_scene(RECT, objects), steps=steps, manip="none", rationality=lambda layout, room: 0.0)
    env.reset(seed=0)
    return env


def play(env, moves):
    twin = env.clone()
    for action in moves:
        assert twin.action_mask()[action] and twin.simulate(action)
    return twin.geometry.layout.obj_pos[:, [0, 2]]


def test_the_moves_reach_the_targets_and_leave_the_scene_alone():
    env = env_of([("cabinet", None, (1.0, 1.0), 0.0, (0.6, 1.0, 0.6)), ("shelf", None, (3.0, 2.0), 0.0, (0.6, 1.0, 0.4))])
    before = env.geometry.layout.obj_pos.copy()
    targets = np.array([[1.52, 1.31], [2.6, 2.0]])
    moves = moves_toward(env, targets)
    assert np.array_equal(env.geometry.layout.obj_pos, before)
    assert len(moves) == 5 + 3 + 4
    assert np.abs(play(env, moves) - targets).max() <= 0.05 + 1e-9


def test_the_budget_goes_to_the_objects_farthest_from_their_targets():
    env = env_of([("cabinet", None, (1.0, 1.0), 0.0, (0.6, 1.0, 0.6)), ("shelf", None, (3.0, 2.0), 0.0, (0.6, 1.0, 0.4))])
    moves = moves_toward(env, np.array([[1.0, 1.2], [3.0, 1.0]]), budget=4)
    assert len(moves) == 4 and {m // env.per_object for m in moves} == {1}


def test_a_target_through_a_wall_is_approached_with_legal_moves_only():
    env = env_of([("cabinet", None, (3.0, 1.5), 0.0, (0.6, 1.0, 0.6))])
    moves = moves_toward(env, np.array([[5.0, 1.5]]))
    end = play(env, moves)
    assert end[0, 0] == pytest.approx(3.7) and len(moves) == 7  # its side reaches the wall at x = 4
