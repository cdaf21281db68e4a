"""The door and window metrics on hand-made rooms with known answers."""

import math

import numpy as np
import pytest

from haisor_bench.geometry.openings import clearance_prism, swing_sector
from haisor_bench.metrics import compute_metrics
from haisor_bench.scene import Object, Opening, Room, Scene

ROOM = Room(((0.0, 0.0), (4.0, 0.0), (4.0, 3.5), (0.0, 3.5)))
# Wall 0 runs along z = 0 from x = 0 to x = 4; the room is at z > 0.
DOOR = Opening("door_0", "door", 0, 1.5, 0.9, 2.1, swing="in", hinge="start")
WINDOW = Opening("window_0", "window", 2, 1.0, 1.2, 1.2, sill=0.9)  # wall 2: z = 3.5, x from 4 to 0
BED = Object("bed", "double_bed", (2.0, 0.0, 2.4), 0.0, (1.6, 0.9, 2.0))


def _metrics(*objects, openings=(DOOR, WINDOW), room=ROOM):
    scene = Scene("r", "bedroom", room, tuple(objects), tuple(openings))
    return compute_metrics(scene, manip="none", free_space_sampling="center", accuracy=False)


def test_a_door_with_nothing_near_it_is_clear_and_lets_in_all_the_free_space():
    m = _metrics(BED)
    assert (m["doors_blocked"], m["door_swing_blocked"], m["windows_blocked"]) == (0, 0, 0)
    assert m["entrance_free_space"] == pytest.approx(m["free_space"]) and m["free_space"] > 0
    assert [o["occluded"] for o in m["openings"]] == [0.0, 0.0]


def test_a_door_behind_a_wardrobe_is_blocked_and_occluded_as_high_as_the_wardrobe():
    # 1.2 m wide, 2.0 m high, flush with the wall across the whole door: 2.0 of its 2.1 m.
    wardrobe = Object("wardrobe", "wardrobe", (1.95, 0.0, 0.3), 0.0, (1.2, 2.0, 0.6))
    m = _metrics(BED, wardrobe)
    assert m["doors_blocked"] == 1 and m["door_swing_blocked"] == 1
    door = next(o for o in m["openings"] if o["id"] == "door_0")
    assert door["blocked"] and door["occluded"] == pytest.approx(2.0 / 2.1)


def test_a_part_in_the_swing_blocks_it_and_one_beyond_the_arc_blocks_only_the_clearance():
    in_swing = Object("chair", "chair", (1.9, 0.0, 0.5), 0.0, (0.3, 0.9, 0.3))
    m = _metrics(BED, in_swing)
    assert (m["doors_blocked"], m["door_swing_blocked"]) == (1, 1)
    # Its nearest corner (0.75, 0.85) from the hinge: 1.13 m away, beyond the 0.9 m leaf, in the 1.0 m box.
    beyond = Object("stool", "stool", (1.5 + 0.75 + 0.1, 0.0, 0.85 + 0.1), 0.0, (0.2, 0.45, 0.2))
    m = _metrics(BED, beyond)
    assert (m["doors_blocked"], m["door_swing_blocked"]) == (1, 0)
    # The same stool with the door hinged at the other end is in the leaf's way again ...
    other_hinge = Opening("door_0", "door", 0, 1.5, 0.9, 2.1, swing="in", hinge="end")
    assert _metrics(BED, beyond, openings=(other_hinge,))["door_swing_blocked"] == 1
    # ... and a door that swings out of the room is never blocked in its swing.
    outward = Opening("door_0", "door", 0, 1.5, 0.9, 2.1, swing="out", hinge="start")
    assert _metrics(BED, in_swing, openings=(outward,))["door_swing_blocked"] == 0


def test_the_swing_sector_is_the_quarter_disc_about_the_hinge():
    sector = swing_sector(DOOR, ROOM)
    hinge = np.array([1.5, 0.0])
    radii = np.linalg.norm(sector[1:] - hinge, axis=1)
    assert np.allclose(radii, 0.9)
    area = 0.5 * abs(np.dot(sector[:, 0], np.roll(sector[:, 1], -1)) - np.dot(np.roll(sector[:, 0], -1), sector[:, 1]))
    assert area == pytest.approx(math.pi * 0.9 ** 2 / 4, rel=0.01)  # the polygon inscribed in the arc
    footprint, (y0, y1) = clearance_prism(DOOR, ROOM)
    assert footprint.tolist() == [[1.5, 0.0], [2.4, 0.0], [2.4, 1.0], [1.5, 1.0]] and (y0, y1) == (0.0, 2.1)
    assert swing_sector(Opening("d", "door", 0, 1.5, 0.9, 2.1, swing="none"), ROOM) is None


