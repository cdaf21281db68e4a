import math

import numpy as np
import pytest
import torch

from baselines.heuristic import HeuristicAgent
from baselines.random_agent import RandomAgent
from baselines.sa import SimulatedAnnealingAgent
from haisor_bench.agents import run_episode
from haisor_bench.env import SceneOptEnv
from haisor_bench.errors import InputError
from tests.conftest import RECT, make_scene


def episode(agent, scene, seed=0, steps=80):
    env = SceneOptEnv(scene=scene, steps=steps, manip="kinematic")
    return env, run_episode(env, agent, seed).actions


def test_heuristic_separates_collisions_and_leaves_walls():
    scene = make_scene(RECT, [("cabinet", None, (1.5, 1.5), 0.0, (1.0, 1.0, 1.0)),
                              ("cabinet", None, (1.8, 1.6), 0.0, (1.0, 1.0, 1.0)),
                              ("shelf", None, (3.9, 0.4), 0.0, (0.6, 1.0, 0.4))])
    env, actions = episode(HeuristicAgent(), scene)
    assert env.geometry.collision == 0
    assert actions[-1] in env.stop_actions and len(actions) < 80


def test_heuristic_keeps_drawer_fronts_clear():
    # A cabinet 0.2 m in front of a dresser's drawers: rule 3 moves them apart to 0.3 m.
    scene = make_scene(RECT, [("dresser", "dresser-01", (2.0, 0.4), 0.0, (0.8, 0.85, 0.506)),
                              ("cabinet", None, (2.0, 0.653 + 0.2 + 0.25), 0.0, (0.8, 1.0, 0.5))])
    env, _ = episode(HeuristicAgent(), scene)
    gap = env.geometry.layout.obj_pos[1, 2] - 0.25 - (env.geometry.layout.obj_pos[0, 2] + 0.253)
    assert gap >= 0.3 - 1e-9


def test_heuristic_stops_at_once_on_a_clean_room():
    scene = make_scene(RECT, [("cabinet", None, (1.0, 1.0), 0.0, (1.0, 1.0, 1.0))])
    env, actions = episode(HeuristicAgent(), scene)
    assert len(actions) == 1 and actions[0] in env.stop_actions


def test_random_agent_picks_legal_actions_and_repeats_with_its_seed():
    scene = make_scene(RECT, [("cabinet", None, (0.55, 0.55), 0.0, (1.0, 1.0, 1.0)),
                              ("cabinet", None, (2.5, 1.5), 0.0, (1.0, 1.0, 1.0))])
    env = SceneOptEnv(scene=scene, manip="kinematic")
    env.reset(seed=0)
    agent = RandomAgent()
    agent.reset(env, 3)
    for _ in range(30):
        a = agent.act(env)
        assert env.action_mask()[a]
    runs = [episode(RandomAgent(), scene, seed=4)[1] for _ in range(2)]
    assert runs[0] == runs[1]
    many = [a for seed in range(8) for a in episode(RandomAgent(), scene, seed=seed)[1]]
    assert len(set(many)) > 4


def test_the_deepest_choice_moves_the_smaller_object_of_the_deepest_overlap_whatever_the_seed():
    # The shelf overlaps the big cabinet by 0.12 m³, the small cabinet overlaps it by
    # 0.02 m³: the shelf (smaller than the big cabinet) moves first, away from it (−x).
    scene = make_scene(RECT, [("cabinet", None, (2.0, 1.5), 0.0, (1.0, 1.0, 1.0)),
                              ("shelf", None, (1.4, 1.5), 0.0, (0.6, 1.0, 0.6)),
                              ("cabinet", None, (2.6, 1.5), 0.0, (0.4, 0.5, 0.4))])
    runs = [episode(HeuristicAgent(choice="deepest"), scene, seed=seed)[1] for seed in range(4)]
    env = SceneOptEnv(scene=scene, manip="kinematic")
    env.reset(seed=0)
    assert runs[0][0] == env.encode(1, 1)
    assert all(run == runs[0] for run in runs)
    assert env.geometry.n_obj == 2
    final, _ = episode(HeuristicAgent(choice="deepest"), scene)
    assert final.geometry.collision == 0


