import math

import numpy as np
import pytest

from haisor_bench.assets import AssetLibrary
from haisor_bench.geometry import SceneGeometry
from tests.conftest import L_SHAPE, RECT, make_scene


def geometry(scene, library, sampling="center"):
    return SceneGeometry.from_scene(scene, library.parts, sampling, 0)


def test_overlapping_boxes_collide_and_touching_ones_do_not(library):
    touching = make_scene(RECT, [("cabinet", None, (1.0, 1.0), 0.0, (1, 1, 1)),
                                 ("cabinet", None, (2.0, 1.0), 0.0, (1, 1, 1))])
    g = geometry(touching, library)
    assert (g.n_obj, g.n_wall, g.collision) == (0, 0, 0)
    overlapping = make_scene(RECT, [("cabinet", None, (1.0, 1.0), 0.0, (1, 1, 1)),
                                    ("cabinet", None, (1.9, 1.0), 0.0, (1, 1, 1))])
    g = geometry(overlapping, library)
    assert (g.n_obj, g.collision) == (1, 1)
    assert g.colliding_pairs() == [(0, 1)]


def test_volume_tolerance(library):
    # 1 m² faces overlapping by 5e-6 m and by 2e-5 m in x: volumes 5e-6 and 2e-5 m³.
    for gap, expected in ((5e-6, 0), (2e-5, 1)):
        scene = make_scene(RECT, [("cabinet", None, (1.0, 1.0), 0.0, (1, 1, 1)),
                                  ("cabinet", None, (2.0 - gap, 1.0), 0.0, (1, 1, 1))])
        assert geometry(scene, library).n_obj == expected


def test_stacked_and_rotated_boxes(library):
    stacked = make_scene(RECT, [("cabinet", None, (1.0, 1.0), 0.0, (1, 1, 1)),
                                ("cabinet", None, (1.0, 1.0), 0.3, (1, 1, 1), 1.0)])
    assert geometry(stacked, library).n_obj == 0  # resting on top: touching only
    # Two diamonds (45°) whose corners just meet: no overlap; pushed in by 1 cm: overlap.
    half_diag = math.sqrt(0.5)
    for shift, expected in ((0.0, 0), (0.01, 1)):
        scene = make_scene(RECT, [("cabinet", None, (1.0, 1.5), math.pi / 4, (1, 1, 1)),
                                  ("cabinet", None, (1.0 + 2 * half_diag - shift, 1.5), math.pi / 4,
                                   (1, 1, 1))])
        assert geometry(scene, library).n_obj == expected


def test_chair_tucked_under_a_table_does_not_collide(library):
    table = library.model("dining_table-01")
    chair = library.model("chair-01")
    tz = 1.5
    # The chair faces the table (yaw π), its seat slid under the top between the legs.
    seat_z = tz + table.size[2] / 2 - 0.25 + chair.size[2] / 2
    scene = make_scene(RECT, [("dining_table", "dining_table-01", (2.0, tz), 0.0, table.size),
                              ("chair", "chair-01", (2.0, seat_z), math.pi, chair.size)])
    g = geometry(scene, library)
    assert g.n_obj == 0
    # As plain boxes they would collide.
    boxes = make_scene(RECT, [("dining_table", None, (2.0, tz), 0.0, table.size),
                              ("chair", None, (2.0, seat_z), math.pi, chair.size)])
    assert geometry(boxes, library).n_obj == 1
    # Pushed sideways into a table leg, the chair collides.
    leg_x = 2.0 + table.size[0] / 2 - 0.1
    scene = make_scene(RECT, [("dining_table", "dining_table-01", (2.0, tz), 0.0, table.size),
                              ("chair", "chair-01", (leg_x, seat_z), math.pi, chair.size)])
    assert geometry(scene, library).n_obj == 1


