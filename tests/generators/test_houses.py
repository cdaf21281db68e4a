"""The house sources: the designer's houses are as valid as its rooms (every door usable,
every room reachable from the entrance, nothing outside a floor), the plans are the
documented ones, and the learned generators furnish the same plans, blocking doors."""

import pytest

from haisor_bench.generators import make_source
from haisor_bench.metrics.house import compute_house_metrics
from haisor_bench.scene.house import HALL, house_from_dict, house_to_dict

HOUSES = 10


@pytest.fixture(scope="module")
def designer_houses():
    source = make_source("designer-house")
    return [source.house(0, i) for i in range(HOUSES)]


def test_the_plans_are_a_living_room_bedrooms_and_a_hall_where_needed(designer_houses):
    kinds = set()
    for house in designer_houses:
        types = [room.room_type for room in house.rooms]
        assert 2 <= len(types) <= 5 and types.count("livingroom") == 1 and 1 <= types.count("bedroom") <= 3
        bedrooms, halls = types.count("bedroom"), types.count(HALL)
        assert halls == 0 or bedrooms >= 2  # a hall only where two or three bedrooms open onto it
        assert halls == 1 or bedrooms <= 2
        assert len(house.entrances()) == 1 and len(house.doors) == len(house.rooms)  # a tree: every room one door in
        for door in house.doors:
            if not door.entrance:
                assert door.swing in door.rooms
        assert not any(r.objects for r in house.rooms if r.room_type == HALL)
        kinds.add((bedrooms, halls))
        assert house_from_dict(house_to_dict(house)) == house
    assert kinds == {(1, 0), (2, 0), (2, 1), (3, 1)}  # the four plans of generators.house, in the first ten


def test_the_designers_houses_are_valid_as_its_rooms(designer_houses):
    for house in designer_houses:
        m = compute_house_metrics(house, manip="kinematic", free_space_sampling="center", accuracy=False)
        assert m["house_blocked_doors"] == 0, house.id
        assert m["rooms_reachable"] == 1.0, house.id
        assert all(r["n_wall"] == 0 and r["n_obj"] == 0 for r in m["rooms"]), house.id
        assert m["house_entrance_reach"] >= 0.9, house.id
    assert make_source("designer-house").house(0, 3) == designer_houses[3]  # by (seed, index) alone


def test_the_learned_generators_furnish_the_same_plans_and_block_doors(designer_houses):
    atiss = make_source("atiss-house")
    houses = [atiss.house(0, i) for i in range(4)]
    for mine, theirs in zip(houses, designer_houses):
        assert [r.room.floor for r in mine.rooms] == [r.room.floor for r in theirs.rooms]
        assert [(d.start, d.end, d.height, d.hinge) for d in mine.doors] == \
            [(d.start, d.end, d.height, d.hinge) for d in theirs.doors]
    metrics = [compute_house_metrics(h, manip="kinematic", free_space_sampling="center", accuracy=False)
               for h in houses]
    assert sum(m["house_blocked_doors"] for m in metrics) > 0
    assert sum(m["house_entrance_reach"] for m in metrics) < 0.9 * len(metrics)


def test_a_house_source_is_not_a_room_source(tmp_path):
    from haisor_bench.errors import InputError
    from tests.conftest import cli

    with pytest.raises(InputError, match="makes houses, not single rooms"):
        make_source("designer-house").scene("bedroom", 0, 0)
    wrote = cli("gen", "--gen", "designer-house", "-n", "2", "--out", tmp_path / "houses")
    assert wrote.returncode == 0 and len(list((tmp_path / "houses").glob("*.json"))) == 2
    assert cli("validate", tmp_path / "houses").returncode == 0
    for args, message in (((), "--room is needed"), (("--room", "bedroom", "--gen", "designer-house"), "leave out")):
        bad = cli("gen", *(args or ("--gen", "designer")), "-n", "1", "--out", tmp_path / "x")
        assert bad.returncode == 2 and message in bad.stderr and bad.stderr.count("\n") == 1
