"""3D-FRONT houses: ``import-3dfront --houses`` gives back the designer's houses exported as
3D-FRONT houses (rooms, halls and doors matched to the rooms they join), and on a house laid
out as the data set lays houses out (floors stopping a wall's thickness apart) it matches a
door across the wall, and leaves out a door to a room of another type."""

import json

import numpy as np
import pytest

from haisor_bench.generators import make_source
from haisor_bench.metrics.house import compute_house_metrics
from haisor_bench.scene.house import OUTSIDE, load_house, save_house
from tests.conftest import cli
from tests.geometry.test_houses import flat


def imported(tmp_path, houses, name="front"):
    for k, house in enumerate(houses):
        save_house(house, tmp_path / "houses" / f"{k}.json")
    exported = cli("export", tmp_path / "houses", "--format", "3dfront", "--out", tmp_path / name)
    assert exported.returncode == 0, exported.stderr
    return tmp_path / name


def run_import(folder, out):
    return cli("import-3dfront", folder / "3D-FRONT", "--future-dir", folder / "3D-FUTURE-model", "--model-info",
                   folder / "3D-FUTURE-model" / "model_info.json", "--out", out, "--houses")


def summary(house):
    m = compute_house_metrics(house, manip="kinematic", free_space_sampling="center", accuracy=False)
    return {k: m[k] for k in ("house_entrance_reach", "rooms_reachable", "house_blocked_doors", "n_fronts")}


def test_exported_designer_houses_come_back_with_their_doors(tmp_path):
    source = make_source("designer-house")
    houses = [source.house(0, i) for i in range(4)]
    (tmp_path / "houses").mkdir()
    folder = imported(tmp_path, houses)
    done = run_import(folder, tmp_path / "imported")
    assert done.returncode == 0 and "4 houses of" in done.stdout, done.stderr
    for house in houses:
        again = load_house(tmp_path / "imported" / f"{house.id}.json")
        def key(room):
            return tuple(np.round(room.room.vertices, 3).ravel())

        assert sorted(map(key, again.rooms)) == sorted(map(key, house.rooms))
        assert sorted(r.room_type for r in again.rooms) == sorted(r.room_type for r in house.rooms)
        by_floor = {key(r): r.id for r in house.rooms}
        theirs = {r.id: by_floor[key(r)] for r in again.rooms}
        theirs[OUTSIDE] = OUTSIDE
        doors = sorted((tuple(sorted(d.rooms)), tuple(np.round(np.sort([d.start, d.end], axis=0), 3).ravel()))
                       for d in house.doors)
        back = sorted((tuple(sorted(theirs[r] for r in d.rooms)), tuple(np.round(np.sort([d.start, d.end], axis=0), 3)
                                                                    .ravel())) for d in again.doors)
        assert back == doors, house.id
        assert summary(again) == summary(house)


def test_a_door_across_a_wall_is_matched_and_one_to_a_kitchen_left_out(tmp_path):
    (tmp_path / "houses").mkdir()
    folder = imported(tmp_path, [flat(blocked=True)])
    path = next((folder / "3D-FRONT").glob("*.json"))
    data = json.loads(path.read_text())
    meshes = {m["uid"]: m for m in data["mesh"]}
    bedroom = next(r for r in data["scene"]["room"] if r["type"] == "Bedroom")
    for child in bedroom["children"]:  # the bedroom 0.12 m to the right: a wall between the two floors
        if child["ref"] in meshes:
            xyz = np.asarray(meshes[child["ref"]]["xyz"]).reshape(-1, 3)
            xyz[:, 0] += 0.12
            meshes[child["ref"]]["xyz"] = xyz.ravel().tolist()
        else:
            child["pos"][0] += 0.12
    kitchen_floor = [[9.24, 0.0, 0.0], [12.0, 0.0, 0.0], [12.0, 0.0, 4.0], [9.24, 0.0, 4.0]]
    door = np.array([[x, y, z] for y in (0.0, 2.0) for x in (9.12, 9.24) for z in (1.0, 1.9)])
    data["mesh"] += [{"uid": "kitchen/floor", "type": "Floor", "xyz": np.ravel(kitchen_floor).tolist(),
                      "faces": [0, 2, 1, 0, 3, 2]},
                     {"uid": "kitchen/door", "type": "Door", "xyz": door.ravel().tolist(), "faces": [0, 1, 2]}]
    data["scene"]["room"].append({"type": "Kitchen", "instanceid": "Kitchen-9", "children": [
        {"ref": "kitchen/floor", "pos": [0, 0, 0], "rot": [0, 0, 0, 1], "scale": [1, 1, 1]},
        {"ref": "kitchen/door", "pos": [0, 0, 0], "rot": [0, 0, 0, 1], "scale": [1, 1, 1]}]})
    bedroom["children"].append({"ref": "kitchen/door", "pos": [0, 0, 0], "rot": [0, 0, 0, 1], "scale": [1, 1, 1]})
    path.write_text(json.dumps(data))
    done = run_import(folder, tmp_path / "imported")
    assert done.returncode == 0, done.stderr
    assert "it opens onto a room outside the house" in done.stderr
    house = load_house(next((tmp_path / "imported").glob("*.json")))
    assert len(house.rooms) == 2 and len(house.doors) == 2 and len(house.entrances()) == 1
    inner = next(d for d in house.doors if not d.entrance)
    assert inner.start[0] == pytest.approx(5.0) and house.room_scene(inner.rooms[1]).openings[0].kind == "door"
    m = summary(house)  # the wardrobe still stands across the door, now across the wall too
    assert m["rooms_reachable"] == 0.5 and m["house_blocked_doors"] == 1
