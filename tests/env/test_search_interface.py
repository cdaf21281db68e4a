"""The env's search interface (clone, simulate, replace, search_copy, rationality_score) and
the rule that agents use it rather than writing the env's attributes."""

import ast
from pathlib import Path

import numpy as np
import pytest

from haisor_bench.env import RewardConfig, SceneOptEnv
from haisor_bench.errors import InputError
from tests.conftest import RECT, make_scene

REPO = Path(__file__).resolve().parents[2]
SCENE = make_scene(RECT, [("cabinet", None, (1.0, 1.5), 0.0, (1.0, 1.0, 1.0)),
                          ("cabinet", None, (1.6, 1.5), 0.0, (1.0, 1.0, 1.0)),
                          ("chair", None, (3.0, 1.0), 0.0, (0.5, 0.9, 0.5))])


def env(manip="physics") -> SceneOptEnv:
    e = SceneOptEnv(scene=SCENE, manip=manip, rationality=lambda layout, room: 0.25)
    e.reset(seed=0)
    return e


def test_simulate_is_step_without_rewards():
    stepped, simulated = env(), env()
    for action in (simulated.encode(0, 0), simulated.encode(2, 3), simulated.encode(1, 1)):
        *_, info = stepped.step(action)
        assert simulated.simulate(action) == (not info["illegal"])
        assert simulated.steps == stepped.steps
        assert np.array_equal(simulated.geometry.layout.obj_pos, stepped.geometry.layout.obj_pos)
    padded = simulated.stop_actions[-1] + 1
    assert not simulated.simulate(padded) and simulated.steps == 4


def test_clone_and_replace_leave_the_original_as_it_is():
    e = env()
    twin = e.clone()
    twin.simulate(twin.encode(0, 0))
    assert e.steps == 0 and not np.array_equal(e.geometry.layout.obj_pos, twin.geometry.layout.obj_pos)
    scoring = e.replace(reward=RewardConfig(rationality=False), steps=5)
    assert scoring.reward_config.rationality is False and scoring.config.steps == 5
    assert e.reward_config.rationality is True and e.config.steps == 80
    search = e.search_copy()
    assert search.config.manip == "kinematic" and e.config.manip == "physics"
    assert env(manip="none").search_copy().config.manip == "none"
    with pytest.raises(InputError, match="keeps the action space"):
        e.replace(extensions=("rotate",))
    assert e.rationality_score() == 0.25


def test_settings_cannot_be_written():
    e = env()
    for name, value in (("steps", 3), ("config", e.config), ("reward_config", RewardConfig())):
        with pytest.raises(AttributeError):
            setattr(e, name, value)


ENV_METHODS = {"clone", "replace", "search_copy"}


def env_attribute_writes(source: str) -> list[str]:
    """Attribute writes on env objects in ``source``: names that are parameters called env,
    loop variables over envs, or results of an env's clone/replace/search_copy."""
    tree = ast.parse(source)
    envs = {"env"}
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Call) \
                and isinstance(node.value.func, ast.Attribute) and node.value.func.attr in ENV_METHODS:
            envs |= {t.id for t in node.targets if isinstance(t, ast.Name)}
        if isinstance(node, ast.For) and isinstance(node.target, ast.Name) and "env" in ast.unparse(node.iter):
            envs.add(node.target.id)
    found = []
    for node in ast.walk(tree):
        targets = node.targets if isinstance(node, ast.Assign) else \
            [node.target] if isinstance(node, (ast.AugAssign, ast.AnnAssign)) else []
        for target in targets:
            if isinstance(target, ast.Attribute):
                base = target.value
                while isinstance(base, (ast.Subscript, ast.Attribute)):
                    base = base.value
                if isinstance(base, ast.Name) and (base.id in envs or base.id.startswith("env")):
                    found.append(f"line {node.lineno}: {ast.unparse(target)}")
    return found


def test_the_scan_finds_a_back_door():
    bad = "def act(self, env):\n    twin = env.clone()\n    twin.steps += 1\n    env.config = None\n" \
          "    for e in envs:\n        e.reward_config = 1\n    envs[0].steps = 2\n"
    assert len(env_attribute_writes(bad)) == 4
    assert env_attribute_writes("def act(self, env):\n    self.q = env.room\n    node.visits += 1\n") == []


@pytest.mark.parametrize("folder", ["haisor_bench/agents", "baselines"])
def test_no_agent_writes_an_env_attribute(folder):
    files = sorted((REPO / folder).rglob("*.py"))
    assert files
    writes = {str(f.relative_to(REPO)): w for f in files if (w := env_attribute_writes(f.read_text()))}
    assert writes == {}
