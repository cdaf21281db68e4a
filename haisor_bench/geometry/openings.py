"""Doors and windows against the furniture (a scene's ``openings``).

- **Clearance** (SceneEval's opening clearance): in front of every opening a box as wide
  as the opening, as high as it (from the sill for a window) and reaching into the room by
  the door's width or 1.0 m, whichever is more (a window: 0.5 m). An opening is blocked when
  a part intrudes its box by more than the collision tolerance; its occluded fraction is the
  share of the opening's face covered by the projections of the parts inside the box.
- **Swing**: a door that swings in sweeps the quarter disc of radius its width about its
  hinge, from its closed leaf along the wall to the leaf square to it; a part in that sector
  (up to the door's height) blocks the swing.
- **Entrance**: a person enters by a door and stands on the free-space grid's cells whose
  point lies within one person's width in front of it. The free floor they can reach is
  the union of the 8-connected components of valid cells that hold such a cell.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy import ndimage

from haisor_bench.exact import sin_cos
from haisor_bench.geometry.collision import VOLUME_TOLERANCE
from haisor_bench.geometry.body import ADULT
from haisor_bench.geometry.freespace import EIGHT_CONNECTED, Grid
from haisor_bench.geometry.kernels import box_overlap_volume
from haisor_bench.geometry.layout import Layout
from haisor_bench.geometry.manipulation import openable, part_world_frame, standing_pose
from haisor_bench.scene.model import Opening, Room, signed_area

DOOR_MIN_DEPTH = 1.0  # m a door's clearance box reaches into the room at least (SceneEval)
WINDOW_DEPTH = 0.5  # m a window's clearance box reaches into the room (SceneEval)
ENTRY_DEPTH = ADULT.width  # m in front of a door where a person entering stands
SWING_ARC_POINTS = 16  # vertices on the arc of a door's swing sector


@dataclass(frozen=True)
class OpeningState:
    """One opening against the furniture."""

    id: str
    kind: str
    blocked: bool
    """A part intrudes the opening's clearance box."""
    occluded: float
    """Share of the opening's face behind the parts inside its clearance box, in [0, 1]."""
    swing_blocked: bool | None
    """A part stands in the door's swing sector; None for windows and doors that do not
    swing into the room."""


def clearance_prism(opening: Opening, room: Room) -> tuple[np.ndarray, tuple[float, float]]:
    """The clearance box: its counter-clockwise footprint (4, 2) and its (bottom, top)."""
    start, end, inward = opening.span(room)
    depth = max(opening.width, DOOR_MIN_DEPTH) if opening.kind == "door" else WINDOW_DEPTH
    footprint = np.array([start, end, end + depth * inward, start + depth * inward])
    return footprint, (opening.sill, opening.sill + opening.height)


def swing_sector(opening: Opening, room: Room) -> np.ndarray | None:
    """The counter-clockwise polygon of a door's swing into the room, or None when it has no
    leaf that turns into the room."""
    if opening.kind != "door" or opening.swing != "in":
        return None
    start, end, inward = opening.span(room)
    hinge, free = (start, end) if opening.hinge == "start" else (end, start)
    closed = (free - hinge) / opening.width
    angles = np.linspace(0.0, math.pi / 2, SWING_ARC_POINTS)
    sin, cos = sin_cos(angles)
    arc = hinge + opening.width * (cos[:, None] * closed + sin[:, None] * inward)
    sector = np.vstack([hinge, arc])
    return sector if signed_area(sector) > 0 else sector[::-1].copy()


def opening_states(layout: Layout, room: Room, openings: tuple[Opening, ...]) -> list[OpeningState]:
    """Every opening's clearance, occlusion and swing against the layout's parts (movable
    parts closed)."""
    out = []
    for opening in openings:
        footprint, (y0, y1) = clearance_prism(opening, room)
        volumes = prism_volumes(footprint, y0, y1, layout.part_poly, layout.part_y)
        inside = np.flatnonzero(volumes > VOLUME_TOLERANCE)
        sector = swing_sector(opening, room)
        swing = None
        if sector is not None:
            swept = prism_volumes(sector, 0.0, opening.height, layout.part_poly, layout.part_y)
            swing = bool((swept > VOLUME_TOLERANCE).any())
        out.append(OpeningState(opening.id, opening.kind, bool(len(inside)),
                                _occluded(opening, room, footprint, layout, inside), swing))
    return out


def _occluded(opening: Opening, room: Room, footprint: np.ndarray, layout: Layout, parts: np.ndarray) -> float:
    """The union of the parts' projections onto the opening's face (each part clipped to the
    clearance box first) over the face's area: exact, on the grid of the rectangles' edges."""
    if not len(parts):
        return 0.0
    start, end, inward = opening.span(room)
    along = (end - start) / opening.width
    depth = float((footprint[2] - footprint[1]) @ inward)
    rects = []
    for k in parts:
        rel = layout.part_poly[k] - start
        u = _strip_extent(rel @ along, rel @ inward, depth)
        y0, y1 = max(layout.part_y[k, 0], opening.sill), min(layout.part_y[k, 1], opening.sill + opening.height)
        if u is not None and y1 > y0:
            rects.append((max(u[0], 0.0), min(u[1], opening.width), y0, y1))
    if not rects:
        return 0.0
    r = np.array(rects)
    us, ys = np.unique(r[:, :2]), np.unique(r[:, 2:])
    cu, cy = (us[:-1] + us[1:]) / 2, (ys[:-1] + ys[1:]) / 2
    covered = ((r[:, 0, None] <= cu) & (cu <= r[:, 1, None]))[:, :, None] & \
        ((r[:, 2, None] <= cy) & (cy <= r[:, 3, None]))[:, None, :]
    area = (covered.any(axis=0) * np.outer(np.diff(us), np.diff(ys))).sum()
    return float(min(1.0, area / (opening.width * opening.height)))


