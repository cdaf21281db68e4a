"""Object–wall distances by ray casting (paper §4.3, Fig. 3)."""

from __future__ import annotations

import numpy as np

from haisor_bench.geometry.layout import Layout

RAYS_PER_FACE = 10  # §4.3
# Ray directions, in the order of the action space's move directions: +x, −x, +z, −z.
RAY_DIRECTIONS = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])


def wall_distances(layout: Layout) -> np.ndarray:
    """(N, 4) distance from each object's axis-aligned box to the walls in +x, −x, +z, −z.

    On each face of the box (the bounding box of its parts' footprints) 10 points are
    spaced evenly along the face, centred on it; a ray leaves each point outward, and the
    shortest hit is the distance. A ray that starts outside the floor (the object is
    through a wall) counts as distance 0; a ray that hits nothing (not possible from inside
    a closed floor) as the floor's diagonal.
    """
    n = layout.n_objects
    if n == 0:
        return np.zeros((0, 4))
    lo, hi = _object_boxes(layout)
    t = (np.arange(RAYS_PER_FACE) + 0.5) / RAYS_PER_FACE
    zs = lo[:, 1, None] + t * (hi[:, 1] - lo[:, 1])[:, None]  # (N, R) along faces ⟂ x
    xs = lo[:, 0, None] + t * (hi[:, 0] - lo[:, 0])[:, None]
    origins = np.stack([
        np.stack([np.broadcast_to(hi[:, 0, None], zs.shape), zs], -1),
        np.stack([np.broadcast_to(lo[:, 0, None], zs.shape), zs], -1),
        np.stack([xs, np.broadcast_to(hi[:, 1, None], xs.shape)], -1),
        np.stack([xs, np.broadcast_to(lo[:, 1, None], xs.shape)], -1),
    ], axis=1)  # (N, 4, R, 2)
    dirs = np.broadcast_to(RAY_DIRECTIONS[None, :, None, :], origins.shape)
    hits = ray_hit_distance(origins.reshape(-1, 2), dirs.reshape(-1, 2), layout.floor)
    inside = points_in_polygon(origins.reshape(-1, 2), layout.floor)
    span = layout.floor.max(axis=0) - layout.floor.min(axis=0)
    hits = np.where(inside, np.minimum(hits, np.hypot(*span)), 0.0)
    return hits.reshape(n, 4, RAYS_PER_FACE).min(axis=2)


def _object_boxes(layout: Layout) -> tuple[np.ndarray, np.ndarray]:
    starts = layout.part_start[:-1]
    poly = layout.part_poly
    lo = np.minimum.reduceat(poly.min(axis=1), starts, axis=0)
    hi = np.maximum.reduceat(poly.max(axis=1), starts, axis=0)
    return lo, hi


def ray_hit_distance(origins: np.ndarray, dirs: np.ndarray, floor: np.ndarray) -> np.ndarray:
    """(R,) distance along unit ``dirs`` from ``origins`` to the nearest floor edge (inf
    when none is hit)."""
    a = floor
    e = np.roll(floor, -1, axis=0) - floor  # (V, 2)
    w = a[None, :, :] - origins[:, None, :]  # (R, V, 2)
    denom = dirs[:, None, 0] * e[None, :, 1] - dirs[:, None, 1] * e[None, :, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[..., 0] * e[None, :, 1] - w[..., 1] * e[None, :, 0]) / denom
        u = (w[..., 0] * dirs[:, None, 1] - w[..., 1] * dirs[:, None, 0]) / denom
    ok = (np.abs(denom) > 1e-12) & (t >= 0) & (u >= 0) & (u <= 1)
    return np.where(ok, t, np.inf).min(axis=1)


def points_in_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Crossing-number test for many points (points on an edge may fall either way)."""
    x, z = points[:, 0, None], points[:, 1, None]
    xi, zi = polygon[None, :, 0], polygon[None, :, 1]
    xj, zj = np.roll(polygon, 1, axis=0)[None, :, 0], np.roll(polygon, 1, axis=0)[None, :, 1]
    crosses = (zi > z) != (zj > z)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = xi + (z - zi) * (xj - xi) / (zj - zi)
    return (np.count_nonzero(crosses & (x < x_cross), axis=1) % 2) == 1
