"""A long run's workers keep their memory: sampled over a 500-scene run, each worker's
resident memory grows by at most 10% after its first 50 scenes."""

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.conftest import REPO


def _descendants(pid: int) -> list[int]:
    """Every process below ``pid`` (pool workers are the fork server's children)."""
    found = []
    try:
        for task in Path(f"/proc/{pid}/task").iterdir():
            for child in map(int, (task / "children").read_text().split()):
                found += [child] + _descendants(child)
    except OSError:
        pass  # it ended
    return found


def _rss_mb(pid: int) -> float | None:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    except OSError:
        return None
    return None


@pytest.mark.slow
def test_workers_memory_stays_bounded_over_500_scenes(tmp_path):
    out = tmp_path / "run"
    command = [sys.executable, "-m", "haisor_bench", "run", "--agent", "heuristic", "--gen", "designer",
               "--scenes", "250", "--manip", "physics", "--no-images", "--workers", "2", "--out", str(out)]
    process = subprocess.Popen(command, cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    samples: dict[int, list[tuple[int, float]]] = {}  # worker pid: (scenes done, MB)
    results = out / "results.jsonl"
    while process.poll() is None:
        done = results.read_text().count("\n") // 2 if results.exists() else 0
        for pid in _descendants(process.pid):
            rss = _rss_mb(pid)
            if rss is not None and rss > 200:  # the fork server and the workers, not helpers
                samples.setdefault(pid, []).append((done, rss))
        time.sleep(1.0)
    assert process.returncode == 0, process.stderr.read()
    rows = [json.loads(line) for line in results.read_text().splitlines()]
    assert len(rows) == 1000 and all(r["status"] == "ok" for r in rows)
    workers = {pid: s for pid, s in samples.items() if s[-1][0] - s[0][0] > 200}
    assert len(workers) >= 2, samples.keys()
    for pid, series in workers.items():
        after = [mb for done, mb in series if done >= 50]
        print(f"process {pid}: {series[0][1]:.0f} MB at start, {after[0]:.0f} MB after 50 scenes, "
              f"at most {max(after):.0f} MB after ({max(after) / after[0] - 1:+.1%})")
        assert max(after) <= 1.10 * after[0], (pid, after[0], max(after))
