"""Agent settings: typed from the constructor (or a config dataclass), given by
--agent-arg or a task's [agent] table, refused with the accepted keys when unknown."""

import json
import sys
import textwrap
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import pytest

from haisor_bench.agents import agent_settings, make_agent, parse_agent_args
from haisor_bench.errors import InputError
from tests.conftest import cli

# An agent with a required setting: moves its object `moves` times along +x, then stops.
PLUGIN = textwrap.dedent('''
    from pathlib import Path


    class Pusher:
        """Pushes one object along +x, then stops."""

        name = "pusher"

        def __init__(self, moves: int, target: int = 0, note: Path | None = None):
            self.moves, self.target = moves, target

        def reset(self, env, seed):
            self.left = self.moves

        def act(self, env):
            self.left -= 1
            return env.encode(self.target, 0) if self.left >= 0 else env.stop_actions[0]
''')


@dataclass(frozen=True)
class Search:
    iterations: int = 20
    exploration: float = 1.4


class Searcher:
    def __init__(self, checkpoint: Path | None = None, mode: Literal["greedy", "mcts"] = "mcts",
                 extensions: tuple[str, ...] = (), search: Search = Search()):
        self.checkpoint, self.mode, self.extensions, self.search = checkpoint, mode, extensions, search

    def reset(self, env, seed):
        pass

    def act(self, env):
        return env.stop_actions[0]


def test_settings_are_typed_from_the_signature_and_the_config_dataclass():
    assert list(agent_settings(Searcher)) == ["checkpoint", "mode", "extensions", "iterations", "exploration"]
    agent = make_agent(Searcher, parse_agent_args(["checkpoint=q.pt", "iterations=40", "extensions=rotate,remove"]))
    assert agent.checkpoint == Path("q.pt") and agent.search == Search(iterations=40)
    assert agent.extensions == ("rotate", "remove") and agent.mode == "mcts"
    toml_values = make_agent(Searcher, {"exploration": 2, "mode": "greedy", "extensions": ["rotate"]})
    assert toml_values.search.exploration == 2.0 and toml_values.mode == "greedy"
    assert toml_values.extensions == ("rotate",)
    assert make_agent(Searcher, parse_agent_args(["checkpoint=none"])).checkpoint is None
    with pytest.raises(InputError, match="setting 'iterations': expected an integer, not '40'"):
        make_agent(Searcher, {"iterations": "40"})  # TOML text is not a number
    with pytest.raises(InputError, match="unknown setting 'iteration' \\(accepted: checkpoint, mode, extensions, "
                                         "iterations, exploration\\)"):
        make_agent(Searcher, {"iteration": "3"})
    with pytest.raises(InputError, match="setting 'mode': 'best' is not one of greedy, mcts"):
        make_agent(Searcher, {"mode": "best"})
    with pytest.raises(InputError, match="setting 'iterations': expected an integer, not 'many'"):
        make_agent(Searcher, {"iterations": "many"})
    with pytest.raises(InputError, match="expected KEY=VALUE"):
        parse_agent_args(["iterations"])


@pytest.fixture()
def plugin(tmp_path, monkeypatch):
    """The Pusher agent as an importable module ``pusher_agent``."""
    (tmp_path / "pusher_agent.py").write_text(PLUGIN)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "pusher_agent", raising=False)


def test_a_required_setting_from_agent_arg_and_from_a_task_table(plugin, tmp_path):
    common = ["--agent", "pusher_agent:Pusher", "--room", "bedroom", "--scenes", "1", "--no-images",
              "--manip", "kinematic"]
    missing = cli("run", *common, "--gen", "designer", "--out", tmp_path / "none")
    assert missing.returncode == 2 and "needs the setting 'moves' (--agent-arg moves=VALUE)" in missing.stderr
    assert missing.stderr.count("\n") == 1
    by_arg = cli("run", *common, "--gen", "designer", "--agent-arg", "moves=3", "--out", tmp_path / "arg")
    assert by_arg.returncode == 0, by_arg.stderr
    task = tmp_path / "push.toml"
    task.write_text('generator = "designer"\n[agent]\nmoves = 3\n')
    by_task = cli("run", *common, "--task", task, "--out", tmp_path / "task")
    assert by_task.returncode == 0, by_task.stderr
    for out in ("arg", "task"):
        rows = [json.loads(line) for line in (tmp_path / out / "results.jsonl").read_text().splitlines()]
        pushed = next(r for r in rows if r["agent"] == "pusher")
        assert pushed["steps"] == 3 and pushed["stop_reason"] == "stop"
        assert json.loads((tmp_path / out / "config.json").read_text())["task"]["agent"] == {"moves": 3}
    overridden = cli("run", *common, "--task", task, "--agent-arg", "moves=1", "--out", tmp_path / "over")
    assert overridden.returncode == 0, overridden.stderr
    rows = [json.loads(line) for line in (tmp_path / "over" / "results.jsonl").read_text().splitlines()]
    assert next(r for r in rows if r["agent"] == "pusher")["steps"] == 1
    unknown = cli("run", *common, "--task", task, "--agent-arg", "movs=1", "--out", tmp_path / "bad")
    assert unknown.returncode == 2
    assert "unknown setting 'movs' (accepted: moves, target, note)" in unknown.stderr


def test_optimize_and_agents_take_settings(plugin, tmp_path):
    from haisor_bench.scene import save_scene
    from tests.conftest import RECT, make_scene

    path = tmp_path / "in.json"
    save_scene(make_scene(RECT, [("cabinet", None, (1.0, 1.5), 0.0, (1, 1, 1))]), path)
    done = cli("optimize", path, "--agent", "pusher_agent:Pusher", "--agent-arg", "moves=2",
               "--out", tmp_path / "out.json")
    assert done.returncode == 0, done.stderr
    assert "pusher made 2 moves" in done.stdout
    listing = cli("agents", "pusher_agent:Pusher")
    assert listing.returncode == 0
    assert "moves (int): required" in listing.stdout and "target (int): default 0" in listing.stdout


def test_the_baselines_take_no_settings():
    done = cli("run", "--agent", "random", "--gen", "designer", "--agent-arg", "x=1", "--scenes", "1")
    assert done.returncode == 2 and "unknown setting 'x' (accepted: none)" in done.stderr
