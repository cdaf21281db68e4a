"""Where a person stands and grasps to open a part, and the kinematic manipulation proxy.

The rules of paper §5.1 live here, for both this fast proxy and the physics trial:

- The handle of a slider is the middle of its front face; the handle of a hinge is on its
  front face at the edge opposite the axis (``handle_point``).
- The person stands 0.5 m in front of the handle, facing it, or turned sideways where
  square on they do not fit (as the free-space rule lets a person walk sideways)
  (``standing_pose``).
- Opening moves the part from its closed state to its opened limit; the hand follows the
  handle along the part's path (an arc for hinges, a segment for sliders). The person
  keeps their facing and stays where they are while the handle is within arm's reach
  (0.3–0.7 m, horizontally), stepping back or after it otherwise (``follow_handle``).

The proxy samples that path and reports, per part, whether the person can stand at the
start (footprint inside the floor, clear of furniture) and the fraction of travel before
the part hits another object or leaves the floor, or the person walks into furniture or
a wall.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from haisor_bench.geometry.collision import VOLUME_TOLERANCE, WALL_TOLERANCE
from haisor_bench.geometry.freespace import HUMAN_DEPTH, HUMAN_HEIGHT, HUMAN_WIDTH
from haisor_bench.geometry.kernels import (
    box_overlap_volume, clip_area, ellipse_hits_convex, ellipse_inside_polygon, polygon_area,
)
from haisor_bench.geometry.layout import Layout
from haisor_bench.scene.model import Part
from haisor_bench.spatial import quat_to_matrix, yaw_matrix

STAND_DISTANCE = 0.5  # m from the handle to the person's root (§5.1)
REACH = (0.2, 0.7)  # m, horizontal handle distance a person pulls from without stepping
PATH_SAMPLES = 40  # samples of the opening path after the closed state


def openable(part: Part) -> bool:
    """Parts the manipulation metric scores: hinges and sliders with a finite travel."""
    j = part.joint
    return j is not None and not j.continuous and j.travel > 0


def opening_normal(part: Part) -> np.ndarray:
    """Outward unit normal, in the object frame, of the face a person pulls: the box face
    toward which the part starts to move."""
    j = part.joint
    center = np.asarray(part.center)
    d = np.asarray(j.direction) * (1.0 if j.opened >= j.closed else -1.0)
    v = d if j.type == "slider" else np.cross(d, center - np.asarray(j.origin))
    rot = yaw_matrix(part.yaw)
    local = rot.T @ v
    k = int(np.argmax(np.abs(local)))
    n = np.zeros(3)
    n[k] = np.sign(local[k]) or 1.0
    return rot @ n


def handle_point(part: Part) -> np.ndarray:
    """The grasp point in the object frame, closed state: the middle of the pulled face
    for a slider; for a hinge the point of that face farthest from the axis, at the
    middle of the edge there."""
    j = part.joint
    rot = yaw_matrix(part.yaw)
    center = np.asarray(part.center)
    half = np.asarray(part.extent) / 2
    n_local = rot.T @ opening_normal(part)
    k = int(np.argmax(np.abs(n_local)))
    face = np.zeros(3)
    face[k] = np.sign(n_local[k]) * half[k]
    if j.type == "hinge":
        axis_local = rot.T @ np.asarray(j.direction)
        others = [m for m in range(3) if m != k]
        m = min(others, key=lambda a: abs(axis_local[a]))
        best = None
        for sign in (-1.0, 1.0):
            candidate = face.copy()
            candidate[m] = sign * half[m]
            point = center + rot @ candidate
            r = point - np.asarray(j.origin)
            dist = np.linalg.norm(r - np.dot(r, j.direction) * np.asarray(j.direction))
            if best is None or dist > best[0]:
                best = (dist, candidate)
        face = best[1]
    return center + rot @ face


def standing_pose(handle: np.ndarray, normal: np.ndarray) -> tuple[np.ndarray, float]:
    """(x, z) of the person's root and the direction (angle in the x–z plane) they face,
    for a handle and the outward normal of the pulled face (object or world frame alike).
    A face pointing up or down (a lid) is approached from the front (+z)."""
    horizontal = np.array([normal[0], normal[2]])
    length = np.linalg.norm(horizontal)
    horizontal = horizontal / length if length > 0.5 else np.array([0.0, 1.0])
    root = np.array([handle[0], handle[2]]) + STAND_DISTANCE * horizontal
    return root, float(np.arctan2(-horizontal[1], -horizontal[0]))


def follow_handle(root: np.ndarray, handle_xz: np.ndarray) -> np.ndarray:
    """The person's next root when the handle has moved to ``handle_xz``: the nearest
    point to ``root`` from which the handle is within reach."""
    v = handle_xz - root
    d = float(np.linalg.norm(v))
    lo, hi = REACH
    if d > hi:
        return root + v * (d - hi) / d
    if 0 < d < lo:
        return root - v * (lo - d) / d
    return root


@dataclass(frozen=True)
class PartTrial:
    object_index: int
    part_index: int  # row in the layout
    stand_ok: bool
    p: float


def kinematic_trials(layout: Layout, samples: int = PATH_SAMPLES) -> list[PartTrial]:
    """The kinematic proxy for every openable part of the layout."""
    trials = []
    for k, part in enumerate(layout.parts):
        if openable(part):
            trials.append(_trial(layout, k, part, samples))
    return trials


def _trial(layout: Layout, k: int, part: Part, samples: int) -> PartTrial:
    i = int(layout.part_owner[k])
    j = part.joint
    obj_rot = yaw_matrix(layout.obj_yaw[i])
    obj_pos = layout.obj_pos[i]
    handle0, normal0 = handle_point(part), opening_normal(part)
    qs = j.closed + (j.opened - j.closed) * np.arange(samples + 1) / samples
    polys = np.zeros((samples + 1, 8, 2))
    n_vertices = np.zeros(samples + 1, dtype=np.int64)
    heights = np.zeros((samples + 1, 2))
    human = np.zeros((samples + 1, 2))
    facing = np.zeros(samples + 1)
    half = np.asarray(part.extent) / 2
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
    root, angle = standing_pose(obj_rot @ handle0 + obj_pos, obj_rot @ normal0)
    facing[:] = angle
    for s, q in enumerate(qs):
        rot, t = j.motion(q)
        center, _, quat = part.box_at(q)
        world = (corners @ (obj_rot @ quat_to_matrix(quat)).T) + obj_rot @ center + obj_pos
        hull = _convex_hull(world[:, [0, 2]])
        polys[s, : len(hull)] = hull
        n_vertices[s] = len(hull)
        heights[s] = world[:, 1].min(), world[:, 1].max()
        handle = obj_rot @ (rot @ handle0 + t) + obj_pos
        root = follow_handle(root, handle[[0, 2]])
        human[s] = root
    # Facing the part, the person's long axis (shoulders) runs across that direction.
    blocked = _first_blocked(polys, n_vertices, heights, human, facing + np.pi / 2,
                             HUMAN_WIDTH / 2, HUMAN_DEPTH / 2, layout.part_poly, layout.part_y,
                             layout.part_owner, k, i, layout.floor, VOLUME_TOLERANCE,
                             WALL_TOLERANCE, HUMAN_HEIGHT)
    if blocked == 0:
        return PartTrial(i, k, False, 0.0)
    return PartTrial(i, k, True, (blocked - 1) / samples if blocked <= samples else 1.0)


def _convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise convex hull (monotone chain) of a few points."""
    pts = np.unique(np.round(points, 12), axis=0)
    if len(pts) <= 2:
        return pts

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2:
                (ax, az), (bx, bz) = out[-1] - out[-2], p - out[-2]
                if ax * bz - az * bx > 0:
                    break
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(pts[::-1])
    return np.array(lower[:-1] + upper[:-1])