def test_annealing_separates_a_collision_in_legal_moves_within_the_budget_and_repeats_with_its_seed():
    # Two overlapping cabinets in an empty room, no regressor: the energy is collision,
    # free space and manipulation, and the annealing's best state has no collision.
    scene = make_scene(RECT, [("cabinet", None, (1.5, 1.5), 0.0, (1.0, 1.0, 1.0)),
                              ("cabinet", None, (1.8, 1.6), 0.0, (1.0, 1.0, 1.0))])

    def run(seed, steps=30):
        env = SceneOptEnv(scene=scene, steps=steps, manip="kinematic", rationality=lambda layout, room: 0.0)
        actions = run_episode(env, SimulatedAnnealingAgent(iterations=600), seed).actions
        return env, actions

    env, actions = run(0)
    assert env.geometry.collision == 0
    moves = [a for a in actions if a not in env.stop_actions]
    assert 0 < len(moves) <= 30 and all(a < env.per_object * env.n_objects for a in moves)
    assert run(0)[1] == actions
    # A budget of 2 moves cannot separate them: the plan uses at most 2.
    tight, tight_actions = run(0, steps=2)
    assert len(tight_actions) <= 2 and tight.geometry.collision > 0


def test_annealing_plays_the_moves_to_the_best_state_it_met():
    from haisor_bench.env import final_rewards

    scene = make_scene(RECT, [("cabinet", None, (1.5, 1.5), 0.0, (1.0, 1.0, 1.0)),
                              ("shelf", None, (1.9, 1.5), 0.0, (0.6, 1.0, 0.6)),
                              ("cabinet", None, (3.2, 2.2), 0.0, (0.6, 1.0, 0.6))])
    env = SceneOptEnv(scene=scene, manip="kinematic", rationality=lambda layout, room: 0.0)
    env.reset(seed=1)
    agent = SimulatedAnnealingAgent(iterations=400)
    agent.reset(env, 5)
    start = final_rewards([env])[0]
    replay = env.clone()
    for action in agent.actions:
        assert replay.action_mask()[action] and replay.simulate(action)
    assert final_rewards([replay])[0] >= start


def test_a_move_and_its_inverse_cancel_in_the_plan():
    extend = SimulatedAnnealingAgent._extended
    # Object 0 +x, object 1 +z, object 0 −x: object 0's moves cancel, object 1's stays.
    assert extend(extend([], 0, 4), 4 + 2, 4) == [0, 6]
    assert extend([0, 6], 1, 4) == [6]
    assert extend([0, 6], 3, 4) == [0, 6, 3]  # −z of object 0 does not undo its +x


def test_annealing_accepts_a_worse_state_with_the_metropolis_probability_at_its_temperature():
    from baselines.sa import metropolis_accepts

    agent = SimulatedAnnealingAgent(t0=10.0, cooling=0.9, cooling_every=100)
    assert [agent.temperature(i) for i in (0, 99, 100, 250)] == pytest.approx([10.0, 10.0, 9.0, 8.1])
    rng = np.random.default_rng(0)
    draws = 20_000
    for temperature, worse in ((10.0, 5.0), (8.1, 5.0), (10.0, 20.0)):
        taken = np.mean([metropolis_accepts(-30.0, -30.0 + worse, temperature, rng) for _ in range(draws)])
        expected = math.exp(-worse / temperature)
        assert abs(taken - expected) < 4 * math.sqrt(expected * (1 - expected) / draws)
    # Not worse: always taken, and no draw spent on it.
    state = rng.bit_generator.state
    assert metropolis_accepts(-30.0, -31.0, 0.01, rng) and metropolis_accepts(-30.0, -30.0, 0.01, rng)
    assert rng.bit_generator.state == state


