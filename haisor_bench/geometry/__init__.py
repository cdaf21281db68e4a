"""Geometry of scenes: collisions, free space, wall distances, the scene graph and the
kinematic manipulation proxy. Everything works on a ``Layout`` (world-frame part arrays);
``SceneGeometry`` keeps collisions and free space current as objects move."""

from haisor_bench.geometry.body import ADULT, BODIES, Body, BodyName, body_named, measured_manipulation
from haisor_bench.geometry.collision import VOLUME_TOLERANCE, WALL_TOLERANCE, prism_overlap
from haisor_bench.geometry.freespace import FREE_SPACE_SAMPLING, FreeSpaceSampling
from haisor_bench.geometry.graph import GraphBuilder, SceneGraph, proximity_edges
from haisor_bench.geometry.layout import Layout
from haisor_bench.geometry.manipulation import (
    STAND_DISTANCE, PartTrial, body_plan, footprint_clear, grasp_stances, handle_point, kinematic_trials, openable,
    opening_normal, part_world_frame, stand_facing, standing_pose,
)
from haisor_bench.geometry.state import DIRECTION_NAMES, MOVE_DIRECTIONS, SceneGeometry
from haisor_bench.geometry.walls import wall_distances

__all__ = [
    "ADULT", "BODIES", "BodyName", "DIRECTION_NAMES", "FREE_SPACE_SAMPLING", "MOVE_DIRECTIONS", "STAND_DISTANCE",
    "VOLUME_TOLERANCE", "WALL_TOLERANCE", "Body", "FreeSpaceSampling", "GraphBuilder", "Layout", "PartTrial",
    "SceneGeometry", "SceneGraph", "body_named", "measured_manipulation", "handle_point", "kinematic_trials",
    "body_plan", "footprint_clear",
    "grasp_stances", "openable", "opening_normal",
    "part_world_frame", "prism_overlap", "proximity_edges", "stand_facing", "standing_pose",
    "wall_distances",
]
