"""The generator leaderboard: every source of the suite and one imported file of each format."""

import pandas as pd

from tests.conftest import cli
from tests.generators.test_formats import (
    KNOWN, diffuscene_boxes, holodeck_house, layoutgpt_output, physcene_result, sceneeval_state, write_atiss_room)


def test_the_generator_suite_ranks_its_sources_and_every_imported_format(tmp_path):
    files = tmp_path / "files"
    files.mkdir()
    floors = tmp_path / "data_output"
    write_atiss_room(floors)
    diffuscene_boxes(files / "Bedroom-803_0_000.npz")
    physcene_result(files / "physcene.json", ["Bedroom-803"])
    layoutgpt_output(files / "gpt4.bedroom.px.json", "52e1f54c_Bedroom-803", 256 / 3.0)
    sceneeval_state(files / "sceneeval.json", files / "sizes.json")
    holodeck_house(files / "house.json", files / "assets.json")
    sources = [f"file:{files / 'Bedroom-803_0_000.npz'}", f"file:{files / 'physcene.json'}?floors={floors}",
               f"file:{files / 'gpt4.bedroom.px.json'}?floors={floors}",
               f"file:{files / 'sceneeval.json'}?sizes={files / 'sizes.json'}",
               f"file:{files / 'house.json'}?sizes={files / 'assets.json'}"]
    out = tmp_path / "suite"
    done = cli("run", "--task", "generators", "--scenes", "1", "--steps", "3", "--manip", "none", "--no-images",
               *[arg for s in sources for arg in ("--source", s)], "--out", out)
    assert done.returncode == 0, done.stderr
    report = tmp_path / "report"
    done = cli("report", out, "--suite", "generators", "--out", report)
    assert done.returncode == 0, done.stderr
    text = (report / "report.md").read_text()
    board = text.split("## Generator leaderboard")[1].split("## As generated")[0]
    names = ["designer", "atiss", "sync2gen", *sources]
    assert all(f"| {name} |" in board for name in names)
    for section in ("## As generated: This paper's metrics", "## As generated: PhyScene's scene metrics",
                    "## As generated: SceneEval's scene metrics", "## After heuristic", "## After haisor"):
        assert section in text
    df = pd.read_csv(report / "results.csv")
    imported = df[df["generator"].str.startswith("file:") & (df["agent"] == "input")]
    assert len(imported) == len(sources) and set(imported["room_type"]) == {"bedroom"}
    assert (imported["collision"] >= 0).all() and len(KNOWN) == 3


def test_a_suite_asking_a_file_for_more_rooms_than_it_holds_stops_before_its_first_run(tmp_path):
    from tests.generators.test_formats import diffuscene_boxes

    diffuscene_boxes(tmp_path / "Bedroom-803_0_000.npz")
    out = tmp_path / "suite"
    done = cli("run", "--task", "generators", "--scenes", "2", "--steps", "3", "--manip", "none", "--no-images",
               "--source", f"file:{tmp_path / 'Bedroom-803_0_000.npz'}", "--out", out)
    assert done.returncode == 2 and "holds 1 bedroom, but task file-Bedroom-803_0_000-bedroom asks for 2" in done.stderr
    assert not out.exists()


def test_run_takes_a_files_own_rooms_and_refuses_to_ask_it_for_more(tmp_path):
    from tests.generators.test_formats import diffuscene_boxes

    diffuscene_boxes(tmp_path / "Bedroom-803_0_000.npz")
    source = f"file:{tmp_path / 'Bedroom-803_0_000.npz'}"
    done = cli("run", "--agent", "heuristic", "--gen", source, "--steps", "3", "--manip", "none", "--no-images",
               "--out", tmp_path / "run")
    assert done.returncode == 0, done.stderr
    rows = (tmp_path / "run" / "results.jsonl").read_text().splitlines()
    assert len(rows) == 2  # the file's one bedroom: its input row and the heuristic's
    done = cli("run", "--agent", "heuristic", "--gen", source, "--room", "livingroom", "--manip", "none",
               "--out", tmp_path / "run2")
    assert done.returncode == 2 and "holds 1 bedroom" in done.stderr and not (tmp_path / "run2").exists()
