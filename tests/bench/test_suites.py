"""Suites: agents × tasks in one run directory."""

import json

import pytest

from haisor_bench.agents import load_agent
from haisor_bench.bench.suites import available_suites, is_suite, load_suite, run_suite
from haisor_bench.bench.tasks import available_tasks
from haisor_bench.errors import InputError
from tests.conftest import cli

TASK = """# a tiny task
generator = "perturbed:designer"
rooms = ["bedroom"]
scenes = 2
seed = 5

[env]
steps = 10
manip = "kinematic"
"""

SUITE = """# a tiny suite
[suite]
tasks = ["tiny"]
agents = ["random", "heuristic"]

[agents.heuristic]
choice = "deepest"
"""


def write_suite(folder, suite=SUITE):
    (folder / "tiny.toml").write_text(TASK)
    (folder / "suite.toml").write_text(suite)
    return folder / "suite.toml"


def rows_of(run_dir):
    return [json.loads(line) for line in (run_dir / "results.jsonl").read_text().splitlines()]


def timeless(rows):
    return sorted(json.dumps({k: v for k, v in row.items() if k != "wall_time_s"}, sort_keys=True) for row in rows)


def test_every_agent_sees_the_same_scenes_and_a_resume_adds_nothing(tmp_path):
    suite = load_suite(write_suite(tmp_path))
    assert suite.settings == {"heuristic": {"choice": "deepest"}}
    out = tmp_path / "run"
    run_suite(suite, out, show_progress=False, images=False)
    runs = {agent: rows_of(out / "tiny" / agent) for agent in suite.agents}
    scenes = {agent: sorted((r["scene_id"], r["seed"]) for r in rows if r["agent"] == agent) for agent, rows in runs.items()}
    assert len(scenes["random"]) == 2 and scenes["random"] == scenes["heuristic"]
    inputs = [sorted((r["scene_id"], r["collision"]) for r in rows if r["agent"] == "input") for rows in runs.values()]
    assert inputs[0] == inputs[1]
    report = (out / "report.md").read_text()
    assert "## tiny" in report and "random" in report and "heuristic" in report
    config = json.loads((out / "tiny" / "heuristic" / "config.json").read_text())
    assert config["task"]["agent"] == {"choice": "deepest"}
    # A run cut short: the last scene's rows of one agent are gone; --resume completes it.
    cut = out / "tiny" / "heuristic" / "results.jsonl"
    lines = cut.read_text().splitlines()
    cut.write_text("\n".join(lines[:2]) + "\n")
    run_suite(suite, out, resume=True, show_progress=False, images=False)
    assert timeless(rows_of(out / "tiny" / "heuristic")) == timeless(map(json.loads, lines))
    assert len(rows_of(out / "tiny" / "random")) == 4
    with pytest.raises(InputError, match="--resume continues it"):
        run_suite(suite, out, show_progress=False, images=False)
    with pytest.raises(InputError, match="another suite"):
        run_suite(suite.with_tasks(scenes=3), out, resume=True, show_progress=False, images=False)
    with pytest.raises(InputError, match="no suite run to resume"):
        run_suite(suite, tmp_path / "empty", resume=True, show_progress=False, images=False)


@pytest.mark.parametrize("body, message", [
    ("[suite]\ntasks = ['tiny']\nagents = ['random']\nscene = 3\n", "unknown key 'scene'"),
    ("[suite]\ntasks = ['tiny']\n", "needs tasks or sources, and agents"),
    ("[suite]\ntasks = ['tiny']\nagents = ['random']\n[agents.heuristic]\nchoice = 'deepest'\n", "not one of"),
    ("[suite]\ntasks = ['tiny']\nagents = ['random']\nrooms = 2\n", "rooms must be a list of room types"),
    ("[suite]\ntasks = ['tiny']\nagents = ['random']\nroom = ['bedroom']\n", "unknown key 'room'"),
    ("[suite]\nsources = ['designer']\nagents = ['random']\nranks = 'rooms'\n", "ranks must be agents or generators"),
    ("[suite]\ntasks = ['tiny']\nagents = ['random']\nbodies = 'child'\n", "bodies must be a list of body names"),
    ("[suite]\ntasks = ['tiny']\nagents = ['random']\nbodies = ['giant']\n", "bodies: unknown body 'giant'"),
])
def test_a_bad_suite_file_is_refused_with_what_is_wrong(tmp_path, body, message):
    path = write_suite(tmp_path, body)
    with pytest.raises(InputError, match=message):
        load_suite(path)