def test_annealing_settings_are_checked():
    with pytest.raises(InputError):
        SimulatedAnnealingAgent(cooling=1.5)


def test_sync2gen_opt_terms_on_hand_made_numbers():
    from baselines.sync2gen_opt import HUMAN_PASSAGE, _LayoutTerms
    from haisor_bench.assets import AssetLibrary
    from haisor_bench.geometry import Layout

    def energy(objects, weights):
        layout = Layout(make_scene(RECT, objects), AssetLibrary.bundled().parts)
        t = torch.tensor(layout.obj_pos[:, [0, 2]], requires_grad=True)
        return _LayoutTerms(layout, *weights)(t).item()

    # Overlapping 0.2 m × 1 m: the collision term is w_c × 0.2 m².
    overlap = [("cabinet", None, (1.0, 1.5), 0.0, (1.0, 1.0, 1.0)), ("cabinet", None, (1.8, 1.5), 0.0, (1.0, 1.0, 1.0))]
    assert energy(overlap, (100.0, 0.0, 0.0)) == pytest.approx(100 * 0.2)
    # 0.3 m apart, narrower than a passage: w_f × g (c − g).
    gap = [("cabinet", None, (1.0, 1.5), 0.0, (1.0, 1.0, 1.0)), ("cabinet", None, (2.3, 1.5), 0.0, (1.0, 1.0, 1.0))]
    assert energy(gap, (0.0, 0.0, 10.0)) == pytest.approx(10 * 0.3 * (HUMAN_PASSAGE - 0.3), rel=1e-4)
    # Two corners 0.1 m through the wall at x = 0: w_w × 2 × 0.1².
    wall = [("cabinet", None, (0.4, 1.5), 0.0, (1.0, 1.0, 1.0))]
    assert energy(wall, (0.0, 100.0, 0.0)) == pytest.approx(100 * 2 * 0.01, rel=1e-4)
    # A shelf above a low table: their heights do not meet, no collision.
    stacked = [("coffee_table", None, (1.0, 1.5), 0.0, (1.0, 0.4, 1.0)),
               ("shelf", None, (1.0, 1.5), 0.0, (1.0, 0.4, 1.0), 1.5)]
    assert energy(stacked, (100.0, 0.0, 0.0)) == 0.0


def test_sync2gen_opt_lowers_its_objective_and_removes_the_overlap_of_two_objects():
    from baselines.sync2gen_opt import Sync2GenOptAgent

    scene = make_scene(RECT, [("cabinet", None, (1.5, 1.5), 0.0, (1.0, 1.0, 1.0)),
                              ("cabinet", None, (1.8, 1.6), 0.0, (1.0, 1.0, 1.0))])
    env = SceneOptEnv(scene=scene, manip="kinematic", rationality=lambda layout, room: 0.0)
    env.reset(seed=0)
    assert env.geometry.collision > 0
    agent = Sync2GenOptAgent()
    target, before, after = agent.optimise(env)
    assert after < before
    gap = np.abs(target[0] - target[1])
    assert gap.max() >= 1.0 - 1e-3  # the two 1 m footprints no longer overlap
    run_episode(env, agent, 0)
    assert env.geometry.collision == 0


def test_sync2gen_opt_resolves_collisions_of_a_generated_room_with_legal_moves():
    from baselines.sync2gen_opt import Sync2GenOptAgent

    env = SceneOptEnv(gen="sync2gen", room="livingroom", manip="kinematic")
    env.reset(seed=3)
    before = env.geometry.collision
    agent = Sync2GenOptAgent()
    steps = run_episode(env, agent, 3).steps
    assert before > 0 and env.geometry.collision < before
    assert 0 < len(agent.actions) <= 80 and not any(step.illegal for step in steps)
    again = Sync2GenOptAgent()
    env.reset(seed=3)
    again.reset(env, 3)
    assert again.actions == agent.actions
