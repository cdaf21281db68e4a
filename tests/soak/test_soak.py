"""Soak: 200 designer bedrooms through ``run --workers 2`` with the kinematic proxy while one
scene in 20 has a fault (``plan.py``, injected by ``faults.py``): the run finishes, every fault
fails its own scene with its reason, and every other row equals a fault-free run's."""

import json
from dataclasses import replace

import pytest

from haisor_bench.generators import make_source
from haisor_bench.scene import save_scene
from tests.conftest import run_cli
from tests.soak.plan import fault_of

SCENES = 200
SAME_RUN_ASIDE = ("wall_time_s", "agent", "generator", "task")  # names and times, not results


def rows_by_index(out):
    rows = {}
    for line in (out / "results.jsonl").read_text().splitlines():
        row = json.loads(line)
        rows.setdefault(row["scene_index"], {})["input" if row["agent"] == "input" else "agent"] = row
    return rows


def comparable(row):
    return {k: v for k, v in row.items() if k not in SAME_RUN_ASIDE}


@pytest.mark.slow
def test_a_long_parallel_run_with_faults_fails_only_the_faulty_scenes(tmp_path, library):
    source = make_source("designer", library)
    clean, faulty = tmp_path / "clean", tmp_path / "faulty"
    clean.mkdir(), faulty.mkdir()
    for i in range(SCENES):
        scene = replace(source.scene("bedroom", 0, i), id=f"soak-{i:03d}")
        for folder in (clean, faulty):
            save_scene(scene, folder / f"bedroom-{i:03d}.json")
        if fault_of(i) == "file":
            path = faulty / f"bedroom-{i:03d}.json"
            path.write_text(path.read_text()[:-30])  # cut short, as by a full disk
    common = ("run", "--room", "bedroom", "--scenes", SCENES, "--manip", "kinematic", "--workers", "2", "--no-images")
    done = run_cli(*common, "--agent", "heuristic", "--gen", f"file:{clean}", "--out", tmp_path / "run-clean")
    assert done.returncode == 0, done.stderr
    # A fresh interpreter: the fault module patches what it imports.
    done = run_cli(*common, "--agent", "tests.soak.faults:FaultyHeuristic", "--gen", f"file:{faulty}",
                   "--out", tmp_path / "run-faulty")
    assert done.returncode == 3, done.stderr  # finished, with failed scenes
    reference, rows = rows_by_index(tmp_path / "run-clean"), rows_by_index(tmp_path / "run-faulty")
    assert sorted(rows) == sorted(reference) == list(range(SCENES))
    assert all(set(r) == {"input", "agent"} for r in rows.values())
    faults = {i: fault_of(i) for i in range(SCENES) if fault_of(i)}
    assert sorted(faults.values()) == ["agent"] * 4 + ["file"] * 3 + ["nan"] * 3
    for i in range(SCENES):
        got, want = rows[i], reference[i]
        failed = {k for k, row in got.items() if row["status"] == "failed"}
        if faults.get(i) == "agent":
            assert failed == {"agent"} and got["agent"]["stage"] == "episode"
            assert "injected agent fault" in got["agent"]["error"]
        elif faults.get(i) == "nan":
            assert failed == {"agent"} and got["agent"]["stage"] == "evaluation"
            assert "movable_manipulation is nan" in got["agent"]["error"]
        elif faults.get(i) == "file":  # no scene to score: both rows fail, naming the file
            assert failed == {"input", "agent"} and got["input"]["stage"] == "generator"
            assert f"bedroom-{i:03d}.json" in got["input"]["error"]
        else:
            assert failed == set()
        for kind in ("input", "agent"):
            if kind not in failed:
                assert comparable(got[kind]) == comparable(want[kind]), (i, kind)
    assert len(list((tmp_path / "run-faulty" / "errors").iterdir())) == 4 + 3 + 2 * 3
