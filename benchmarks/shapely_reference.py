"""A plain shapely implementation of the collision and free-space definitions of
DESIGN.md, written independently of ``haisor_bench.geometry``: the reference that
``bench_geometry.py`` times and that the tests compare against."""

from __future__ import annotations

import hashlib
import math
from collections import deque

import numpy as np
from shapely import affinity
from shapely.geometry import Point, Polygon

VOLUME_TOLERANCE = 1e-5
WALL_TOLERANCE = 1e-4
CELLS = 30
HUMAN_A, HUMAN_B = 0.75 / 2, 0.55 / 2
HUMAN_HEIGHT = 1.8
DRAWS = 8  # draws of the points averaged


def world_parts(scene, library):
    """[(object index, shapely footprint, y bottom, y top)] of every part."""
    out = []
    for i, obj in enumerate(scene.objects):
        c, s = math.cos(obj.yaw), math.sin(obj.yaw)
        for part in library.parts(obj):
            pc, pyaw = part.center, part.yaw + obj.yaw
            cx = obj.position[0] + pc[0] * c + pc[2] * s
            cz = obj.position[2] - pc[0] * s + pc[2] * c
            w, h, d = part.extent
            rect = Polygon([(-w / 2, -d / 2), (w / 2, -d / 2), (w / 2, d / 2), (-w / 2, d / 2)])
            # shapely rotates counter-clockwise in (x, z); our yaw turns x toward -z.
            rect = affinity.rotate(rect, -pyaw, origin=(0, 0), use_radians=True)
            rect = affinity.translate(rect, cx, cz)
            y = obj.position[1] + pc[1]
            out.append((i, rect, y - h / 2, y + h / 2))
    return out


def collisions(scene, library):
    """(n_wall, n_obj)."""
    parts = world_parts(scene, library)
    floor = Polygon(scene.room.floor)
    walls = {i for i, poly, _, _ in parts if poly.difference(floor).area > WALL_TOLERANCE}
    pairs = set()
    for a in range(len(parts)):
        ia, pa, ya0, ya1 = parts[a]
        for b in range(a + 1, len(parts)):
            ib, pb, yb0, yb1 = parts[b]
            if ia == ib or (min(ia, ib), max(ia, ib)) in pairs:
                continue
            dy = min(ya1, yb1) - max(ya0, yb0)
            if dy > 0 and pa.intersection(pb).area * dy > VOLUME_TOLERANCE:
                pairs.add((min(ia, ib), max(ia, ib)))
    return len(walls), len(pairs)


def free_space(scene, library, sampling="random", seed=None, draws=DRAWS):
    """(free area in m², free-space ratio): the largest component's area averaged over
    ``draws`` draws of the points (seeded by the floor's vertices to the millimetre unless
    ``seed`` is given), or of the cell centres."""
    floor = Polygon(scene.room.floor)
    x0, z0, x1, z1 = floor.bounds
    dx, dz = (x1 - x0) / CELLS, (z1 - z0) / CELLS
    if sampling == "center":
        offsets = np.full((1, CELLS, CELLS, 2), 0.5)
    else:
        if seed is None:
            vertices = np.round(np.asarray(scene.room.floor, dtype=float), 3) + 0.0
            seed = int.from_bytes(hashlib.sha256(vertices.astype("<f8").tobytes()).digest()[:8], "little")
        offsets = np.random.default_rng(seed).random((draws, CELLS, CELLS, 2))
    blockers = [poly for _, poly, y0, _ in world_parts(scene, library) if y0 < HUMAN_HEIGHT]
    area = np.mean([_largest_component(floor, blockers, draw, x0, z0, dx, dz) for draw in offsets]) * dx * dz
    available = floor.area - sum(o.size[0] * o.size[2] for o in scene.objects)
    return area, (area / available if available > 1e-9 else 0.0)


def _largest_component(floor, blockers, offsets, x0, z0, dx, dz) -> int:
    """Cells of the largest 8-connected component of valid cells for one draw of points."""
    circle = Point(0, 0).buffer(1.0, quad_segs=32)
    shapes = [affinity.scale(circle, HUMAN_A, HUMAN_B), affinity.scale(circle, HUMAN_B, HUMAN_A)]
    valid = np.zeros((CELLS, CELLS), dtype=bool)
    for i in range(CELLS):
        for j in range(CELLS):
            px = x0 + (i + offsets[i, j, 0]) * dx
            pz = z0 + (j + offsets[i, j, 1]) * dz
            if not floor.contains(Point(px, pz)):
                continue
            for shape in shapes:
                body = affinity.translate(shape, px, pz)
                if floor.covers(body) and not any(body.intersects(b) and body.intersection(b).area > 0
                                                  for b in blockers):
                    valid[i, j] = True
                    break
    best = 0
    seen = np.zeros_like(valid)
    for i in range(CELLS):
        for j in range(CELLS):
            if valid[i, j] and not seen[i, j]:
                size, queue = 0, deque([(i, j)])
                seen[i, j] = True
                while queue:
                    a, b = queue.popleft()
                    size += 1
                    for da in (-1, 0, 1):
                        for db in (-1, 0, 1):
                            na, nb = a + da, b + db
                            if 0 <= na < CELLS and 0 <= nb < CELLS and valid[na, nb] and not seen[na, nb]:
                                seen[na, nb] = True
                                queue.append((na, nb))
                best = max(best, size)
    return best
