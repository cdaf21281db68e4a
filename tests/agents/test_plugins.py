"""The three ways an agent is found: built-in registration, an installed package's entry
point, and package.module:ClassName. The installed package is the README's example agent."""

import os
import re
import subprocess
import sys
import textwrap

import pytest

from haisor_bench.agents import AGENTS, available_agents, load_agent, register_agent
from haisor_bench.errors import InputError
from tests.conftest import REPO, run_cli


def readme_agent() -> str:
    text = (REPO / "README.md").read_text()
    block = re.search(r"```python\n(import numpy as np\n\n\nclass GreedyAgent.*?)```", text, re.S)
    assert block, "the README's example agent"
    code = block.group(1)
    assert len(code.strip().splitlines()) <= 24
    return code


@pytest.fixture(scope="module")
def plugin_path(tmp_path_factory):
    """The README's example agent, built and installed (into a private folder) as a
    package that declares a haisor_bench.agents entry point."""
    src = tmp_path_factory.mktemp("plugin-src")
    (src / "greedy_plugin.py").write_text(readme_agent())
    (src / "pyproject.toml").write_text(textwrap.dedent("""
        [build-system]
        requires = ["setuptools"]
        build-backend = "setuptools.build_meta"

        [project]
        name = "greedy-plugin"
        version = "0.0.1"

        [tool.setuptools]
        py-modules = ["greedy_plugin"]

        [project.entry-points."haisor_bench.agents"]
        greedy = "greedy_plugin:GreedyAgent"
    """))
    target = tmp_path_factory.mktemp("plugin-site")
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-build-isolation",
                    "--target", str(target), str(src)], check=True, capture_output=True)
    return target


def _with_path(path):
    return {**os.environ, "PYTHONPATH": f"{path}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}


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


def test_module_colon_class(tmp_path):
    (tmp_path / "my_agents.py").write_text(readme_agent())
    out = tmp_path / "run"
    result = subprocess.run([sys.executable, "-m", "haisor_bench", "run", "--agent", "my_agents:GreedyAgent",
                             "--gen", "perturbed:designer", "--room", "livingroom", "--scenes", "1",
                             "--steps", "3", "--no-images", "--out", str(out)],
                            capture_output=True, text=True, env=_with_path(tmp_path), cwd=REPO)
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
    result = run_cli("run", "--agent", "randon", "--gen", "designer", "--scenes", "1")
    assert result.returncode == 2 and "did you mean 'random'" in result.stderr
    assert result.stderr.count("\n") == 1