def test_wall_collisions(library):
    inside = make_scene(RECT, [("cabinet", None, (0.5, 0.5), 0.0, (1, 1, 1))])  # touches two walls
    assert geometry(inside, library).n_wall == 0
    through = make_scene(RECT, [("cabinet", None, (0.45, 0.5), 0.0, (1, 1, 1))])
    g = geometry(through, library)
    assert (g.n_wall, g.collision) == (1, 3)
    barely = make_scene(RECT, [("cabinet", None, (0.5 - 5e-5, 0.5), 0.0, (1, 1, 1))])
    assert geometry(barely, library).n_wall == 0  # 5e-5 m² outside: within tolerance
    notch = make_scene(L_SHAPE, [("cabinet", None, (2.5, 2.5), 0.0, (1, 1, 1))])  # in the L's notch
    assert geometry(notch, library).n_wall == 1
    corner = make_scene(L_SHAPE, [("cabinet", None, (1.5, 2.5), 0.0, (1, 1, 1))])  # against the inner corner
    assert geometry(corner, library).n_wall == 0


def test_iou_score_by_hand(library):
    scene = make_scene(RECT, [("cabinet", None, (1.0, 1.0), 0.0, (1, 1, 1)),
                              ("cabinet", None, (1.5, 1.0), 0.0, (1, 1, 1))])
    # Each part overlaps the other by half: IoU = 0.5 / 1.5.
    assert geometry(scene, library).iou() == pytest.approx(1 / 3)


def test_incremental_moves_match_a_fresh_computation(library):
    rng = np.random.default_rng(0)
    scene = make_scene(L_SHAPE, [("dresser", "dresser-02", (1.0, 1.0), 0.3, (1.2, 0.8, 0.55)),
                                 ("desk", "desk-02", (3.0, 1.0), -1.0, (1.2, 0.75, 0.6)),
                                 ("chair", "chair-01", (1.0, 3.0), 2.0, (0.45, 0.9, 0.5)),
                                 ("wardrobe", "wardrobe-02", (4.0, 1.5), 3.0, (1.5, 2.1, 0.66))])
    g = geometry(scene, library, "random")
    objects = list(scene.objects)
    for _ in range(60):
        i = int(rng.integers(len(objects)))
        dx, dz = rng.choice([-0.1, 0.1]), rng.choice([-0.1, 0.1])
        g.move(i, dx, dz)
        x, y, z = objects[i].position
        objects[i] = type(objects[i])(objects[i].id, objects[i].category, (x + dx, y, z + dz),
                                      objects[i].yaw, objects[i].size, objects[i].asset)
    fresh = geometry(type(scene)(scene.id, scene.room_type, scene.room, tuple(objects)), library, "random")
    assert (g.n_obj, g.n_wall) == (fresh.n_obj, fresh.n_wall)
    assert g.free_area == pytest.approx(fresh.free_area)
    assert g.iou() == pytest.approx(fresh.iou())
    assert (g.counts == fresh.counts).all()


def test_copies_are_independent(library):
    scene = make_scene(RECT, [("cabinet", None, (1.0, 1.0), 0.0, (1, 1, 1)),
                              ("cabinet", None, (2.5, 1.0), 0.0, (1, 1, 1))])
    g = geometry(scene, library)
    twin = g.copy()
    twin.move(1, -0.6, 0.0)
    assert (twin.n_obj, g.n_obj) == (1, 0)
    assert g.layout.obj_pos[1, 0] == 2.5


def test_legal_moves_forbid_new_wall_collisions(library):
    scene = make_scene(RECT, [("cabinet", None, (0.55, 1.5), 0.0, (1, 1, 1)),
                              ("cabinet", None, (0.35, 0.5), 0.0, (0.8, 1, 0.8)),
                              ("cabinet", None, (3.45, 2.45), 0.0, (1, 1, 1))])
    legal = geometry(scene, library).legal_moves(0.1)
    assert legal[0].tolist() == [True, False, True, True]  # −x would cross the wall
    assert legal[1].all()  # already through a wall: may move anywhere
    assert legal[2].tolist() == [False, True, False, True]


def test_other_library_model_in_a_scene():
    from tests.conftest import FIXTURES

    lib = AssetLibrary(FIXTURES / "partnet_mobility")
    scene = make_scene(RECT, [("cabinet", "8101", (1.0, 1.0), 0.0, (1.0, 0.8, 0.65))])
    g = geometry(scene, lib)
    assert g.n_obj == 0 and len(g.layout.parts) == 4
