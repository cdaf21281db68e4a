"""The geometry against an independent shapely implementation of the same definitions,
on random rectangular and L-shaped rooms with arbitrary yaws, touching objects and
objects through walls; and the invariances the definitions imply."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from benchmarks import shapely_reference as ref
from haisor_bench.geometry import SceneGeometry
from haisor_bench.scene import Object, Room, Scene
from tests.conftest import L_SHAPE, RECT

ASSETS = [("dresser", "dresser-02"), ("chair", "chair-01"), ("dining_table", "dining_table-01"),
          ("cabinet", None), ("desk", "desk-02"), ("wardrobe", "wardrobe-04"), ("sofa", "sofa-04"),
          ("nightstand", "nightstand-02")]
ROOMS = {"rect": RECT, "L": L_SHAPE}


@st.composite
def scenes(draw):
    floor = ROOMS[draw(st.sampled_from(sorted(ROOMS)))]
    n = draw(st.integers(1, 7))
    objects = []
    for k in range(n):
        category, asset = draw(st.sampled_from(ASSETS))
        size = (draw(st.floats(0.3, 1.6)), draw(st.floats(0.3, 2.0)), draw(st.floats(0.3, 1.2)))
        yaw = draw(st.sampled_from([0.0, math.pi / 2, math.pi]) | st.floats(-math.pi, math.pi))
        x, z = draw(st.floats(-0.3, 5.3)), draw(st.floats(-0.3, 4.3))
        if k and draw(st.booleans()):
            # Touch the previous object exactly: same yaw, side by side.
            prev = objects[-1]
            yaw = prev.yaw
            offset = (prev.size[0] + size[0]) / 2
            x = prev.position[0] + offset * math.cos(yaw)
            z = prev.position[2] - offset * math.sin(yaw)
            asset = None
        objects.append(Object(f"o{k}", category, (x, 0.0, z), yaw, size, asset))
    return Scene("h", "bedroom", Room(tuple(map(tuple, floor))), tuple(objects))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes())
def test_collision_counts_equal_the_reference(library, scene):
    g = SceneGeometry.from_scene(scene, library.parts, "center", 0)
    assert (g.n_wall, g.n_obj) == ref.collisions(scene, library)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes(), st.sampled_from(["center", "random"]), st.integers(0, 3))
def test_free_space_matches_the_reference(library, scene, sampling, seed):
    g = SceneGeometry.from_scene(scene, library.parts, sampling, seed)
    area, ratio = ref.free_space(scene, library, sampling, seed)
    assert g.free_area == pytest.approx(area, abs=0.02 * scene.room.area)
    assert g.free_space == pytest.approx(ratio, abs=0.02)


def _transformed(scene, angle, shift):
    c, s = math.cos(angle), math.sin(angle)

    def turn(x, z):
        return x * c + z * s + shift[0], -x * s + z * c + shift[1]

    floor = tuple(turn(x, z) for x, z in scene.room.floor)
    objects = tuple(Object(o.id, o.category, (*turn(o.position[0], o.position[2])[:1], o.position[1],
                                              turn(o.position[0], o.position[2])[1]),
                           o.yaw + angle, o.size, o.asset) for o in scene.objects)
    return Scene(scene.id, scene.room_type, Room(floor), objects)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes(), st.floats(-math.pi, math.pi), st.tuples(st.floats(-20, 20), st.floats(-20, 20)))
def test_moving_the_whole_scene_changes_no_collision(library, scene, angle, shift):
    base = SceneGeometry.from_scene(scene, library.parts, "center", 0)
    moved = SceneGeometry.from_scene(_transformed(scene, angle, shift), library.parts, "center", 0)
    assert (moved.n_wall, moved.n_obj) == (base.n_wall, base.n_obj)
    assert moved.iou() == pytest.approx(base.iou(), abs=1e-9)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes(), st.integers(0, 3), st.tuples(st.integers(-20, 20), st.integers(-20, 20)))
def test_shifts_and_quarter_turns_keep_the_free_space(library, scene, quarters, shift):
    """The definition samples a grid over the floor's bounding box and tests the person
    at world yaw 0 and π/2, so free space is invariant under shifts and quarter turns
    (the cells map onto each other), not under other rotations."""
    base = SceneGeometry.from_scene(scene, library.parts, "center", 0)
    moved = SceneGeometry.from_scene(_transformed(scene, quarters * math.pi / 2, shift),
                                     library.parts, "center", 0)
    assert moved.free_space == pytest.approx(base.free_space, abs=2.0 / 900)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes(), st.integers(0, 5))
def test_free_area_never_grows_when_an_object_is_added(library, scene, seed):
    rng = np.random.default_rng(seed)
    extra = Object("extra", "cabinet", (float(rng.uniform(0, 5)), 0.0, float(rng.uniform(0, 4))),
                   float(rng.uniform(-3, 3)), (float(rng.uniform(0.2, 1.5)), 1.0, float(rng.uniform(0.2, 1.0))))
    before = SceneGeometry.from_scene(scene, library.parts, "random", seed).free_area
    more = Scene(scene.id, scene.room_type, scene.room, scene.objects + (extra,))
    assert SceneGeometry.from_scene(more, library.parts, "random", seed).free_area <= before + 1e-12


@settings(max_examples=40, deadline=None)
@given(st.floats(0.2, 2.0), st.floats(0.2, 2.0), st.floats(0.2, 2.0), st.floats(-math.pi, math.pi))
def test_touching_boxes_never_collide(library, w1, w2, d, yaw):
    offset = (w1 + w2) / 2
    objects = (Object("a", "cabinet", (10.0, 0.0, 10.0), yaw, (w1, 1.0, d)),
               Object("b", "cabinet", (10.0 + offset * math.cos(yaw), 0.0, 10.0 - offset * math.sin(yaw)),
                      yaw, (w2, 1.0, d)))
    room = Room(((0.0, 0.0), (20.0, 0.0), (20.0, 20.0), (0.0, 20.0)))
    g = SceneGeometry.from_scene(Scene("t", "bedroom", room, objects), library.parts, "center", 0)
    assert g.n_obj == 0
