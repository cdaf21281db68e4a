"""The house format: a house survives writing and reading, and every broken house file is
one line naming the file, the room or door and the field, exit status 2."""

import copy
import json

import pytest

from haisor_bench.errors import SceneFormatError
from haisor_bench.scene.house import house_from_dict, house_to_dict, load_house, save_house
from tests.conftest import cli
from tests.geometry.test_houses import flat


def good() -> dict:
    return house_to_dict(flat(blocked=True))


def broken(change):
    data = copy.deepcopy(good())
    change(data)
    return data


def _set(path, value):
    def change(data):
        target = data
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value
    return change


BROKEN = {
    "wrong format": (_set(["format"], "haisor-house/2"), "field \"format\": expected 'haisor-house/1'"),
    "unknown key": (_set(["floors"], []), "field \"floors\": unknown key"),
    "a door naming a missing room": (_set(["doors", 1, "rooms"], ["living", "attic"]),
                                     "door \"inner\": field \"rooms\": names room \"attic\", which the house does "
                                     "not have (its rooms: living, bedroom)"),
    "a door off the walls": (_set(["doors", 1, "start"], [4.0, 1.5]),
                             "door \"inner\": field \"start\": the door does not lie on a wall of room \"living\""),
    "a door joining a room to itself": (_set(["doors", 1, "rooms"], ["living", "living"]),
                                        "door \"inner\": field \"rooms\": must be two room ids"),
    "a swing into a third room": (_set(["doors", 1, "swing"], "hall"),
                                  "door \"inner\": field \"swing\": must be one of the rooms it joins"),
    "no entrance": (lambda d: d["doors"].pop(0), "field \"doors\": the house has no entrance"),
    "overlapping rooms": (_set(["rooms", 0, "floor"], [[0.0, 0.0], [6.0, 0.0], [6.0, 1.4], [5.0, 1.4], [5.0, 4.0],
                                                       [0.0, 4.0]]),
                          "rooms \"living\" and \"bedroom\" overlap by 1.4 m²"),
    "a room twice": (_set(["rooms", 1, "id"], "living"), "room id \"living\" is twice"),
    "a door in a room's own openings": (
        _set(["rooms", 0, "openings"], [{"id": "d", "kind": "door", "wall": 0, "offset": 0.5, "width": 0.9,
                                         "height": 2.0, "swing": "in", "hinge": "start"}]),
        "room \"living\" has door openings: a house's doors are its 'doors' list"),
    "a bad object in a room": (_set(["rooms", 1, "objects", 0, "size"], [1.6, -0.6, 2.0]),
                               "room \"bedroom\": object \"double_bed_0\": field \"size\": sizes must be positive"),
    "a hall-type room outside a house's types": (_set(["rooms", 1, "room_type"], "attic"),
                                                 "field \"room_type\": unknown room type \"attic\" (known: bedroom, "
                                                 "livingroom, hall)"),
}


def test_a_house_survives_writing_and_reading(tmp_path):
    house = flat(blocked=True)
    save_house(house, tmp_path / "flat.json")
    again = load_house(tmp_path / "flat.json")
    assert again == house and json.loads((tmp_path / "flat.json").read_text()) == good()


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_a_broken_house_is_one_line_naming_what_is_wrong(case):
    change, message = BROKEN[case]
    with pytest.raises(SceneFormatError) as caught:
        house_from_dict(broken(change), "house.json")
    assert len(caught.value.problems) == 1 and caught.value.problems[0].startswith("house.json: ")
    assert message in caught.value.problems[0]


def test_broken_house_files_on_the_command_line(tmp_path):
    broken_dir = tmp_path / "broken"
    broken_dir.mkdir()
    (broken_dir / "notjson.json").write_text('{"format": "haisor-house/1", ')
    (broken_dir / "missing.json").write_text(json.dumps(broken(BROKEN["a door naming a missing room"][0])))
    checked = cli("validate", broken_dir)
    lines = checked.stderr.strip().splitlines()
    assert checked.returncode == 2 and len(lines) == 3 and lines[-1] == "2 of 2 files invalid", checked.stderr
    assert "names room \"attic\"" in lines[0] and "invalid JSON" in lines[1]
    measured = cli("metrics", broken_dir / "missing.json", "--no-accuracy", "--manip", "none")
    assert measured.returncode == 2 and measured.stderr.count("\n") == 1 and "names room \"attic\"" in measured.stderr
    save_house(flat(), tmp_path / "flat.json")
    body = cli("metrics", tmp_path / "flat.json", "--body", "giant")
    assert body.returncode == 2 and body.stderr.count("\n") == 1 and "invalid choice" in body.stderr
    ok = cli("metrics", tmp_path / "flat.json", "--no-accuracy", "--manip", "none", "--json")
    assert ok.returncode == 0 and json.loads(ok.stdout)["house_entrance_reach"] == 1.0
    drawn = cli("render", tmp_path / "flat.json", "--body", "wheelchair", "--out", tmp_path / "flat.png")
    assert drawn.returncode == 0 and (tmp_path / "flat.png").stat().st_size > 10_000
