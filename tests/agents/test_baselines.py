from baselines.heuristic import HeuristicAgent
from baselines.random_agent import RandomAgent
from haisor_bench.agents import run_episode
from haisor_bench.env import SceneOptEnv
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
