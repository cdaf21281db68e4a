import json
import math

import pytest

from haisor_bench.metrics import compute_metrics
from haisor_bench.scene import save_scene
from tests.conftest import L_SHAPE, cli, make_scene

SCENE = make_scene(L_SHAPE, [
    ("dresser", "dresser-01", (1.0, 0.4), 0.0, (0.8, 0.85, 0.506)),
    ("wardrobe", "wardrobe-04", (4.6, 1.0), -math.pi / 2, (0.6, 1.9, 0.606)),
    ("chair", "chair-01", (1.0, 3.5), 0.3, (0.45, 0.9, 0.5)),
    ("cabinet", None, (0.1, 3.0), 0.0, (0.5, 1.0, 0.5)),  # through the wall
    ("sofa", None, (1.2, 3.6), 0.0, (1.5, 0.8, 0.8)),  # overlaps the chair
])


def test_metric_document(library):
    m = compute_metrics(SCENE, manip="kinematic", free_space_sampling="center", library=library)
    assert set(m) == {"n_wall", "n_obj", "collision", "free_space", "free_area",
                      "movable_manipulation", "n_movable", "parts", "accuracy", "doors_blocked", "door_blocked_room",
                      "windows_blocked", "door_swing_blocked", "entrance_free_space", "entrance_reach",
                      "openings"}
    assert m["openings"] == [] and m["doors_blocked"] is m["door_blocked_room"] is None  # a room without doors or windows
    assert (m["n_wall"], m["n_obj"], m["collision"]) == (1, 1, 4)
    assert 0 < m["accuracy"] < 100  # the shipped regressor B of bedrooms
    assert compute_metrics(SCENE, manip="none", library=library, accuracy=False)["accuracy"] is None
    assert m["n_movable"] == 5 and len(m["parts"]) == 5
    assert m["movable_manipulation"] == pytest.approx(sum(p["p"] for p in m["parts"]) / 5)
    assert {p["object"] for p in m["parts"]} == {"dresser_0", "wardrobe_1"}
    assert all(set(p) == {"object", "part", "joint", "p", "stand_ok", "reason"} for p in m["parts"])
    assert 0 < m["free_space"] < 1


def test_manipulation_levels_and_one_value_per_scene(library):
    none = compute_metrics(SCENE, manip="none", library=library)
    assert none["movable_manipulation"] is None and none["parts"] == []
    empty = make_scene(L_SHAPE, [("sofa", None, (1.0, 1.0), 0.0, (1.5, 0.8, 0.8))])
    assert compute_metrics(empty, library=library)["movable_manipulation"] is None
    a = compute_metrics(SCENE, library=library)
    assert a == compute_metrics(SCENE, library=library)  # the free-space points come from the floor
    physics = compute_metrics(SCENE, manip="physics", library=library)
    assert [p["part"] for p in physics["parts"]] == [p["part"] for p in a["parts"]]
    assert {k: v for k, v in physics.items() if k not in ("parts", "movable_manipulation")} == \
        {k: v for k, v in a.items() if k not in ("parts", "movable_manipulation")}


def test_cli(tmp_path, library):
    path = tmp_path / "s.json"
    save_scene(SCENE, path)
    result = cli("metrics", path, "--json", "--free-space-sampling", "center", "--manip", "kinematic")
    assert result.returncode == 0, result.stderr
    doc = json.loads(result.stdout)
    expected = compute_metrics(SCENE, free_space_sampling="center", library=library)
    assert doc["collision"] == expected["collision"]
    assert doc["free_space"] == pytest.approx(expected["free_space"], abs=1e-6)
    table = cli("metrics", path)
    assert table.returncode == 0 and "collision" in table.stdout and "wardrobe_1" in table.stdout
    physics = cli("metrics", path, "--json")  # physics is the default
    assert physics.returncode == 0, physics.stderr
    assert json.loads(physics.stdout)["parts"][0]["reason"]
