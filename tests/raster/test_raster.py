import math

import numpy as np
import pytest

from haisor_bench.raster import FLOOR, LAYOUT, N_CHANNELS, rasterize
from haisor_bench.scene import CATEGORY_INDEX
from tests.conftest import make_scene

SQUARE = [(0, 0), (3.1, 0), (3.1, 3.1), (0, 3.1)]


def test_channels_of_a_known_scene(library):
    # Bedroom window: 6.2 m over 64 px, the room's centre at the image centre, so the
    # 3.1 m room covers the middle 32 × 32 pixels.
    scene = make_scene(SQUARE, [("wardrobe", None, (1.55 - 0.775, 1.55 - 0.775), 0.0, (1.55, 2.0, 1.55)),
                                ("chair", None, (1.55 + 0.775, 1.55 + 0.775), 0.0, (1.55, 0.9, 1.55))])
    r = rasterize(scene, 64, library.parts)
    assert r.shape == (N_CHANNELS, 64, 64) and r.dtype == np.uint8
    assert set(np.unique(r)) <= {0, 255}
    # OpenCV fills the pixels an edge passes through too: at most one more row and column.
    floor = r[FLOOR] > 0
    assert floor[16:48, 16:48].all() and 32 * 32 <= floor.sum() <= 33 * 33
    wardrobe = r[2 + CATEGORY_INDEX["wardrobe"]] > 0
    chair = r[2 + CATEGORY_INDEX["chair"]] > 0
    assert wardrobe[16:32, 16:32].all() and 256 <= wardrobe.sum() <= 17 * 17  # rows z, columns x
    assert chair[32:48, 32:48].all() and 256 <= chair.sum() <= 17 * 17
    assert not wardrobe[33:, :].any() and not chair[:31, :].any()
    assert ((r[LAYOUT] > 0) == (wardrobe | chair)).all()
    others = [c for c in range(2, N_CHANNELS) if c not in (2 + CATEGORY_INDEX["wardrobe"], 2 + CATEGORY_INDEX["chair"])]
    assert r[others].max() == 0


def test_overlapping_parts_do_not_cancel(library):
    scene = make_scene(SQUARE, [
        ("cabinet", None, (1.5, 1.5), 0.0, (1.0, 1.0, 1.0)),
        ("cabinet", None, (1.5, 1.5), 0.0, (0.5, 1.0, 0.5))])
    r = rasterize(scene, 64, library.parts)
    assert (r[2 + CATEGORY_INDEX["cabinet"]] > 0).sum() == pytest.approx((1.0 / 6.2 * 64) ** 2, rel=0.15)
    assert r[2 + CATEGORY_INDEX["cabinet"], 32, 32] == 255


def test_parts_not_boxes(library):
    """A dining table is its top and its legs: a rotated table's pixels follow its parts."""
    scene = make_scene(SQUARE, [("dining_table", "dining_table-01", (1.55, 1.55), math.pi / 6, (1.4, 0.75, 0.8))])
    r = rasterize(scene, 128, library.parts)
    table = r[2 + CATEGORY_INDEX["dining_table"]] > 0
    assert table.sum() == pytest.approx(1.4 * 0.8 * (128 / 6.2) ** 2, rel=0.1)


def test_fixed_window_per_room_type(library):
    bedroom = make_scene(SQUARE, [("cabinet", None, (1.55, 1.55), 0.0, (1.0, 1.0, 1.0))])
    living = make_scene(SQUARE, [("cabinet", None, (1.55, 1.55), 0.0, (1.0, 1.0, 1.0))], room_type="livingroom")
    a = (rasterize(bedroom)[LAYOUT] > 0).sum()  # the bundled library by default
    b = (rasterize(living)[LAYOUT] > 0).sum()
    assert a == pytest.approx(4 * b, rel=0.2)  # the living-room window is twice as wide
    assert np.array_equal(rasterize(bedroom), rasterize(bedroom, 64, library.parts))
