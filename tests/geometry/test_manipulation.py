import math

import numpy as np
import pytest

from haisor_bench.geometry import ADULT, BODIES, Layout, handle_point, kinematic_trials, opening_normal, standing_pose
from tests.conftest import make_scene

BIG = [(0, 0), (6, 0), (6, 6), (0, 6)]


def trials(scene, library):
    layout = Layout(scene, library.parts)
    return {(layout.object_ids[t.object_index], layout.parts[t.part_index].link): t
            for t in kinematic_trials(layout)}


def test_handle_rules(library):
    drawer = [p for p in library.model("nightstand-01").parts if p.joint is not None][0]
    h = handle_point(drawer)
    assert h == pytest.approx([drawer.center[0], drawer.center[1], drawer.center[2] + drawer.extent[2] / 2])
    assert opening_normal(drawer) == pytest.approx([0, 0, 1])
    door = [p for p in library.model("wardrobe-04").parts if p.joint is not None][0]
    assert door.joint.direction == pytest.approx((0, 1, 0))  # hinged on the right edge
    h = handle_point(door)
    assert h[0] == pytest.approx(door.center[0] - door.extent[0] / 2 + 0.05)  # in from the free (left) edge
    assert h[2] == pytest.approx(door.center[2] + door.extent[2] / 2)  # on the front face
    root, facing = standing_pose(h, opening_normal(door))
    assert root == pytest.approx([h[0], h[2] + 0.5]) and facing == pytest.approx(-math.pi / 2)


def test_free_drawers_and_doors_open_fully(library):
    scene = make_scene(BIG, [("dresser", "dresser-01", (1.5, 1.0), 0.0, (0.8, 0.85, 0.506)),
                             ("wardrobe", "wardrobe-02", (4.0, 1.0), 0.0, (1.5, 2.1, 0.656)),
                             ("cabinet", "cabinet-04", (3.0, 4.5), math.pi, (1.0, 0.8, 0.506))])
    result = trials(scene, library)
    assert len(result) == 4 + 3 + 4
    # The wardrobe's middle door turns about the middle: walking round with it, the person
    # meets the wardrobe's other door at 65° and holds on for HAND_TURN more. (The humanoid
    # side-steps there and opens it fully: a known disagreement of the proxy.)
    middle = result.pop(("wardrobe_1", "link_1"))
    assert middle.stand_ok and 0.7 <= middle.p < 0.95
    assert all(t.stand_ok and t.p >= 0.95 for t in result.values())
    assert sum(t.p == 1.0 for t in result.values()) >= 9


def test_part_facing_a_wall_cannot_be_stood_at(library):
    # The dresser's front 0.25 m from the wall at z = 6: nobody fits in between.
    depth = 0.506
    scene = make_scene(BIG, [("dresser", "dresser-01", (2.0, 6 - 0.25 - depth / 2), math.pi * 0,
                              (0.8, 0.85, depth))])
    result = trials(scene, library)
    assert result and all(not t.stand_ok and t.p == 0.0 for t in result.values())


def test_obstacle_in_front_of_a_drawer_caps_it(library):
    depth = 0.506
    front = 2.0 + depth / 2
    # A tall 0.6 m wide board, 0.15 m in front of the top drawer, beside where a person
    # stands, so that they can stand but the drawer runs into it.
    model = library.model("dresser-01")
    top = max((p for p in model.parts if p.joint is not None), key=lambda p: p.center[1])
    scene = make_scene(BIG, [("dresser", "dresser-01", (2.0, 2.0), 0.0, (0.8, 0.85, depth)),
                             ("shelf", None, (2.0, front + 0.15 + 0.05), 0.0, (0.6, 1.5, 0.1))])
    result = trials(scene, library)
    drawer = result[("dresser_0", top.link)]
    # Either the board blocks the person or stops the drawer after 0.15 of 0.34 m.
    assert drawer.p < 0.45
    assert all(t.p < 0.45 for t in result.values())


def test_door_swinging_into_a_neighbour(library):
    # A cabinet right beside the wardrobe's right-hinged door stops it part way.
    scene = make_scene(BIG, [("wardrobe", "wardrobe-04", (2.0, 1.0), 0.0, (0.6, 1.9, 0.606)),
                             ("cabinet", None, (2.6, 1.7), 0.0, (0.4, 1.0, 0.4))])
    (door,) = trials(scene, library).values()
    assert door.stand_ok and 0.0 < door.p < 1.0


