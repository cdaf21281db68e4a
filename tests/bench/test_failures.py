"""A scene that fails fails alone: the agent's exception, a generator's or a physics
trial's becomes a row with status "failed"; the run goes on, the report counts the
failures and the command exits with 3."""

import json
import os
import sys
import textwrap

from haisor_bench.bench import RunSpec, Task, read_rows, run_benchmark
from haisor_bench.env import EnvConfig
from haisor_bench.generators import GENERATORS
from tests.conftest import REPO

FLAKY = textwrap.dedent('''
    class Flaky:
        """Stops at once, but raises on its second scene."""

        name = "flaky"
        episodes = 0

        def reset(self, env, seed):
            Flaky.episodes += 1
            self.scene = Flaky.episodes

        def act(self, env):
            if self.scene == 2:
                raise RuntimeError("lost track of the room")
            return env.stop_actions[0]
''')

TASK = Task(name="t", generator="designer", rooms=("bedroom",), scenes=3, env=EnvConfig(steps=5, manip="kinematic"))


def test_an_agent_that_raises_on_its_second_scene(tmp_path):
    (tmp_path / "flaky_agent.py").write_text(FLAKY)
    env = {**os.environ, "PYTHONPATH": f"{tmp_path}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    import subprocess

    out = tmp_path / "run"
    done = subprocess.run([sys.executable, "-m", "haisor_bench", "run", "--agent", "flaky_agent:Flaky", "--gen",
                           "designer", "--room", "bedroom", "--scenes", "3", "--steps", "5", "--manip", "kinematic",
                           "--no-images", "--out", str(out)], capture_output=True, text=True, env=env, cwd=REPO)
    assert done.returncode == 3, done.stderr
    assert "1 scene runs failed" in done.stderr
    rows = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]
    mine = sorted((r for r in rows if r["agent"] == "flaky"), key=lambda r: r["scene_index"])
    assert [r["status"] for r in mine] == ["ok", "failed", "ok"]
    failed = mine[1]
    assert failed["stage"] == "episode" and failed["error"] == "RuntimeError: lost track of the room"
    assert failed["collision"] is None and mine[0]["collision"] is not None
    assert all(r["status"] == "ok" for r in rows if r["agent"] == "input")
    assert "lost track of the room" in (out / "errors" / f"{failed['scene_id']}.flaky.txt").read_text()
    report = (out / "report.md").read_text()
    assert "Failed scenes" in report and "| flaky | 1 of 3 |" in report and "| input | 0 of 3 |" in report


class _BrokenSource:
    name = "broken"

    def __init__(self, base):
        self.base = base

    def scene(self, room_type, seed, index):
        if index == 1:
            raise ValueError("no floor plan")
        return self.base.scene(room_type, seed, index)


def test_a_generator_and_a_physics_trial_that_raise(tmp_path, monkeypatch, library):
    from haisor_bench.generators import make_source

    GENERATORS.add("test-broken", lambda argument, lib: _BrokenSource(make_source("designer", lib)))
    try:
        out = run_benchmark(RunSpec(Task(name="b", generator="test-broken", rooms=("bedroom",), scenes=2,
                                         env=EnvConfig(steps=3, manip="kinematic")), "random", tmp_path / "gen",
                                    images=False), show_progress=False)
    finally:
        GENERATORS._entries.pop("test-broken")
    rows = read_rows(out)
    assert {(r["agent"], r["scene_index"], r["status"]) for r in rows} == {
        ("input", 0, "ok"), ("random", 0, "ok"), ("input", 1, "failed"), ("random", 1, "failed")}
    assert {r.get("stage") for r in rows if r["status"] == "failed"} == {"generator"}

    import haisor_bench.sim as sim

    def crash(*args, **kwargs):
        raise RuntimeError("PhysX lost the scene")

    monkeypatch.setattr(sim, "physics_trials", crash)
    physics = Task(name="p", generator="designer", rooms=("bedroom",), scenes=1, env=EnvConfig(steps=2))
    rows = read_rows(run_benchmark(RunSpec(physics, "random", tmp_path / "phys", images=False), show_progress=False))
    # The input's evaluation fails; so does the episode, whose final reward runs the trial.
    assert [(r["agent"], r["status"], r["stage"]) for r in rows] == [("input", "failed", "evaluation"),
                                                                      ("random", "failed", "episode")]
    assert all(r["error"] == "RuntimeError: PhysX lost the scene" for r in rows)
