import math

import numpy as np
import pytest
import sapien

from haisor_bench.sim.frames import points_from_sapien, points_to_sapien, to_sapien
from haisor_bench.sim.humanoid import Humanoid
from haisor_bench.sim.world import build_world
from haisor_bench.spatial import yaw_matrix
from tests.conftest import L_SHAPE, make_scene


def test_the_frame_conversion():
    p = np.array([1.0, 2.0, 3.0])
    assert points_to_sapien(p) == pytest.approx([1.0, -3.0, 2.0])  # y up → z up
    assert points_from_sapien(points_to_sapien(p)) == pytest.approx(p)
    pose = to_sapien(yaw_matrix(0.7), (1.0, 0.0, 2.0))
    # A yaw about our +y is the same yaw about SAPIEN's +z.
    assert pose.q == pytest.approx([math.cos(0.35), 0, 0, math.sin(0.35)], abs=1e-6)
    assert pose.p == pytest.approx([1.0, -2.0, 0.0])


def _shape_points(link):
    pts = []
    for shape in link.collision_shapes:
        t = (link.entity_pose * shape.local_pose).to_transformation_matrix()
        pts.append(shape.get_vertices() * shape.scale @ t[:3, :3].T + t[:3, 3])
    return points_from_sapien(np.concatenate(pts))


def test_furniture_stands_where_the_scene_puts_it(library):
    scene = make_scene(L_SHAPE, [("dresser", "dresser-02", (1.0, 1.0), 0.6, (1.0, 0.7, 0.5)),
                                 ("cabinet", None, (3.5, 1.0), 0.0, (0.5, 1.0, 0.5))])
    world = build_world(scene, library)
    world.scene.step()
    art = world.articulations[0]
    points = np.concatenate([_shape_points(link) for link in art.links if link.collision_shapes])
    local = (points - [1.0, 0.0, 1.0]) @ yaw_matrix(0.6)  # back into the object frame
    assert local.min(axis=0) == pytest.approx([-0.5, 0.0, -0.25], abs=2e-3)
    assert local.max(axis=0) == pytest.approx([0.5, 0.7, 0.25], abs=2e-3)
    # Sliders keep their travel, stretched with the object (0.36 m modelled at depth 0.536).
    limits = np.concatenate([j.limit for j in art.active_joints])
    assert limits[:, 1] == pytest.approx(0.36 * 0.5 / 0.536, rel=1e-3)
    assert all(j.friction > 0 and j.damping > 0 for j in art.active_joints)
    assert len(world.static_bodies) == 1 + len(scene.room.floor) + 1  # ground, walls, the box


def test_the_humanoid(library):
    scene = sapien.Scene([sapien.physx.PhysxCpuSystem()])
    humanoid = Humanoid(scene)
    names = humanoid.joint_names
    assert names[:4] == ["base_x_joint", "base_y_joint", "base_yaw_joint", "base_lift_joint"]
    assert humanoid.limits[3].tolist() == pytest.approx([-0.55, 0.0])
    assert humanoid.link_names[humanoid.tcp] == "right_tcp_link"
    (footprint,) = humanoid.footprint.collision_shapes
    v = footprint.get_vertices()
    assert np.ptp(v[:, 0]) == pytest.approx(0.55, abs=0.01) and np.ptp(v[:, 1]) == pytest.approx(0.75, abs=0.01)
    q = humanoid.home(1.0, 2.0, 0.5)
    hand = humanoid.tcp_pose(q).p
    assert np.hypot(hand[0] - 1.0, hand[1] - 2.0) < 0.3  # arms at the sides


def test_closed_furniture_sleeps_until_touched_and_the_trials_part_stays_awake(library):
    from haisor_bench.generators import make_source
    from haisor_bench.sim.world import build_world

    scene = make_source("designer", library).scene("bedroom", 0, 0)
    world = build_world(scene, library)
    links = [link for art in world.articulations.values() for link in art.links]
    assert all(link.sleeping for link in links)
    part = next(iter(world.parts.values()))
    part.articulation.set_qpos(np.full(part.articulation.dof, 0.05))
    world.keep_awake(part.articulation)
    world.close_all()
    assert np.all(part.articulation.qpos == 0)
    assert not any(link.sleeping for link in part.articulation.links)
    assert all(link.sleeping for art in world.articulations.values() if art is not part.articulation
               for link in art.links)
