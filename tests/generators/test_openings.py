"""Doors and windows of the generated rooms: usable in the designer's, blocked as often as
their furniture happens to block them in the learned generators'."""

import numpy as np
import pytest

from haisor_bench.generators import DesignerGenerator, make_source
from haisor_bench.generators.openings import OpeningsConfig, sample_openings
from haisor_bench.geometry import Layout
from haisor_bench.metrics import compute_metrics
from haisor_bench.scene import Object, Room, Scene, scene_text

SQUARE = Room(((0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)))


def _check_designer_rooms(library, room: str, n: int) -> None:
    designer = DesignerGenerator(library)
    margin = OpeningsConfig().corner_margin
    for i in range(n):
        scene = designer.scene(room, 0, i)
        scene_text(scene)  # every opening valid: on its wall, no overlaps
        doors = [o for o in scene.openings if o.kind == "door"]
        assert 1 <= len(doors) <= 2 and sum(o.kind == "window" for o in scene.openings) <= 3
        lengths = np.linalg.norm(scene.room.walls[:, 1] - scene.room.walls[:, 0], axis=1)
        assert all(margin - 1e-9 <= o.offset <= lengths[o.wall] - o.width - margin + 1e-9 for o in scene.openings)
        m = compute_metrics(scene, manip="none", accuracy=False, library=library)
        assert (m["doors_blocked"], m["door_swing_blocked"]) == (0, 0), scene.id
        assert m["windows_blocked"] in (0, None), scene.id


@pytest.mark.parametrize("room", ["bedroom", "livingroom"])
def test_designer_rooms_have_doors_and_keep_them_and_their_windows_clear(library, room):
    _check_designer_rooms(library, room, 15)


@pytest.mark.slow
@pytest.mark.parametrize("room", ["bedroom", "livingroom"])
def test_no_door_or_swing_is_blocked_in_200_designer_rooms(library, room):
    _check_designer_rooms(library, room, 200)


def test_a_room_whose_bed_leaves_no_wall_a_door_is_drawn_anew(library):
    # Seed 0's bedroom 126 first came out 3.55 × 3.01 m with a 2.15 m bed across it: no wall
    # kept a door's clearance free, and the door went into the bed's box.
    scene = DesignerGenerator(library).scene("bedroom", 0, 126)
    m = compute_metrics(scene, manip="none", accuracy=False, library=library)
    assert m["doors_blocked"] == 0 and m["door_swing_blocked"] == 0


def test_a_door_goes_where_the_furniture_leaves_room(library):
    # Wardrobes along three walls: the only place for a door is the fourth.
    wardrobes = [Object("w0", "wardrobe", (2.0, 0.0, 0.3), 0.0, (3.9, 2.0, 0.6)),
                 Object("w1", "wardrobe", (3.7, 0.0, 2.0), -np.pi / 2, (3.9, 2.0, 0.6)),
                 Object("w2", "wardrobe", (2.0, 0.0, 3.7), np.pi, (3.9, 2.0, 0.6))]
    layout = Layout(Scene("r", "bedroom", SQUARE, tuple(wardrobes)), library.parts)
    for seed in range(5):
        openings = sample_openings(SQUARE, "bedroom", np.random.default_rng(seed), layout)
        assert {o.wall for o in openings if o.kind == "door"} == {3}
    # A room with no free wall gets no door from the sampler (the designer then makes room).
    boxed = Layout(Scene("r", "bedroom", SQUARE, tuple(wardrobes) + (
        Object("w3", "wardrobe", (0.3, 0.0, 2.0), np.pi / 2, (3.9, 2.0, 0.6)),)), library.parts)
    assert not any(o.kind == "door" for o in sample_openings(SQUARE, "bedroom", np.random.default_rng(0), boxed))


def test_windows_avoid_the_door_walls_when_others_are_free():
    config = OpeningsConfig(doors={"bedroom": (1.0, 0.0)}, windows={"bedroom": (0.0, 0.0, 0.0, 1.0)})
    for seed in range(10):
        openings = sample_openings(SQUARE, "bedroom", np.random.default_rng(seed), config=config)
        door_walls = {o.wall for o in openings if o.kind == "door"}
        assert all(o.wall not in door_walls for o in openings if o.kind == "window")


def test_learned_rooms_get_openings_their_furniture_ignores(library):
    atiss = make_source("atiss", library)
    scenes = [atiss.scene("bedroom", 3, i) for i in range(20)]
    assert all(any(o.kind == "door" for o in s.openings) for s in scenes)
    blocked = [compute_metrics(s, manip="none", accuracy=False, library=library)["doors_blocked"] for s in scenes]
    assert sum(b > 0 for b in blocked) >= 2  # generated rooms block doors; designer rooms never do
