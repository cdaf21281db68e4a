"""The HAISOR agents: variants as class attributes, a missing checkpoint named with the
command that trains it, and episodes of the search with and without a network."""

import numpy as np
import pytest
import torch

from haisor_bench.agents import load_agent, run_episode
from haisor_bench.agents.haisor.agent import VARIANTS, HaisorAgent
from haisor_bench.agents.haisor.config import QNetConfig
from haisor_bench.agents.haisor.qnet import HaisorQNet, save_qnet
from haisor_bench.env import SceneOptEnv
from haisor_bench.errors import InputError
from tests.conftest import RECT, make_scene, cli

SCENE = make_scene(RECT, [("cabinet", None, (1.5, 1.0), 0.0, (1.0, 1.0, 1.0)),
                          ("cabinet", None, (2.4, 1.0), 0.0, (1.0, 1.0, 1.0))])  # 0.1 m overlap


def env():
    return SceneOptEnv(scene=SCENE, manip="kinematic", steps=12, rationality=lambda layout, room: 0.5)


def test_every_variant_is_named_and_differs_by_attributes_only():
    names = {cls.name for cls in VARIANTS}
    assert names == {"haisor", "haisor-no-il", "haisor-no-mcts", "haisor-pure-mcts", "haisor-no-gcn",
                     "haisor-no-free-space", "haisor-no-manipulation", "haisor-no-collision", "haisor-no-rationality",
                     "haisor-openings"}
    for cls in VARIANTS:
        assert load_agent(cls.name) is cls and cls.__init__ is HaisorAgent.__init__
    assert load_agent("haisor-no-free-space").reward.free_space is False
    assert load_agent("haisor-openings").reward.openings and not load_agent("haisor").reward.openings
    assert load_agent("haisor-no-mcts").search_config.search is False
    assert not load_agent("haisor-pure-mcts")().needs_network


def test_pure_mcts_separates_the_cabinets():
    e = env()
    episode = run_episode(e, load_agent("haisor-pure-mcts")(iterations=20, rollout=3), seed=0)
    assert episode.initial["collision"] == 1 and e.geometry.collision == 0


def test_a_network_from_a_checkpoint_acts_greedily_and_searches(tmp_path):
    torch.manual_seed(0)
    path = tmp_path / "haisor-bedroom.pt"
    save_qnet(path, HaisorQNet(QNetConfig(hidden=16, part_hidden=8)), "bedroom", "haisor")
    greedy = load_agent("haisor-no-mcts")(checkpoint=path)
    episode = run_episode(env(), greedy, seed=0)
    assert 1 <= len(episode.steps) <= 12 and episode.illegal == 0
    searching = load_agent("haisor")(checkpoint=tmp_path, iterations=6, rollout=2)
    e = env()
    episode = run_episode(e, searching, seed=1)
    assert episode.illegal == 0 and e.geometry.collision == 0
    assert np.isfinite(episode.total_return)


def test_a_missing_checkpoint_names_the_command_that_trains_it(tmp_path):
    done = cli("run", "--agent", "haisor", "--agent-arg", f"checkpoint={tmp_path}", "--gen", "designer",
                   "--room", "livingroom", "--scenes", "1", "--no-images", "--out", tmp_path / "run")
    assert done.returncode == 2 and done.stderr.count("\n") == 1
    assert "train it with: python -m haisor_bench train haisor --room livingroom" in done.stderr
    assert not (tmp_path / "run" / "results.jsonl").exists()


def test_a_run_records_the_hash_of_the_network_it_searched_with(tmp_path):
    import json

    from haisor_bench.manifest import file_sha256

    torch.manual_seed(0)
    path = tmp_path / "haisor-livingroom.pt"
    save_qnet(path, HaisorQNet(QNetConfig(hidden=16, part_hidden=8)), "livingroom", "haisor")
    done = cli("run", "--agent", "haisor", "--agent-arg", f"checkpoint={tmp_path}", "--agent-arg", "iterations=2",
                   "--agent-arg", "rollout=1", "--gen", "designer", "--room", "livingroom", "--scenes", "1",
                   "--steps", "2", "--manip", "kinematic", "--no-images", "--out", tmp_path / "run")
    assert done.returncode == 0, done.stderr
    recorded = json.loads((tmp_path / "run" / "config.json").read_text())["checkpoints"]
    assert recorded["haisor-livingroom.pt"] == file_sha256(path)
    assert {"rationality-livingroom-A.pt", "rationality-livingroom-B.pt"} <= set(recorded)


def test_search_settings_out_of_range_are_refused_with_their_ranges():
    for bad in ({"iterations": 0}, {"rollout": -1}, {"widening": 1.5}, {"widening": -0.1}):
        with pytest.raises(InputError, match="widening in \\[0, 1\\]"):
            HaisorAgent(**bad)
    assert HaisorAgent(widening=0.5).search.widening == 0.5 and HaisorAgent().search.widening == 1.0


def test_a_network_for_another_action_space_says_so():
    from haisor_bench.env import EnvConfig

    env = SceneOptEnv(scene=SCENE, config=EnvConfig(max_objects=30), manip="kinematic", steps=12,
                      rationality=lambda layout, room: 0.5)
    env.reset(seed=0)
    with pytest.raises(InputError, match="up to 24 objects, the task on 30"):
        HaisorAgent().reset(env, 0)


@pytest.mark.parametrize("room, actions", [("bedroom", [19, 19, 19, 19, 19, 19, 19, 14]),
                                           ("livingroom", [30, 13, 13, 13, 13, 13, 39, 45])])
def test_the_shipped_networks_take_their_actions(room, actions):
    """The shipped Q-networks, acting greedily on the first ATISS room of seed 0, take the
    actions recorded for them (a change of the network's code or of its inputs shows here)."""
    from haisor_bench.generators import make_source

    env = SceneOptEnv(scene=make_source("atiss").scene(room, 0, 0), manip="none", steps=8)
    agent = load_agent("haisor-no-mcts")()
    agent.setup((room,))
    assert [s.action for s in run_episode(env, agent, seed=3).steps] == actions
