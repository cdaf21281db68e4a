import math

import numpy as np
import pytest
from scipy import ndimage

from haisor_bench.geometry import SceneGeometry
from haisor_bench.geometry.freespace import FREE_SPACE_DRAWS, floor_seed, largest_components, make_grid
from tests.conftest import make_scene

SQUARE = [(0, 0), (3, 0), (3, 3), (0, 3)]


def geometry(scene, library, sampling="center", seed=None):
    return SceneGeometry.from_scene(scene, library.parts, sampling, seed)


def test_empty_room_by_hand(library):
    """3 m × 3 m, 0.1 m cells, centres at 0.05 + 0.1k. The ellipse (half-axes 0.375 and
    0.275) fits when 0.375 ≤ x ≤ 2.625 and 0.275 ≤ z ≤ 2.725 (yaw 0) or the transpose
    (yaw π/2): 22 × 24 + 24 × 22 − 22 × 22 = 572 cells."""
    g = geometry(make_scene(SQUARE, []), library)
    assert g.free_area == pytest.approx(5.72)
    assert g.free_space == pytest.approx(5.72 / 9.0)


def test_only_the_largest_component_counts(library):
    # A full-height wall of furniture across the room at x = 1 leaves 1 m and 1.6 m strips.
    scene = make_scene(SQUARE, [("wardrobe", None, (1.2, 1.5), 0.0, (0.4, 2.0, 3.0))])
    g = geometry(scene, library)
    (valid,) = g.valid_cells()  # the cell centres: one draw
    assert valid[:10].any() and valid[15:].any()
    assert g.free_area == pytest.approx(valid[15:].sum() * 0.01)
    assert g.free_space == pytest.approx(g.free_area / (9.0 - 1.2))


def test_high_parts_do_not_block(library):
    shelf = make_scene(SQUARE, [("shelf", None, (1.5, 1.5), 0.0, (1.0, 0.3, 1.0), 1.85)])
    empty = make_scene(SQUARE, [])
    assert geometry(shelf, library).free_area == geometry(empty, library).free_area
    low = make_scene(SQUARE, [("shelf", None, (1.5, 1.5), 0.0, (1.0, 0.3, 1.0), 1.75)])
    assert geometry(low, library).free_area < geometry(empty, library).free_area


def test_a_person_can_turn_sideways(library):
    # Two cabinets leave a 0.7 m gap along x: too narrow for the 0.75 m shoulders facing
    # along z, wide enough turned sideways (0.55 m).
    scene = make_scene([(0, 0), (3, 0), (3, 1.5), (0, 1.5)],
                       [("cabinet", None, (0.575, 0.75), 0.0, (1.15, 1.0, 1.5)),
                        ("cabinet", None, (2.425, 0.75), 0.0, (1.15, 1.0, 1.5))])
    g = geometry(scene, library)
    gap = g.valid_cells()[0, 14:16]
    assert gap.any()
    assert (g.counts[0, 0][14:16] > 0).all()
    assert (g.counts[0, 1][14:16][gap] == 0).all()


def test_random_sampling_is_seeded(library):
    scene = make_scene(SQUARE, [("cabinet", None, (1.0, 1.0), 0.7, (1.0, 1.0, 0.5))])
    a = geometry(scene, library, "random", 3).free_area
    assert geometry(scene, library, "random", 3).free_area == a
    points = [make_grid(np.asarray(SQUARE, float), "random", s).points for s in (1, 2)]
    assert not np.allclose(*points)
    lo = make_grid(np.asarray(SQUARE, float), "random", 1).points
    assert lo.shape == (FREE_SPACE_DRAWS, 30, 30, 2) and not np.allclose(lo[0], lo[1])
    cells = np.floor(lo / 0.1)
    i, j = np.meshgrid(np.arange(30), np.arange(30), indexing="ij")
    assert (cells[..., 0] == i).all() and (cells[..., 1] == j).all()


def test_the_floor_seeds_the_points_and_the_draws_are_averaged(library):
    floor = np.asarray(SQUARE, float)
    # Zeros of either sign and differences below a millimetre are one floor.
    assert floor_seed(floor) == floor_seed(np.where(floor == 0, -0.0, floor)) == floor_seed(floor + 1e-4)
    assert floor_seed(floor) != floor_seed(floor * 1.001)
    assert np.array_equal(make_grid(floor).points, make_grid(floor, seed=floor_seed(floor)).points)
    # Two scenes on one floor share their points: their free space differs by their furniture only.
    cabinet = ("cabinet", None, (1.0, 1.0), 0.7, (1.0, 1.0, 0.5))
    a = geometry(make_scene(SQUARE, [cabinet]), library, "random")
    b = geometry(make_scene(SQUARE, [cabinet]), library, "random")
    assert a.free_area == b.free_area and np.array_equal(a.grid.points, b.grid.points)
    # A_free is the mean of the draws' largest components.
    per_draw = [one_draw_largest(draw) * a.grid.cell_area for draw in a.valid_cells()]
    assert len(set(per_draw)) > 1 and a.free_area == pytest.approx(np.mean(per_draw))


def one_draw_largest(valid: np.ndarray) -> int:
    labels, n = ndimage.label(valid, structure=np.ones((3, 3)))
    return int(np.bincount(labels.ravel())[1:].max()) if n else 0


def test_draws_are_labelled_apart():
    rng = np.random.default_rng(3)
    valid = rng.random((6, 30, 30)) > 0.45
    valid[2] = False  # a draw with no free cell
    valid[4] = True  # one component of the whole grid, which must not join its neighbours
    assert largest_components(valid).tolist() == [one_draw_largest(draw) for draw in valid]
    assert largest_components(valid)[4] == 900


def test_no_room_left(library):
    scene = make_scene(SQUARE, [("cabinet", None, (1.5, 1.5), 0.0, (3.0, 1.0, 3.0)),
                                ("cabinet", None, (1.5, 1.5), math.pi / 4, (1.0, 1.0, 1.0))])
    g = geometry(scene, library)
    assert g.free_area == 0.0 and g.free_space == 0.0