def test_a_handle_behind_a_wall_cannot_be_taken(library):
    # The dresser pushed 0.28 m through the wall at z = 0: its drawer fronts face the room
    # from 3 cm behind the wall; the person stands in the room, the handles are in the wall.
    scene = make_scene(BIG, [("dresser", "dresser-01", (3.0, -0.28), 0.0, (0.8, 0.85, 0.506))])
    result = trials(scene, library)
    assert len(result) == 4
    assert all(t.stand_ok and t.p == 0.0 and t.reason == "cannot reach the handle" for t in result.values())


def test_a_door_stops_about_where_the_person_walking_its_arc_is_stopped(library, monkeypatch):
    # The wardrobe's door is hinged at its right edge, 0.1 m from the wall at x = 6: the
    # person walking round with the handle meets the wall part way. Held still, the hand
    # turns with the door by HAND_TURN at most; with no limit the door would go on.
    from haisor_bench.geometry import manipulation

    scene = make_scene(BIG, [("wardrobe", "wardrobe-04", (5.6, 1.0), 0.0, (0.6, 1.9, 0.606))])
    (door,) = trials(scene, library).values()
    layout = Layout(scene, library.parts)
    k = door.part_index
    part = layout.parts[k]
    rot, pos, _, _ = manipulation.part_world_frame(layout, k)
    stance = next(s for s in manipulation.grasp_stances(*manipulation.part_world_frame(layout, k)[2:])
                  if manipulation.footprint_clear(layout, *s, k))
    qs = np.linspace(part.joint.closed, part.joint.opened, manipulation.PATH_SAMPLES + 1)
    stuck = next(q for q in qs if not manipulation.footprint_clear(
        layout, *manipulation.body_plan(part, rot, pos, *stance, q), k))
    opened = door.p * part.joint.travel
    step = part.joint.travel / manipulation.PATH_SAMPLES
    assert stuck - step <= opened <= stuck + manipulation.HAND_TURN + step
    monkeypatch.setattr(manipulation, "HAND_TURN", math.inf)
    (unlimited,) = trials(scene, library).values()
    assert unlimited.p > door.p


def pole_in_a_door_arc(library, degrees: float, radius: float, width: float = 0.03):
    """cabinet-01 with an obstacle ``width`` across on its left door's arc, ``degrees``
    open and ``radius`` of the door's width out from the hinge."""
    model = library.model("cabinet-01")
    door = model.parts[0]
    rot, t = door.joint.motion(math.radians(degrees))
    front = door.center[2] + door.extent[2] / 2
    at = rot @ np.array([door.joint.origin[0] + door.extent[0] * radius, door.center[1], front]) + t
    return make_scene(BIG, [("cabinet", "cabinet-01", (3.0, 3.0), 0.0, model.size),
                            ("shelf", None, (3.0 + at[0], 3.0 + at[2]), 0.0, (width, 1.5, width))])


def test_the_person_steps_round_a_thin_pole_but_not_round_furniture(library):
    # The pole 75° round the door's arc, 0.8 of its width out: the person walking the arc
    # meets it at once. They step round it, and the door stops where it meets the pole
    # (the arc allows 75° of 110°, less the door's thickness); a 0.5 m cabinet there
    # stops them where they meet it, and the door soon after.
    pole = trials(pole_in_a_door_arc(library, 75, 0.8), library)[("cabinet_0", "link_0")]
    assert 0.55 <= pole.p <= 75 / 110
    cabinet = trials(pole_in_a_door_arc(library, 75, 0.8, width=0.5), library)[("cabinet_0", "link_0")]
    assert cabinet.p < 0.2


def test_a_neighbour_in_no_path_changes_nothing(library):
    base = [("nightstand", "nightstand-03", (1.0, 1.0), 0.0, (0.42, 0.62, 0.436)),
            ("wardrobe", "wardrobe-04", (3.0, 1.0), 0.0, (0.6, 1.9, 0.606))]
    before = trials(make_scene(BIG, base), library)
    after = trials(make_scene(BIG, base + [("sofa", None, (4.5, 4.5), 1.0, (2.0, 0.8, 0.9))]), library)
    assert {k: (t.stand_ok, t.p) for k, t in before.items()} == \
           {k: (t.stand_ok, t.p) for k, t in after.items()}