def test_the_shipped_suites_name_shipped_tasks_and_registered_agents():
    assert available_suites() == ["accessibility", "continuous", "generators", "houses", "table1", "table3"]
    assert not {"accessibility", "continuous", "generators", "houses", "table1", "table3"} & set(available_tasks())
    houses = load_suite("houses")
    assert [(t.name, t.generator, t.rooms, t.scenes) for t in houses.tasks] == [
        (g, g, ("bedroom", "livingroom"), 30) for g in ("designer-house", "atiss-house")]
    assert houses.agents == ("heuristic", "haisor", "haisor-openings")
    accessibility = load_suite("accessibility")
    assert [(t.name, t.env.body) for t in accessibility.tasks] == [
        (f"atiss-{room}-{body}", body) for room in ("bedroom", "livingroom")
        for body in ("adult", "wheelchair", "child")]
    assert all(t.scenes == 50 and t.env.manip == "physics" and t.seed == 0 for t in accessibility.tasks)
    generators = load_suite("generators")
    assert generators.ranks == "generators" and generators.agents == ("heuristic", "haisor")
    assert [t.name for t in generators.tasks] == [f"{g}-{r}" for g in ("designer", "atiss", "sync2gen")
                                                  for r in ("bedroom", "livingroom")]
    assert all(t.scenes == 50 and t.env.manip == "physics" and t.seed == 0 for t in generators.tasks)
    table1, table3 = load_suite("table1"), load_suite("table3")
    assert [t.name for t in table1.tasks] == ["atiss-bedroom", "atiss-livingroom", "sync2gen-bedroom",
                                              "sync2gen-livingroom"]
    assert all(t.scenes == 50 and t.env.manip == "physics" for t in table1.tasks)
    assert table1.agents == ("random", "heuristic", "sync2gen-opt", "sa", "haisor")
    assert len(table3.agents) == 9 and all(t.generator == "sync2gen" and t.scenes == 30 for t in table3.tasks)
    continuous = load_suite("continuous")
    assert [t.name for t in continuous.tasks] == [t.name for t in table1.tasks]
    assert all(t.scenes == 50 and t.env.manip == "physics" for t in continuous.tasks)
    assert continuous.agents == ("continuous",) and all(t.seed == 0 for t in continuous.tasks)
    for agent in {*table1.agents, *table3.agents, *accessibility.agents, *houses.agents, *continuous.agents}:
        load_agent(agent)


def test_the_run_command_runs_a_suite_and_refuses_an_agent_beside_it(tmp_path):
    path = write_suite(tmp_path)
    assert is_suite(path) and not is_suite(tmp_path / "tiny.toml")
    out = tmp_path / "run"
    result = cli("run", "--task", path, "--scenes", "1", "--out", out, "--no-images")
    assert result.returncode == 0, result.stderr
    assert len(rows_of(out / "tiny" / "random")) == 2 and "## tiny" in result.stdout
    refused = cli("run", "--task", path, "--agent", "random", "--out", tmp_path / "other")
    assert refused.returncode == 2 and "drop --agent" in refused.stderr
    again = cli("run", "--task", path, "--scenes", "1", "--out", out, "--resume", "--no-images")
    assert again.returncode == 0 and len(rows_of(out / "tiny" / "random")) == 2


def test_a_suite_interrupted_before_its_first_scene_resumes(tmp_path, monkeypatch):
    import haisor_bench.bench.runner as runner

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    suite = load_suite(write_suite(tmp_path))
    out = tmp_path / "run"
    with monkeypatch.context() as patch:
        patch.setattr(runner, "run_scene", interrupted)
        with pytest.raises(KeyboardInterrupt):
            run_suite(suite, out, show_progress=False, images=False)
    assert (out / "suite.json").exists()
    run_suite(suite, out, resume=True, show_progress=False, images=False)
    assert (out / "report.md").exists() and all((d / "report.md").exists() for _, _, d in suite.runs(out))


@pytest.mark.slow
def test_a_suite_killed_at_random_moments_resumes_to_the_uninterrupted_rows(tmp_path):
    import random
    import signal
    import subprocess
    import sys
    import time

    from tests.conftest import REPO

    path = write_suite(tmp_path)
    (tmp_path / "tiny.toml").write_text(TASK.replace("scenes = 2", "scenes = 6"))
    whole = tmp_path / "whole"
    run_suite(load_suite(path), whole, show_progress=False, images=False)
    out = tmp_path / "cut"
    command = [sys.executable, "-m", "haisor_bench", "run", "--task", str(path), "--out", str(out), "--no-images"]
    rng = random.Random(0)
    for attempt in range(5):
        resume = ["--resume"] if (out / "suite.json").exists() else []
        process = subprocess.Popen(command + resume, cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(6, 20))  # the interpreter's start is part of the window
        process.send_signal(signal.SIGKILL)
        process.wait()
    done = subprocess.run(command + ["--resume"] * (out / "suite.json").exists(), cwd=REPO, capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stderr
    for agent in ("random", "heuristic"):
        rows = rows_of(out / "tiny" / agent)
        assert len(rows) == len({(r["agent"], r["scene_index"]) for r in rows}) == 12  # no duplicates
        assert timeless(rows) == timeless(rows_of(whole / "tiny" / agent))
    other = subprocess.run(command[:-1] + ["--scenes", "3", "--resume"], cwd=REPO, capture_output=True, text=True)
    assert other.returncode == 2 and "another suite" in other.stderr