def test_a_room_split_by_cabinets_lets_the_door_reach_only_its_small_side():
    room = Room(((0.0, 0.0), (6.0, 0.0), (6.0, 4.0), (0.0, 4.0)))
    door = Opening("door_0", "door", 3, 1.5, 0.9, 2.1, swing="none")  # wall 3: x = 0, from z = 4 to z = 0
    row = [Object(f"cabinet_{k}", "cabinet", (1.8, 0.0, 0.4 + 0.8 * k), 0.0, (0.6, 0.9, 0.8)) for k in range(5)]
    # Against the far wall, its drawers facing back into the large side: out of the entrant's reach.
    chest = Object("chest", "cabinet", (5.5, 0.0, 2.0), -math.pi / 2, (1.0, 0.8, 0.51), "cabinet-04")
    m = _metrics(*row, chest, openings=(door,), room=room)
    assert m["doors_blocked"] == 0
    assert 0 < m["entrance_free_space"] < 0.5 * m["free_space"]
    assert m["entrance_reach"] == 0.0
    # Without the row the whole floor is one room and the chest is reached.
    m = _metrics(chest, openings=(door,), room=room)
    assert m["entrance_free_space"] == pytest.approx(m["free_space"]) and m["entrance_reach"] == 1.0


def test_a_tall_bookshelf_blocks_a_window_and_a_low_bench_does_not():
    # Window 0: x from 3.0 down to 1.8 along z = 3.5.
    shelf = Object("shelf", "bookshelf", (2.4, 0.0, 3.3), math.pi, (1.4, 2.2, 0.4))  # over the whole window
    bench = Object("bench", "ottoman", (2.4, 0.0, 3.3), math.pi, (1.0, 0.45, 0.4))
    assert _metrics(shelf)["windows_blocked"] == 1
    assert _metrics(bench)["windows_blocked"] == 0
    window = next(o for o in _metrics(shelf)["openings"] if o["id"] == "window_0")
    assert window["occluded"] == pytest.approx(1.0)


def test_scenes_without_openings_have_null_opening_metrics():
    m = _metrics(BED, openings=())
    assert all(m[k] is None for k in ("doors_blocked", "windows_blocked", "door_swing_blocked",
                                      "entrance_free_space", "entrance_reach"))
    assert m["openings"] == []
    windows_only = _metrics(BED, openings=(WINDOW,))
    assert windows_only["windows_blocked"] == 0 and windows_only["doors_blocked"] is None


def test_the_occluded_fraction_is_the_union_of_the_parts_projections_inside_the_box():
    # Left half of the door (x 1.5 to 1.95), half its height: a quarter of its face.
    low = Object("low", "cabinet", (1.725, 0.0, 0.3), 0.0, (0.45, 1.05, 0.4))
    assert _door(low)["occluded"] == pytest.approx(0.25)
    # A full-height part over the same half hides that half; the union does not count twice.
    tall = Object("tall", "cabinet", (1.725, 0.0, 0.75), 0.0, (0.45, 2.1, 0.3))
    assert _door(low, tall)["occluded"] == pytest.approx(0.5)
    # Only what lies inside the 1.0 m box counts: a part turned by 45° whose corner reaches
    # 0.2 m into it covers the 0.4 m of the door's width between x = 1.75 and 2.15.
    half_diagonal = 0.5 / math.sqrt(2)
    corner = Object("corner", "cabinet", (1.95, 0.0, 1.0 - 0.2 + half_diagonal), math.pi / 4, (0.5, 2.1, 0.5))
    assert _door(corner)["occluded"] == pytest.approx(0.4 / 0.9)


def _door(*objects):
    return next(o for o in _metrics(*objects)["openings"] if o["id"] == "door_0")
