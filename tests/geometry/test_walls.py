import math

import numpy as np
import pytest

from haisor_bench.geometry import Layout, wall_distances
from tests.conftest import L_SHAPE, RECT, make_scene


def distances(scene, library):
    return wall_distances(Layout(scene, library.parts))


def test_rectangular_room(library):
    scene = make_scene(RECT, [("cabinet", None, (1.0, 0.8), 0.0, (1.0, 1.0, 0.6))])
    # Box x 0.5–1.5, z 0.5–1.1 in a 4 × 3 room: +x 2.5, −x 0.5, +z 1.9, −z 0.5.
    assert distances(scene, library)[0] == pytest.approx([2.5, 0.5, 1.9, 0.5])


def test_rotated_object_uses_its_axis_aligned_box(library):
    scene = make_scene(RECT, [("cabinet", None, (2.0, 1.5), math.pi / 4, (1.0, 1.0, 1.0))])
    half = math.sqrt(0.5)
    assert distances(scene, library)[0] == pytest.approx([2 - half, 2 - half, 1.5 - half, 1.5 - half])


def test_l_shaped_room_takes_the_nearest_ray(library):
    # Box x 2.5–4.5, z 0.5–1.5 in the L: +z rays over x < 2 would reach z = 4 but the box
    # starts at x = 2.5, so every +z ray hits the notch wall at z = 2.
    scene = make_scene(L_SHAPE, [("cabinet", None, (3.5, 1.0), 0.0, (2.0, 1.0, 1.0)),
                                 ("cabinet", None, (1.5, 1.0), 0.0, (2.0, 1.0, 1.0))])
    d = distances(scene, library)
    assert d[0] == pytest.approx([0.5, 2.5, 0.5, 0.5])
    # The second box spans x 0.5–2.5: rays over x < 2 go to z = 4, rays over x > 2 stop at
    # z = 2; the minimum is the notch.
    assert d[1][2] == pytest.approx(0.5)


def test_object_through_a_wall_has_zero_distance(library):
    scene = make_scene(RECT, [("cabinet", None, (3.8, 1.5), 0.0, (1.0, 1.0, 1.0))])
    d = distances(scene, library)[0]
    assert d[0] == 0.0 and d[1] == pytest.approx(3.3)
    assert np.isfinite(d).all()
