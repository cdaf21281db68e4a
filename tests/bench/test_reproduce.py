"""``reproduce``: the whole protocol on designer rooms and on a 3D-FRONT-format corpus, at the
tiny budget; every stage recorded, skipped when done, and the reports naming their data."""

import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pytest

from haisor_bench.manifest import read_manifest
from haisor_bench.scene import load_scene
from haisor_bench.training.data import dataset_of, read_split_file
from tests.conftest import REPO, cli, make_front_corpus


def _reproduce(data, out, *extra):
    return cli("reproduce", "--data", data, "--budget", "tiny", "--out", out, "--workers", "1", *extra)


@pytest.fixture(scope="module")
def designer_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce") / "designer"
    done = _reproduce("designer", out, "--ablations")
    assert done.returncode == 0, done.stderr[-3000:]
    return out


@pytest.fixture(scope="module")
def front_run(tmp_path_factory, front_corpus):
    out = tmp_path_factory.mktemp("reproduce") / "front"
    done = _reproduce(f"3dfront:{front_corpus}", out)
    assert done.returncode == 0, done.stderr[-3000:]
    return out


def _steps(out):
    return json.loads((out / "reproduce.json").read_text())["steps"]


@pytest.fixture(scope="module")
def shipped_run(tmp_path_factory):
    """A run of the shipped checkpoints, which were trained on designer rooms."""
    out = tmp_path_factory.mktemp("shipped") / "heuristic"
    done = cli("run", "--agent", "heuristic", "--gen", "atiss", "--room", "bedroom", "--scenes", "2", "--steps", "8",
               "--manip", "kinematic", "--no-images", "--out", out)
    assert done.returncode == 0, done.stderr[-3000:]
    return out


@pytest.mark.slow
def test_designer_rooms_end_to_end_with_the_ablations(designer_run):
    reports = {name: (designer_run / "reports" / name / "report.md").read_text() for name in ("table1", "table3")}
    assert all("Models trained on designer rooms." in text for text in reports.values())
    assert reports["table1"].count("| Original (input) |") == 2  # one table per generator
    assert "| haisor-no-rationality |" in reports["table3"] and "| haisor-pure-mcts |" in reports["table3"]
    steps = _steps(designer_run)
    rooms = ("bedroom", "livingroom")
    variants = ["", " --variant no-il", " --variant no-gcn", " --variant no-free-space", " --variant no-manipulation",
                " --variant no-collision", " --variant no-rationality"]
    assert [name for name in steps if name.startswith("train")] == [
        f"train rationality --room {room} --half {half}" for room in rooms for half in "AB"] + [
        f"train {kind} --room {room}" for room in rooms for kind in ("atiss", "sync2gen")] + [
        f"train haisor --room {room}{variant}" for room in rooms for variant in variants]
    assert [name for name in steps if not name.startswith("train")] == [
        "split", "suite table1", "suite table3", "report table1", "report table3"]
    manifest = read_manifest(designer_run / "checkpoints")
    assert len(manifest) == 22 and all(dataset_of(e) == {"source": "designer"} for e in manifest.values())
    assert manifest["haisor-no-il-bedroom.pt"]["config"]["training"]["imitation_steps"] == 0
    # Every stage is done: started again, each is skipped and the reports are as they were.
    again = _reproduce("designer", designer_run, "--ablations")
    assert again.returncode == 0, again.stderr
    assert again.stderr.count("done, skipped") == len(steps)
    assert (designer_run / "reports" / "table1" / "report.md").read_text() == reports["table1"]


