"""Fitting the yaw-only oriented boxes that represent parts (rotation about +y only, so
that collisions can be computed exactly as polygon intersection × vertical overlap)."""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from haisor_bench.spatial import rotate_xz

MIN_EXTENT = 1e-3  # metres: a flat sheet of mesh still gets a box with volume
AXIS_ALIGNED_SLACK = 1.01  # keep the unrotated box unless a rotated one is >1% smaller


def fit_yaw_box(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Smallest-footprint box rotated about +y that contains ``points`` (N, 3).

    The footprint is the minimum-area rectangle of the points' (x, z) convex hull; the
    axis-aligned rectangle wins ties so that furniture modelled along the axes keeps
    axis-aligned parts. Returns (center, extent, yaw) with yaw in (-π/4, π/4].
    """
    xz = points[:, [0, 2]]
    y_lo, y_hi = points[:, 1].min(), points[:, 1].max()
    yaw = 0.0
    best = _rect_area(xz, 0.0)
    for angle in _hull_edge_angles(xz):
        area = _rect_area(xz, angle)
        if area * AXIS_ALIGNED_SLACK < best:
            best, yaw = area, angle
    local = rotate_xz(xz, -yaw)
    lo, hi = local.min(axis=0), local.max(axis=0)
    center_xz = rotate_xz((lo + hi) / 2.0, yaw)
    extent = np.maximum([hi[0] - lo[0], y_hi - y_lo, hi[1] - lo[1]], MIN_EXTENT)
    return np.array([center_xz[0], (y_lo + y_hi) / 2.0, center_xz[1]]), extent, float(yaw)


def _rect_area(xz: np.ndarray, yaw: float) -> float:
    local = rotate_xz(xz, -yaw)
    span = local.max(axis=0) - local.min(axis=0)
    return float(max(span[0], MIN_EXTENT) * max(span[1], MIN_EXTENT))


def _hull_edge_angles(xz: np.ndarray) -> np.ndarray:
    """Yaw angles in (-π/4, π/4] that align a box side with each convex-hull edge."""
    try:
        hull = xz[ConvexHull(xz).vertices]
    except (QhullError, ValueError):
        return np.zeros(0)
    edges = np.roll(hull, -1, axis=0) - hull
    # A box side along (x, z) direction (cos a, sin a) has yaw -a in our convention.
    angles = -np.arctan2(edges[:, 1], edges[:, 0])
    angles = np.mod(angles + np.pi / 4, np.pi / 2) - np.pi / 4
    return np.unique(np.round(angles, 9))
