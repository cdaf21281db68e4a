"""A suite over a Ray cluster of separate node processes on the loopback address, one of
which is killed mid-run: the suite completes with every row once, equal to a local run's,
and the run's log names the scenes that ran again."""

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

from haisor_bench.bench.suites import load_suite, run_suite
from tests.conftest import REPO

TASK = """# physics on ten rooms, long enough to lose a node in the middle
generator = "perturbed:designer"
rooms = ["bedroom", "livingroom"]
scenes = 5
seed = 3

[env]
steps = 20
manip = "physics"
"""

SUITE = """[suite]
tasks = ["cluster"]
agents = ["heuristic", "random"]
"""


def _rows(run_dir: Path) -> list[str]:
    rows = [json.loads(line) for line in (run_dir / "results.jsonl").read_text().splitlines()]
    return sorted(json.dumps({k: v for k, v in r.items() if k != "wall_time_s"}, sort_keys=True) for r in rows)


@pytest.mark.slow
def test_a_suite_survives_losing_a_ray_node(tmp_path):
    pytest.importorskip("ray")
    (tmp_path / "cluster.toml").write_text(TASK)
    (tmp_path / "suite.toml").write_text(SUITE)
    local = tmp_path / "local"
    run_suite(load_suite(tmp_path / "suite.toml"), local, show_progress=False, images=False)

    from benchmarks.ray_cluster import kill, loopback_cluster

    out = tmp_path / "cluster"
    with loopback_cluster(2) as (address, nodes, env):
        command = [sys.executable, "-m", "haisor_bench", "run", "--task", str(tmp_path / "suite.toml"),
                   "--backend", "ray", "--address", address, "--workers", "2", "--no-images", "--out", str(out)]
        run = subprocess.Popen(command, cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        first = out / "cluster" / "heuristic" / "results.jsonl"
        deadline = time.monotonic() + 600
        while not (first.exists() and first.read_text().count("\n") >= 4) and time.monotonic() < deadline:
            time.sleep(0.5)
        kill(nodes[0])  # a worker node, mid-run
        _, err = run.communicate(timeout=1800)
        assert run.returncode == 0, err
    log = "".join((d / "run.log").read_text() for d in (out / "cluster").iterdir() if (d / "run.log").exists())
    print(log)
    assert "was running on a Ray worker that was lost" in log
    for agent in ("heuristic", "random"):
        rows = _rows(out / "cluster" / agent)
        assert len(rows) == 20 and len(set(rows)) == 20  # every scene's two rows once
        assert rows == _rows(local / "cluster" / agent)