def test_a_3dfront_corpus_end_to_end(front_run, front_corpus):
    report = (front_run / "reports" / "table1" / "report.md").read_text()
    assert f"Models trained on 3dfront:{front_corpus}: 40 bedrooms, 40 living rooms, split by file" in report
    for own in (front_run / "table1" / "report.md", front_run / "table1" / "atiss-bedroom" / "sa" / "report.md"):
        assert f"Models trained on 3dfront:{front_corpus}: 40 bedrooms" in own.read_text()  # the suite's, a run's
    split = read_split_file(front_run / "split.csv")
    assert len(split) == 80 and set(split.values()) == {"train", "val", "test"}
    manifest = read_manifest(front_run / "checkpoints")
    datasets = {json.dumps(dataset_of(e), sort_keys=True) for e in manifest.values()}
    assert len(manifest) == 10 and len(datasets) == 1 and "3dfront" in datasets.pop()
    haisor = manifest["haisor-bedroom.pt"]["data"]
    assert haisor["sources"][-1] == f"perturbed:3dfront:{front_corpus}"
    # Table 1's rooms are generated on the floor plans of the test split, with their doors.
    floors = {}
    for path in front_corpus.glob("*.json"):
        scene = load_scene(path)
        floors[scene.id] = (scene.room_type, scene.room.floor, scene.openings)
    test_floors = [floors[i] for i, name in split.items() if name == "test"]
    for cell in ("atiss-bedroom", "sync2gen-livingroom"):
        run = front_run / "table1" / cell / "haisor"
        config = json.loads((run / "config.json").read_text())
        room = cell.split("-")[1]
        assert set(config["data"]) == {f"{cell}.pt", f"rationality-{room}-A.pt", f"rationality-{room}-B.pt",
                                       f"haisor-{room}.pt"}
        assert config["trained_on"].startswith(f"3dfront:{front_corpus}")
        scenes = [load_scene(path) for path in (run / "scenes").glob("*.json")]
        assert len(scenes) == 2
        for scene in scenes:
            assert any(room == scene.room_type and len(floor) == len(scene.room.floor)
                       and np.allclose(floor, scene.room.floor, atol=1e-4) and openings == scene.openings
                       for room, floor, openings in test_floors)


def test_report_refuses_tables_of_models_from_different_data(shipped_run, front_run, tmp_path):
    runs = (shipped_run, front_run / "table1" / "atiss-bedroom" / "heuristic")
    done = cli("report", *runs, "--out", tmp_path / "r")
    assert done.returncode == 2
    assert "designer rooms" in done.stderr and "3dfront:" in done.stderr and "--allow-mixed" in done.stderr
    done = cli("report", *runs, "--out", tmp_path / "r", "--allow-mixed")
    assert done.returncode == 0, done.stderr
    assert "**Mixed data** (reported with --allow-mixed)" in (tmp_path / "r" / "report.md").read_text()


def test_a_corpus_too_small_for_the_budget_stops_in_one_line(tmp_path):
    corpus = make_front_corpus(tmp_path, 8)
    done = _reproduce(f"3dfront:{corpus}", tmp_path / "out")
    assert done.returncode == 2
    assert "val, 1 test bedrooms; the tiny budget needs at least 20 train, 1 val, 1 test" in done.stderr
    assert len(done.stderr.strip().splitlines()[-1]) < 400


def test_a_training_counts_the_rooms_it_cannot_read(front_corpus, tmp_path):
    broken = tmp_path / "front"
    shutil.copytree(front_corpus, broken)
    victim = next(p for p in sorted(broken.glob("*.json")) if "Bedroom" in p.name)
    victim.write_text(victim.read_text()[:200])
    done = cli("train", "rationality", "--room", "bedroom", "--half", "A", "--scenes", "10", "--epochs", "1",
               "--width", "8", "--res", "32", "--copies", "1", "--held-out", "2", "--workers", "1",
               "--data", f"3dfront:{broken}", "--out", tmp_path / "ckpt")
    assert done.returncode == 0, done.stderr
    assert "bedrooms: 39 rooms (" in done.stderr and "skipped 1: 1 unreadable or invalid file" in done.stderr


def _tables(report: str, out) -> str:
    """A report's text without the paths of its folder."""
    return report.replace(str(out), "DIR")


@pytest.mark.slow
def test_killed_at_random_moments_it_ends_as_an_uninterrupted_run(front_corpus, front_run, tmp_path):
    out = tmp_path / "killed"
    command = [sys.executable, "-m", "haisor_bench", "reproduce", "--data", f"3dfront:{front_corpus}", "--budget",
               "tiny", "--out", str(out), "--workers", "1"]
    rng, kills = random.Random(2718), 0
    for _ in range(6):
        process = subprocess.Popen(command, cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                   start_new_session=True)
        time.sleep(rng.uniform(3, 15))
        if process.poll() is not None:
            break
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
        kills += 1
    assert kills >= 3
    done = subprocess.run(command, cwd=REPO, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-3000:]
    ours, theirs = (d / "reports" / "table1" for d in (out, front_run))
    assert _tables((ours / "report.md").read_text(), out) == _tables((theirs / "report.md").read_text(), front_run)
    rows = [pd.read_csv(folder / "results.csv").drop(columns=["wall_time_s", "run"]) for folder in (ours, theirs)]
    for frame, folder in zip(rows, (out, front_run)):  # the generators are named by their folder
        frame["generator"] = frame["generator"].str.replace(str(folder), "DIR")
    pd.testing.assert_frame_equal(*rows)
