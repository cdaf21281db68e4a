"""Where a person can walk in a house: the rooms' free-space grids joined across the doors.

Each room keeps its own grid (``geometry.freespace``, for the body): its cells where the
body's footprint fits, 8-connected within the room. A door joins the regions of the two
rooms it opens onto that hold a cell within ``ENTRY_DEPTH`` in front of it, on each side
(``geometry.openings.in_entrance``); a door with no such cell on one side joins nothing (a
wardrobe across it). The person comes in by the entrance: what they can walk to is the
union of the regions joined to an entrance region. A body that needs room to turn (the
wheelchair) keeps only the joined regions where its turning circle fits somewhere, as in a
room.

A functional front is where a person stands to use a piece: ``STAND_DISTANCE`` in front of
the middle of the front face of every bed, sofa, desk, wardrobe and dresser, and the
standing point of every movable part (``manipulation.standing_pose``). It is reached when
its cell or one of the 8 around it is walkable from the entrance (the rule of a room's
entrance reach). Every figure is the mean over the grids' draws.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from haisor_bench.geometry.freespace import EIGHT_CONNECTED
from haisor_bench.geometry.manipulation import STAND_DISTANCE, openable, part_world_frame, standing_pose
from haisor_bench.geometry.openings import in_entrance
from haisor_bench.geometry.state import SceneGeometry
from haisor_bench.scene.categories import CATEGORIES
from haisor_bench.scene.house import OUTSIDE, House, door_opening
from haisor_bench.spatial import yaw_matrix

FRONT_CATEGORIES = ("double_bed", "single_bed", "sofa", "desk", "wardrobe", "dresser")
"""The pieces whose front a person must reach to use them (besides every movable part)."""


@dataclass(frozen=True)
class Front:
    """One place a person must stand to use a piece."""

    room: str
    object: str
    part: str | None
    """The movable part's link, or None for the piece's own front."""
    point: tuple[float, float]
    reached: float
    """Share of the draws in which it is walkable from the entrance."""


@dataclass(frozen=True)
class HouseReach:
    walkable: dict[str, np.ndarray]
    """Per room, (draws, cells, cells): the cells walkable from the entrance."""
    fronts: list[Front]
    rooms_reached: dict[str, float]
    """Per room, the share of draws in which a person from the entrance can step in (a
    walkable cell in front of one of its doors, on its side; for the entrance's room, in
    front of the entrance)."""

    @property
    def entrance_reach(self) -> float | None:
        """The mean reached share of the fronts (None in a house without any)."""
        return float(np.mean([f.reached for f in self.fronts])) if self.fronts else None


def house_reach(house: House, geometries: dict[str, SceneGeometry]) -> HouseReach:
    """The walkable region from the entrance, the fronts and the rooms it reaches, for the
    rooms' ``geometries`` (one per room id, of the scenes ``house.room_scene`` gives)."""
    ids = [room.id for room in house.rooms]
    standing = {r: geometries[r].standing_cells() for r in ids}
    turning = {r: geometries[r].turning_cells() for r in ids}
    draws = next(iter(standing.values())).shape[0]
    entries = {}  # (door id, room id) -> (draws, cells, cells) entry cells on that side
    for door in house.doors:
        for room_id in door.rooms:
            if room_id != OUTSIDE:
                scene = house.room_scene(room_id)
                entries[door.id, room_id] = in_entrance(geometries[room_id].grid.points, scene.room,
                                                        (door_opening(door, scene),))
    walkable = {r: np.zeros_like(standing[r]) for r in ids}
    stepped_in = {r: np.zeros(draws, dtype=bool) for r in ids}
    for d in range(draws):
        labels, offset = {}, 0
        for r in ids:
            lab, n = ndimage.label(standing[r][d], structure=EIGHT_CONNECTED)
            labels[r] = np.where(lab > 0, lab + offset, 0)
            offset += n
        parent = np.arange(offset + 1)

        def root(x: int) -> int:
            while parent[x] != x:
                parent[x] = parent[parent[x]]
                x = parent[x]
            return x

        def side(door, room_id) -> np.ndarray:
            held = np.unique(labels[room_id][entries[door.id, room_id][d]])
            return held[held > 0]

        start = []
        for door in house.doors:
            sides = [side(door, r) for r in door.rooms if r != OUTSIDE]
            if door.entrance:
                start += list(sides[0])
            elif all(len(s) for s in sides):
                joined = np.concatenate(sides)
                for x in joined[1:]:
                    parent[root(int(x))] = root(int(joined[0]))
        roots = np.array([root(x) for x in range(offset + 1)])
        reached = np.zeros(offset + 1, dtype=bool)
        if start:
            reached[roots[np.array(start)]] = True
        reached = reached[roots]
        reached[0] = False
        if any(t is not None for t in turning.values()):  # keep the joined regions with room to turn
            turns = np.zeros(offset + 1, dtype=bool)
            for r in ids:
                if turning[r] is not None:
                    turns[roots[labels[r][turning[r][d] & standing[r][d]]]] = True
            reached &= turns[roots]
        for r in ids:
            walkable[r][d] = reached[labels[r]]
            stepped_in[r][d] = any(walkable[r][d][entries[door.id, r][d]].any() for door in house.doors_of(r))
    fronts = [Front(r, obj, part, point, front_reached(walkable[r], geometries[r], point))
              for r in ids for obj, part, point in functional_fronts(geometries[r])]
    return HouseReach(walkable, fronts, {r: float(stepped_in[r].mean()) for r in ids})


def functional_fronts(geo: SceneGeometry) -> list[tuple[str, str | None, tuple[float, float]]]:
    """(object id, part link or None, standing point (x, z)) of every functional front of a room."""
    lay = geo.layout
    out = []
    for i, category in enumerate(lay.obj_category):
        if CATEGORIES[category] in FRONT_CATEGORIES:
            depth = float(lay.obj_size[i, 2])
            x, _, z = yaw_matrix(float(lay.obj_yaw[i])) @ np.array([0.0, 0.0, depth / 2 + STAND_DISTANCE])
            out.append((lay.object_ids[i], None, (float(lay.obj_pos[i, 0] + x), float(lay.obj_pos[i, 2] + z))))
    for k, part in enumerate(lay.parts):
        if openable(part):
            _, _, handle, normal = part_world_frame(lay, k)
            root, _ = standing_pose(handle, normal)
            out.append((lay.object_ids[int(lay.part_owner[k])], part.link, (float(root[0]), float(root[1]))))
    return out


def front_reached(walkable: np.ndarray, geo: SceneGeometry, point: tuple[float, float]) -> float:
    """The share of draws in which ``point``'s cell or one around it is in ``walkable``."""
    grid, n = geo.grid, walkable.shape[1]
    ci = int(math.floor((point[0] - grid.x0) / grid.dx))
    cj = int(math.floor((point[1] - grid.z0) / grid.dz))
    if not (-1 <= ci <= n and -1 <= cj <= n):
        return 0.0
    return float(walkable[:, max(ci - 1, 0):ci + 2, max(cj - 1, 0):cj + 2].any(axis=(1, 2)).mean())