@njit(cache=True)
def _first_blocked(polys, n_vertices, heights, human, axis_angle, a, b, part_poly, part_y,
                   owner, moving, moving_owner, floor, vol_tol, wall_tol, max_bottom):
    """Index of the first path sample where the person or the part is blocked
    (len(polys) when none is). Sample 0 checks only the person: can they stand there.
    The person fits when their footprint, square on or turned a quarter, is inside the
    floor and clear of every part but the one they hold."""
    n_parts = part_poly.shape[0]
    nf = floor.shape[0]
    for s in range(polys.shape[0]):
        hx, hz = human[s, 0], human[s, 1]
        fits = False
        for turn in range(2):
            angle = axis_angle[s] + turn * 0.5 * np.pi
            c, sn = np.cos(angle), np.sin(angle)
            if not ellipse_inside_polygon(hx, hz, a, b, c, sn, floor, nf):
                continue
            clear = True
            for p in range(n_parts):
                if p != moving and part_y[p, 0] < max_bottom:
                    if ellipse_hits_convex(hx, hz, a, b, c, sn, part_poly[p], 4):
                        clear = False
                        break
            if clear:
                fits = True
                break
        if not fits:
            return s
        if s == 0:
            continue
        nv = n_vertices[s]
        poly = polys[s, :nv]
        area = abs(polygon_area(poly, nv))
        if area - clip_area(floor, nf, poly, nv) > wall_tol:
            return s
        for p in range(n_parts):
            if owner[p] == moving_owner:
                continue
            v = box_overlap_volume(poly, nv, heights[s, 0], heights[s, 1],
                                   part_poly[p], 4, part_y[p, 0], part_y[p, 1])
            if v > vol_tol:
                return s
    return polys.shape[0]


