"""The three ways an agent is found: built-in registration, an installed package's entry
point, and package.module:ClassName. The installed package is the README's example agent."""

import json
import os
import re
import subprocess
import sys
import textwrap

import pytest

from haisor_bench.agents import AGENTS, available_agents, load_agent, register_agent
from haisor_bench.errors import InputError
from tests.conftest import REPO, cli


def readme_agent() -> str:
    text = (REPO / "README.md").read_text()
    block = re.search(r"```python\n(import numpy as np\n\n\nclass GreedyAgent.*?)```", text, re.S)
    assert block, "the README's example agent"
    code = block.group(1)
    assert len(code.strip().splitlines()) <= 24
    return code


def install_plugin(tmp_path_factory, name: str, module: str, entry_points: dict[str, str]):
    """The README's example agent as module ``module`` of a package ``name`` declaring
    ``entry_points`` in the haisor_bench.agents group, installed into a private folder."""
    src = tmp_path_factory.mktemp(f"{name}-src")
    (src / f"{module}.py").write_text(readme_agent())
    declared = "\n".join(f'{key} = "{value}"' for key, value in entry_points.items())
    (src / "pyproject.toml").write_text(textwrap.dedent("""
        [build-system]
        requires = ["setuptools"]
        build-backend = "setuptools.build_meta"

        [project]
        name = "{name}"
        version = "0.0.1"

        [tool.setuptools]
        py-modules = ["{module}"]

        [project.entry-points."haisor_bench.agents"]
    """).format(name=name, module=module) + declared + "\n")
    target = tmp_path_factory.mktemp(f"{name}-site")
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-build-isolation",
                    "--target", str(target), str(src)], check=True, capture_output=True)
    return target


@pytest.fixture(scope="module")
def plugin_path(tmp_path_factory):
    """The README's example agent installed as a package with a haisor_bench.agents entry point."""
    return install_plugin(tmp_path_factory, "greedy-plugin", "greedy_plugin", {"greedy": "greedy_plugin:GreedyAgent"})


def _with_path(*paths):
    return {**os.environ, "PYTHONPATH": os.pathsep.join([*map(str, paths), os.environ.get("PYTHONPATH", "")])}


def test_plugin_names_that_collide_are_refused(plugin_path, tmp_path_factory, tmp_path):
    shadow = install_plugin(tmp_path_factory, "shadow-plugin", "shadow_plugin",
                            {"random": "shadow_plugin:GreedyAgent", "greedy": "shadow_plugin:GreedyAgent"})
    env = _with_path(plugin_path, shadow)
    listing = subprocess.run([sys.executable, "-m", "haisor_bench", "agents"], capture_output=True, text=True,
                             env=env, cwd=REPO)
    assert listing.returncode == 2 and "heuristic" in listing.stdout
    lines = listing.stderr.strip().splitlines()
    assert len(lines) == 2
    assert "shadow_plugin:GreedyAgent of shadow-plugin takes the built-in name 'random'" in lines[1]
    assert "'greedy' is taken by several plug-ins" in lines[0] and "greedy-plugin" in lines[0]
    for name in ("random", "greedy"):
        result = subprocess.run([sys.executable, "-m", "haisor_bench", "run", "--agent", name, "--gen", "designer",
                                 "--scenes", "1", "--manip", "kinematic", "--no-images", "--out", str(tmp_path / name)],
                                capture_output=True, text=True, env=env, cwd=REPO)
        assert result.returncode == 2 and result.stderr.count("\n") == 1 and "rename" in result.stderr
        assert not (tmp_path / name).exists()


BROKEN = {"syntax": ("def broken(:\n", "SyntaxError"),
          "constructor": ("class Agent:\n    def __init__(self):\n        raise RuntimeError('no weights here')\n"
                          "    def reset(self, env, seed):\n        pass\n    def act(self, env):\n        return 0\n",
                          "its constructor failed: RuntimeError: no weights here")}