def test_lid_turning_about_a_horizontal_axis(library):
    # The storage ottoman's lid lifts about its back edge; as its front edge rises and
    # passes over the hinge it goes out of the reach of a person standing in front, so
    # even a free lid opens only part way. A shelf just above the ottoman stops it sooner.
    free = make_scene(BIG, [("ottoman", "ottoman-02", (3.0, 3.0), 0.7, (0.8, 0.45, 0.52))])
    (lid,) = trials(free, library).values()
    assert lid.stand_ok and lid.p >= 0.4
    low = make_scene(BIG, [("ottoman", "ottoman-02", (3.0, 3.0), 0.7, (0.8, 0.45, 0.52)),
                           ("shelf", None, (3.0, 3.0), 0.7, (0.8, 0.2, 0.52), 0.75)])
    (blocked,) = trials(low, library).values()
    assert 0.0 < blocked.p < lid.p


def test_turning_the_scene_keeps_the_outcome(library):
    for yaw in np.linspace(-math.pi, math.pi, 7):
        scene = make_scene(BIG, [("dresser", "dresser-01", (3.0, 3.0), yaw, (0.8, 0.85, 0.506)),
                                 ("cabinet", None, (3.0 + 0.55 * math.sin(yaw), 3.0 + 0.55 * math.cos(yaw)),
                                  yaw, (0.8, 1.0, 0.2))])
        ps = sorted(t.p for t in trials(scene, library).values())
        assert ps == pytest.approx(sorted(t.p for t in trials(make_scene(BIG, [
            ("dresser", "dresser-01", (3.0, 3.0), 0.0, (0.8, 0.85, 0.506)),
            ("cabinet", None, (3.0, 3.55), 0.0, (0.8, 1.0, 0.2))]), library).values()), abs=0.03)


def test_the_vectorised_proxy_gives_the_outcomes_of_the_sample_by_sample_reference(library):
    from benchmarks.kinematic_reference import reference_trials
    from haisor_bench.generators import make_source

    checked = 0
    for source in ("designer", "perturbed:designer", "atiss"):
        generator = make_source(source, library)
        for room in ("bedroom", "livingroom"):
            for index in range(3):
                layout = Layout(generator.scene(room, 31, index), library.parts)
                fast = kinematic_trials(layout)
                assert [(t.part_index, t.stand_ok, t.p, t.reason) for t in fast] == \
                    [(t.part_index, t.stand_ok, t.p, t.reason) for t in reference_trials(layout)]
                # A copy moved and moved back shares the cached paths and gives the same.
                twin = layout.copy()
                twin.translate(0, 0.1, 0.0)
                twin.translate(0, -0.1, 0.0)
                assert twin.path_cache is layout.path_cache
                assert [t.p for t in kinematic_trials(twin)] == pytest.approx([t.p for t in fast], abs=1e-12)
                checked += len(fast)
    for degrees in (45, 75, 90):  # the person steps round a thin pole
        layout = Layout(pole_in_a_door_arc(library, degrees, 0.8), library.parts)
        assert [(t.p, t.reason) for t in kinematic_trials(layout)] == \
            [(t.p, t.reason) for t in reference_trials(layout)]
    assert checked > 50


def test_kept_trials_equal_fresh_ones_along_random_walks(library):
    """The trial cache keys a part's trial by the objects within its reach and the body:
    along random walks of moves (objects pushed into and out of each other's reach) every
    kept trial is the one computed afresh, for the adult and the wheelchair alike."""
    from haisor_bench.generators import make_source
    from haisor_bench.geometry.manipulation import PATH_SAMPLES, _trial, openable

    rng = np.random.default_rng(5)
    reused = 0
    for source in ("designer", "atiss"):
        for room in ("bedroom", "livingroom"):
            layout = Layout(make_source(source, library).scene(room, 7, 0), library.parts)
            for _ in range(60):
                kept = len(layout.trial_cache)
                i = int(rng.integers(layout.n_objects))
                dx, dz = rng.choice([-0.3, -0.2, -0.1, 0.1, 0.2, 0.3], size=2)
                layout.translate(i, float(dx), float(dz))
                for body in (ADULT, BODIES["wheelchair"]):  # one cache, kept apart by body
                    cached = kinematic_trials(layout, body=body)
                    fresh = [_trial(layout, k, part, PATH_SAMPLES, body) for k, part in enumerate(layout.parts)
                             if openable(part)]
                    assert [(t.part_index, t.stand_ok, t.p, t.reason) for t in cached] == \
                        [(t.part_index, t.stand_ok, t.p, t.reason) for t in fresh]
                    reused += kept + len(cached) - len(layout.trial_cache)
                    kept = len(layout.trial_cache)
    assert reused > 100  # most moves leave most parts' neighbourhoods as they were