def _strip_extent(u: np.ndarray, v: np.ndarray, depth: float) -> tuple[float, float] | None:
    """The u-range of the convex polygon (u, v) within 0 ≤ v ≤ depth: its vertices there
    and its edges' crossings of the strip's two lines. Clamping this range to the opening's
    width gives the range of the polygon clipped to the clearance box, as both are convex."""
    candidates = [u[(v >= 0) & (v <= depth)]]
    u2, v2 = np.roll(u, -1), np.roll(v, -1)
    for line in (0.0, depth):
        crosses = (v - line) * (v2 - line) < 0
        t = (line - v[crosses]) / (v2[crosses] - v[crosses])
        candidates.append(u[crosses] + t * (u2[crosses] - u[crosses]))
    inside = np.concatenate(candidates)
    return (float(inside.min()), float(inside.max())) if len(inside) else None


def prism_volumes(footprint: np.ndarray, y0: float, y1: float, part_poly: np.ndarray,
                  part_y: np.ndarray) -> np.ndarray:
    """(parts,) intersection volumes of every part box with a vertical prism of convex
    counter-clockwise ``footprint`` between heights y0 and y1."""
    return _prism_volumes(np.ascontiguousarray(footprint, dtype=float), float(y0), float(y1), part_poly, part_y)


@njit(cache=True)
def _prism_volumes(footprint, y0, y1, part_poly, part_y):
    n = part_poly.shape[0]
    out = np.zeros(n)
    lo_x, hi_x = footprint[:, 0].min(), footprint[:, 0].max()
    lo_z, hi_z = footprint[:, 1].min(), footprint[:, 1].max()
    for k in range(n):
        p = part_poly[k]
        if p[:, 0].max() <= lo_x or p[:, 0].min() >= hi_x or p[:, 1].max() <= lo_z or p[:, 1].min() >= hi_z:
            continue
        out[k] = box_overlap_volume(footprint, footprint.shape[0], y0, y1, p, 4, part_y[k, 0], part_y[k, 1])
    return out


def entrance_cells(grid: Grid, room: Room, openings: tuple[Opening, ...]) -> np.ndarray:
    """(draws, cells, cells) the grid cells whose point lies within ``ENTRY_DEPTH`` in front
    of a door."""
    return in_entrance(grid.points, room, openings)


def in_entrance(points: np.ndarray, room: Room, openings: tuple[Opening, ...]) -> np.ndarray:
    """(...,) whether each (x, z) point of ``points`` (..., 2) lies within ``ENTRY_DEPTH``
    in front of a door."""
    out = np.zeros(points.shape[:-1], dtype=bool)
    for opening in openings:
        if opening.kind != "door":
            continue
        start, end, inward = opening.span(room)
        along = (end - start) / opening.width
        rel = points - start
        u, v = rel @ along, rel @ inward
        out |= (u >= 0) & (u <= opening.width) & (v >= 0) & (v <= ENTRY_DEPTH)
    return out


def entrance_component(valid: np.ndarray, entry: np.ndarray) -> np.ndarray:
    """The valid cells 8-connected to a valid entry cell, draw by draw: (draws, cells, cells)."""
    out = np.zeros_like(valid)
    for d, (draw_valid, draw_entry) in enumerate(zip(valid, entry)):
        labels, _ = ndimage.label(draw_valid, structure=EIGHT_CONNECTED)
        reached = np.unique(labels[draw_entry & draw_valid])
        out[d] = np.isin(labels, reached[reached > 0])
    return out


def reached_objects(layout: Layout, grid: Grid, component: np.ndarray) -> tuple[float, int]:
    """(objects with an openable part whose standing point the entrance reaches, the mean
    over the draws of ``component`` (draws, cells, cells); objects with an openable part). A
    standing point is reached when its cell or one of the 8 around it is in the draw's
    component: an invalid cell under the point only means the grid's sample in it is
    blocked, and a person walks into it from a reached neighbour."""
    n = component.shape[1]
    reached: dict[int, np.ndarray] = {}  # per object, the draws that reach it
    for k, part in enumerate(layout.parts):
        if not openable(part):
            continue
        i = int(layout.part_owner[k])
        object_reached = reached.setdefault(i, np.zeros(len(component), dtype=bool))
        _, _, handle, normal = part_world_frame(layout, k)
        root, _ = standing_pose(handle, normal)
        ci = int(math.floor((root[0] - grid.x0) / grid.dx))
        cj = int(math.floor((root[1] - grid.z0) / grid.dz))
        if -1 <= ci <= n and -1 <= cj <= n:
            object_reached |= component[:, max(ci - 1, 0):ci + 2, max(cj - 1, 0):cj + 2].any(axis=(1, 2))
    return float(sum(r.mean() for r in reached.values())), len(reached)