@pytest.mark.parametrize("kind", sorted(BROKEN))
def test_a_broken_plugin_is_bad_input(kind, tmp_path, monkeypatch):
    code, message = BROKEN[kind]
    (tmp_path / f"broken_{kind}.py").write_text(code)
    monkeypatch.syspath_prepend(tmp_path)
    command = ["run", "--agent", f"broken_{kind}:Agent", "--gen", "designer", "--scenes", "1", "--manip", "kinematic",
               "--no-images", "--out", str(tmp_path / "run")]
    result = cli(*command)
    assert result.returncode == 2 and result.stderr.count("\n") == 1 and message in result.stderr, result.stderr
    debug = cli("--debug", *command)
    assert debug.returncode == 2 and "Traceback" in debug.stderr and debug.stderr.rstrip().endswith(
        result.stderr.rstrip())


def test_installed_plugin_is_listed_and_runs(plugin_path, tmp_path):
    env = _with_path(plugin_path)
    listing = subprocess.run([sys.executable, "-m", "haisor_bench", "agents"], capture_output=True,
                             text=True, env=env, cwd=REPO)
    assert "greedy" in listing.stdout and "One-step look-ahead" in listing.stdout
    out = tmp_path / "run"
    result = subprocess.run([sys.executable, "-m", "haisor_bench", "run", "--agent", "greedy",
                             "--gen", "perturbed:designer", "--room", "bedroom", "--scenes", "1",
                             "--steps", "5", "--no-images", "--out", str(out)],
                            capture_output=True, text=True, env=env, cwd=REPO)
    assert result.returncode == 0, result.stderr
    assert "greedy" in (out / "report.md").read_text()


def test_module_colon_class(tmp_path, monkeypatch):
    (tmp_path / "my_agents.py").write_text(readme_agent())
    monkeypatch.syspath_prepend(tmp_path)
    result = cli("run", "--agent", "my_agents:GreedyAgent", "--gen", "perturbed:designer", "--room", "livingroom",
                 "--scenes", "1", "--steps", "3", "--no-images", "--out", tmp_path / "run")
    assert result.returncode == 0, result.stderr


def test_builtin_registration_and_errors():
    @register_agent("test-stopper", "stops at once")
    class Stopper:
        def reset(self, env, seed):
            pass

        def act(self, env):
            return env.stop_actions[0]

    try:
        assert load_agent("test-stopper") is Stopper
        assert available_agents()["test-stopper"] == "stops at once"
        with pytest.raises(InputError, match="did you mean 'heuristic'"):
            load_agent("heuristc")
        with pytest.raises(InputError, match="cannot load agent"):
            load_agent("no_such_module:Agent")
        with pytest.raises(TypeError):
            register_agent("broken")(type("Broken", (), {"reset": lambda self, env, seed: None}))
    finally:
        AGENTS._entries.pop("test-stopper", None)


def test_baselines_are_entry_point_plugins():
    from importlib.metadata import entry_points

    names = {ep.name: ep.value for ep in entry_points(group="haisor_bench.agents")}
    assert names["random"] == "baselines.random_agent:RandomAgent"
    assert names["heuristic"] == "baselines.heuristic:HeuristicAgent"
    assert "random" not in AGENTS and "heuristic" not in AGENTS


def test_bad_agent_on_the_command_line():
    result = cli("run", "--agent", "randon", "--gen", "designer", "--scenes", "1")
    assert result.returncode == 2 and "did you mean 'random'" in result.stderr
    assert result.stderr.count("\n") == 1


def test_an_action_outside_the_space_fails_the_scene(tmp_path, monkeypatch):
    (tmp_path / "wild_agent.py").write_text("class Agent:\n    def reset(self, env, seed):\n        pass\n"
                                            "    def act(self, env):\n        return 10**6\n")
    monkeypatch.syspath_prepend(tmp_path)
    out = tmp_path / "run"
    result = cli("run", "--agent", "wild_agent:Agent", "--gen", "designer", "--room", "bedroom", "--scenes", "1",
                 "--manip", "kinematic", "--no-images", "--out", out)
    assert result.returncode == 3, result.stderr
    rows = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]
    failed = [r for r in rows if r["agent"] == "wild_agent:Agent"]
    assert len(failed) == 1 and failed[0]["status"] == "failed" and failed[0]["stage"] == "episode"
    assert failed[0]["error"] == "haisor_bench.errors.InputError: action 1000000 is not in the action space " \
                                 "Discrete(100)"
