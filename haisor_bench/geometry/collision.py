"""Collisions (DESIGN.md, paper §7.3): ``N_obj`` object pairs whose parts intersect by more
than 1e-5 m³, ``N_wall`` objects with a part footprint outside the floor by more than
1e-4 m², ``collision = 3·N_wall + N_obj``; and the reward's IoU score (paper §5.2 (1))."""

from __future__ import annotations

import numpy as np
from numba import njit

from haisor_bench.geometry.kernels import box_overlap_volume, clip_area, polygon_area

VOLUME_TOLERANCE = 1e-5  # m³: a smaller overlap is not a collision
WALL_TOLERANCE = 1e-4  # m²: footprint area that may stick out of the floor
WALL_WEIGHT = 3  # N_coll = 3·N_wall + N_obj (§7.3)


@njit(cache=True)
def pair_volumes(rows, poly, part_y, center, radius, owner, inter):
    """Fill ``inter[a, b]`` (both ways) with the intersection volume of part ``a`` in
    ``rows`` and every part ``b`` of another object. A bounding-circle test skips pairs
    that cannot meet."""
    n = poly.shape[0]
    for k in range(rows.shape[0]):
        a = rows[k]
        for b in range(n):
            if owner[a] == owner[b]:
                continue
            dx = center[a, 0] - center[b, 0]
            dz = center[a, 2] - center[b, 2]
            reach = radius[a] + radius[b]
            v = 0.0
            if dx * dx + dz * dz < reach * reach:
                v = box_overlap_volume(poly[a], 4, part_y[a, 0], part_y[a, 1],
                                       poly[b], 4, part_y[b, 0], part_y[b, 1])
            inter[a, b] = v
            inter[b, a] = v


@njit(cache=True)
def outside_areas(rows, poly, floor, out):
    """Footprint area of each part in ``rows`` outside the floor polygon."""
    nf = floor.shape[0]
    for k in range(rows.shape[0]):
        a = rows[k]
        area = abs(polygon_area(poly[a], 4))
        out[a] = max(0.0, area - clip_area(floor, nf, poly[a], 4))


@njit(cache=True)
def moved_outside(part_start, poly, floor, shifts):
    """(N, M): for every object and every shift (dx, dz) of ``shifts`` (M, 2), the largest
    footprint area of its parts outside the floor once shifted."""
    nf = floor.shape[0]
    n_obj = part_start.shape[0] - 1
    out = np.zeros((n_obj, shifts.shape[0]))
    shifted = np.empty((4, 2))
    for i in range(n_obj):
        for m in range(shifts.shape[0]):
            worst = 0.0
            for a in range(part_start[i], part_start[i + 1]):
                for c in range(4):
                    shifted[c, 0] = poly[a, c, 0] + shifts[m, 0]
                    shifted[c, 1] = poly[a, c, 1] + shifts[m, 1]
                area = abs(polygon_area(shifted, 4))
                worst = max(worst, area - clip_area(floor, nf, shifted, 4))
            out[i, m] = worst
    return out


def prism_overlap(poly_a: np.ndarray, ya: tuple[float, float], poly_b: np.ndarray,
                  yb: tuple[float, float]) -> float:
    """Intersection volume of two vertical prisms with convex counter-clockwise
    footprints ``poly`` (n, 2) between heights ``y`` (bottom, top)."""
    a = np.ascontiguousarray(poly_a, dtype=float)
    b = np.ascontiguousarray(poly_b, dtype=float)
    return float(box_overlap_volume(a, len(a), ya[0], ya[1], b, len(b), yb[0], yb[1]))


def object_pair_reduce(inter: np.ndarray, part_start: np.ndarray, ufunc: np.ufunc) -> np.ndarray:
    """(N, N) the part-pair intersection volumes of each object pair reduced by ``ufunc``
    (``np.maximum``: the largest; ``np.add``: the total)."""
    if inter.size == 0:
        return np.zeros((len(part_start) - 1,) * 2)
    starts = part_start[:-1]
    return ufunc.reduceat(ufunc.reduceat(inter, starts, axis=0), starts, axis=1)


def object_pair_max(inter: np.ndarray, part_start: np.ndarray) -> np.ndarray:
    """(N, N) largest part-pair intersection volume of each object pair."""
    return object_pair_reduce(inter, part_start, np.maximum)


def count_object_collisions(inter: np.ndarray, part_start: np.ndarray) -> int:
    pairs = object_pair_max(inter, part_start) > VOLUME_TOLERANCE
    return int(np.count_nonzero(np.triu(pairs, k=1)))


def colliding_pairs(inter: np.ndarray, part_start: np.ndarray) -> list[tuple[int, int]]:
    pairs = np.triu(object_pair_max(inter, part_start) > VOLUME_TOLERANCE, k=1)
    return [(int(i), int(j)) for i, j in zip(*np.nonzero(pairs))]


def wall_colliding(outside: np.ndarray, part_start: np.ndarray) -> np.ndarray:
    """(N,) whether each object has a part outside the floor by more than the tolerance."""
    if outside.size == 0:
        return np.zeros(len(part_start) - 1, dtype=bool)
    return np.maximum.reduceat(outside, part_start[:-1]) > WALL_TOLERANCE


def iou_score(inter: np.ndarray, volume: np.ndarray) -> float:
    """Mean over parts of each part's summed IoU with the parts of other objects
    (paper §5.2 (1), before the −80 weight)."""
    if inter.size == 0:
        return 0.0
    union = volume[:, None] + volume[None, :] - inter
    return float(np.mean(np.sum(inter / union, axis=1)))
