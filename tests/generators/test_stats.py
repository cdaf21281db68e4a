"""The statistics generators are held to: near-copies of training rooms, rooms across a wall."""

import math
from dataclasses import replace

import pytest

from haisor_bench.generators import make_source
from haisor_bench.generators.stats import near_copy_share, source_stats
from tests.conftest import RECT, make_scene


@pytest.fixture(scope="module")
def rooms(library):
    designer = make_source("designer", library)
    return [designer.scene("bedroom", 0, i) for i in range(12)]


def _moved(scene, dx=0.0, dyaw=0.0):
    return replace(scene, objects=tuple(replace(o, position=(o.position[0] + dx, o.position[1], o.position[2]),
                                                yaw=o.yaw + dyaw) for o in scene.objects))


def test_a_near_copy_is_every_object_near_a_match(rooms):
    assert near_copy_share(rooms[:4], rooms) == 1.0
    assert near_copy_share([_moved(r, dx=0.08) for r in rooms[:4]], rooms) == 1.0
    assert near_copy_share([_moved(r, dyaw=2 * math.pi + 0.05) for r in rooms[:4]], rooms) == 1.0
    assert near_copy_share([_moved(r, dx=0.15) for r in rooms[:4]], rooms) == 0.0
    assert near_copy_share([_moved(r, dyaw=0.2) for r in rooms[:4]], rooms) == 0.0
    assert near_copy_share(rooms[6:], rooms[:6]) == 0.0
    # The objects of a category are matched one to one, whatever their order.
    swapped = replace(rooms[0], objects=tuple(reversed(rooms[0].objects)))
    assert near_copy_share([swapped], rooms[:1]) == 1.0


def test_rooms_across_a_wall(library):
    inside = make_scene(RECT, [("nightstand", None, (1.0, 1.0), 0.0, (0.4, 0.5, 0.4))])
    across = make_scene(RECT, [("nightstand", None, (0.1, 1.0), 0.0, (0.4, 0.5, 0.4))])
    stats = source_stats([inside, across], library)
    assert stats["rooms_across_wall"] == 0.5 and stats["accuracy"] is None
