"""House metrics on hand-made houses: a wardrobe across the only bedroom door makes the
bedroom unreachable from the entrance, a corridor narrower than 0.8 m blocks the wheelchair
and not the adult, and the walkable area of an empty room is counted by hand."""

import pytest

from haisor_bench.geometry import BODIES
from haisor_bench.metrics.house import compute_house_metrics
from haisor_bench.scene.house import House, HouseDoor
from tests.conftest import make_scene


def rect(x0, z0, x1, z1):
    return [(x0, z0), (x1, z0), (x1, z1), (x0, z1)]


def flat(blocked: bool = False) -> House:
    """A 5 × 4 m living room entered from outside and a 4 × 4 m bedroom beside it, one door
    between them; with ``blocked``, a wardrobe stands across that door in the bedroom."""
    living = make_scene(rect(0, 0, 5, 4), [("sofa", None, (2.5, 3.5), 3.14159, (2.0, 0.8, 0.9))],
                        "livingroom", "living")
    objects = [("double_bed", None, (7.0, 2.0), 0.0, (1.6, 0.6, 2.0))]
    if blocked:
        objects.append(("wardrobe", None, (5.35, 1.95), 1.5708, (2.0, 2.0, 0.6)))
    bedroom = make_scene(rect(5, 0, 9, 4), objects, "bedroom", "bedroom")
    return House("flat", (living, bedroom), (
        HouseDoor("front", ("living", "outside"), (2.0, 0.0), (2.9, 0.0), 2.1, "living", "start"),
        HouseDoor("inner", ("living", "bedroom"), (5.0, 1.5), (5.0, 2.4), 2.1, "bedroom", "start")))


def corridor(width: float) -> House:
    """Two 4 × 4 m rooms joined by a 3 m hall ``width`` wide, full-width doorways at both
    ends; a bed in the far room."""
    lo, hi = 2 - width / 2, 2 + width / 2
    living = make_scene(rect(0, 0, 4, 4), [], "livingroom", "living")
    hall = make_scene(rect(4, lo, 7, hi), [], "hall", "hall")
    bedroom = make_scene(rect(7, 0, 11, 4), [("double_bed", None, (9.0, 2.0), 1.5708, (1.6, 0.6, 2.0))],
                         "bedroom", "bedroom")
    return House("corridor", (living, hall, bedroom), (
        HouseDoor("front", ("living", "outside"), (1.5, 0.0), (2.4, 0.0), 2.1, "living", "start"),
        HouseDoor("a", ("living", "hall"), (4.0, lo), (4.0, hi), 2.1, "none", "start"),
        HouseDoor("b", ("hall", "bedroom"), (7.0, lo), (7.0, hi), 2.1, "none", "start")))


def metrics(house, body="adult"):
    return compute_house_metrics(house, manip="kinematic", free_space_sampling="center", accuracy=False,
                                 body=BODIES[body])


def test_a_wardrobe_across_the_only_bedroom_door_makes_the_bedroom_unreachable():
    clear = metrics(flat())
    assert clear["house_entrance_reach"] == 1.0 and clear["rooms_reachable"] == 1.0
    assert clear["house_blocked_doors"] == 0 and [f["reached"] for f in clear["fronts"]] == [1.0, 1.0]
    blocked = metrics(flat(blocked=True))
    # The sofa's front is reached; the bed's and the wardrobe's, behind the wardrobe, are not.
    assert [(f["object"], f["reached"]) for f in blocked["fronts"]] == [
        ("sofa_0", 1.0), ("double_bed_0", 0.0), ("wardrobe_1", 0.0)]
    assert blocked["house_entrance_reach"] == pytest.approx(1 / 3)
    assert blocked["rooms_reachable"] == 0.5 and [r["reached"] for r in blocked["rooms"]] == [1.0, 0.0]
    assert blocked["house_blocked_doors"] == 1 and blocked["rooms"][1]["doors_blocked"] == 1
    assert blocked["house_walkable_area"] < clear["house_walkable_area"] - 5


def test_a_corridor_narrower_than_the_wheelchairs_passage_blocks_it_and_not_the_adult():
    narrow = corridor(0.7)
    for body in ("adult", "child"):
        assert metrics(narrow, body)["house_entrance_reach"] == 1.0
        assert metrics(narrow, body)["rooms_reachable"] == 1.0
    wheelchair = metrics(narrow, "wheelchair")
    assert wheelchair["house_entrance_reach"] == 0.0
    assert [r["reached"] for r in wheelchair["rooms"]] == [1.0, 0.0, 0.0]
    # Only the living room: cell centres of 30 × 30 cells of 4/30 m at least the disc's 0.4 m
    # from the walls, (k + 0.5) · 4/30 ∈ [0.4, 3.6] for k = 3 … 26: 24 × 24 cells.
    assert wheelchair["house_walkable_area"] == pytest.approx(24 * 24 * (4 / 30) ** 2)
    wide = metrics(corridor(1.0), "wheelchair")  # a 1.0 m hall: through it, and round in the rooms at its ends
    assert wide["house_entrance_reach"] == 1.0 and wide["rooms_reachable"] == 1.0


def test_the_room_metrics_of_a_house_are_its_rooms_with_their_doors():
    from haisor_bench.metrics import compute_metrics

    house = flat(blocked=True)
    bedroom = house.room_scene("bedroom")
    assert [(o.id, o.kind, o.wall, o.offset, o.width, o.swing) for o in bedroom.openings] == [
        ("inner", "door", 3, 1.6, 0.9, "in")]  # the wall from (5, 4) to (5, 0), 1.6 m from its start
    alone = compute_metrics(bedroom, manip="kinematic", free_space_sampling="center", accuracy=False)
    row = metrics(house)["rooms"][1]
    assert row["room"] == "bedroom" and row["free_space"] == alone["free_space"]
    assert row["doors_blocked"] == alone["doors_blocked"] == 1
    assert house.walking_order() == ["living", "bedroom"] and corridor(1.0).walking_order() == [
        "living", "hall", "bedroom"]
