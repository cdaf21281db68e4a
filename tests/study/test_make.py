"""``study make``: rating sets drawn alike and anonymously from runs, their key apart."""

import json
import shutil

import cv2
import numpy as np
import pytest

from haisor_bench.assets import AssetLibrary
from haisor_bench.errors import InputError
from haisor_bench.generators import make_source
from haisor_bench.raster import plain_png, scene_extent
from haisor_bench.scene import load_scene
from haisor_bench.study import make as study_make
from haisor_bench.study.make import make_study
from haisor_bench.study.protocol import StudyConfig
from tests.conftest import cli
from tests.study.conftest import METHODS, TASK


@pytest.fixture(scope="module")
def made(study_runs, tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    result = cli("study", "make", *study_runs, "--scenes", 5, "--out", out)
    assert result.returncode == 0, result.stderr
    return out, result.stdout


def page_data(out):
    html = (out / "index.html").read_text()
    start = html.index("window.STUDY = ") + len("window.STUDY = ")
    return json.loads(html[start:html.index(";</script>", start)])


def test_every_room_both_runs_finished_is_a_set_of_its_input_and_results_in_a_drawn_order(made):
    out, stdout = made
    key = json.loads((out / "key.json").read_text())
    assert "perturbed:designer bedroom: 2 sets of 3 results (of 5 asked for: only 2 rooms every run finished)" in stdout
    assert key["groups"] == [{"generator": "perturbed:designer", "room_type": "bedroom", "methods": list(METHODS),
                              "available": 2, "scenes": 2}]
    assert sorted(s["scene_index"] for s in key["sets"]) == [0, 1]
    assert [s["id"] for s in key["sets"]] == ["s001", "s002"]
    assert [(c["name"], c["title"]) for c in key["config"]["criteria"]] == [
        ("rationality", "Rationality"), ("affordance", "Human Affordance")]
    for s in key["sets"]:
        assert sorted(s["order"]) == sorted(METHODS)
        assert s["images"] == [f"images/{s['id']}-{c}.png" for c in "ABC"]
        assert all((out / image).is_file() for image in s["images"])
    assert len({tuple(s["order"]) for s in key["sets"]} | {tuple(METHODS)}) > 1  # not the runs' order everywhere


def test_the_page_knows_pictures_and_hashes_only(made):
    out, _ = made
    key = json.loads((out / "key.json").read_text())
    page = page_data(out)
    assert page["study"] == key["study"] and [c["name"] for c in page["criteria"]] == ["rationality", "affordance"]
    assert page["sets"] == [{"id": s["id"], "set": s["set"], "images": s["images"]} for s in key["sets"]]
    html = (out / "index.html").read_text()
    for telling in (*METHODS[1:], "perturbed", "scene_id", *[s["scene_id"] for s in key["sets"]]):
        assert telling not in html
    assert sorted(p.name for p in out.iterdir()) == ["images", "index.html", "key.json", "survey.css", "survey.js"]


def test_a_set_draws_each_result_alike_framed_at_one_scale_and_the_input_made_again(made, study_runs):
    out, _ = made
    library = AssetLibrary.bundled()
    key = json.loads((out / "key.json").read_text())
    config = StudyConfig()
    source = make_source(TASK.generator, library)
    for s in key["sets"]:
        scenes = {m: load_scene(study_runs[list(METHODS).index(m) - 1] / "scenes" / f"{s['scene_id']}.json",
                                asset_ids=library.ids) if m != "input"
                  else source.scene("bedroom", TASK.seed, s["scene_index"]) for m in s["order"]}
        corners = np.array([c for scene in scenes.values() for c in scene_extent(scene, library.parts)])
        lo, hi = corners.min(axis=0) - config.margin, corners.max(axis=0) + config.margin
        for method, image in zip(s["order"], s["images"]):
            data = (out / image).read_bytes()
            assert data == plain_png(scenes[method], library.parts, lo, hi, config.pixels_per_metre)
            height, width = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_GRAYSCALE).shape
            assert (width, height) == pytest.approx((hi - lo) * config.pixels_per_metre, abs=1.5)


def test_the_same_seed_makes_the_same_study_and_an_interrupted_make_completes_it(made, study_runs, tmp_path,
                                                                                  monkeypatch):
    out, _ = made
    drawn = []

    def interrupted(*args, **kwargs):
        if len(drawn) == 4:
            raise KeyboardInterrupt
        drawn.append(1)
        return plain_png(*args, **kwargs)

    monkeypatch.setattr(study_make, "plain_png", interrupted)
    with pytest.raises(KeyboardInterrupt):
        make_study(study_runs, tmp_path / "again", StudyConfig(scenes=5), show_progress=False)
    assert not (tmp_path / "again" / "key.json").exists()
    assert len(list((tmp_path / "again" / "images").glob("*.png"))) == 4
    monkeypatch.undo()
    key = make_study(study_runs, tmp_path / "again", StudyConfig(scenes=5), show_progress=False)
    first = json.loads((out / "key.json").read_text())
    assert key["study"] == first["study"] and key["sets"] == first["sets"]
    with pytest.raises(InputError, match="holds a study already"):
        make_study(study_runs, tmp_path / "again", StudyConfig(scenes=5), show_progress=False)
    other = make_study(study_runs, tmp_path / "seed-1", StudyConfig(scenes=5, seed=1), show_progress=False)
    assert other["study"] != first["study"]


def test_a_room_one_run_lacks_is_left_out_and_runs_of_another_source_are_refused(study_runs, tmp_path):
    partial = tmp_path / "partial"
    shutil.copytree(study_runs[1], partial)
    rows = [json.loads(line) for line in (partial / "results.jsonl").read_text().splitlines()]
    (partial / "results.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows if r["scene_index"] != 1))
    key = make_study([study_runs[0], partial], tmp_path / "partial-study", StudyConfig(scenes=5), show_progress=False)
    assert [s["scene_index"] for s in key["sets"]] == [0] and key["groups"][0]["available"] == 1
    moved = tmp_path / "moved"
    shutil.copytree(study_runs[0], moved)
    config = json.loads((moved / "config.json").read_text())
    config["task"]["seed"] = 7
    (moved / "config.json").write_text(json.dumps(config))
    with pytest.raises(InputError, match="the source is not the one the runs used"):
        make_study([moved], tmp_path / "moved-study", StudyConfig(scenes=1), show_progress=False)
    result = cli("study", "make", study_runs[0], "--scenes", 0, "--out", tmp_path / "none")
    assert result.returncode == 2 and "--scenes must be at least 1 and --seed at least 0" in result.stderr
