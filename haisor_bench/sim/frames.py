"""The one place where the benchmark's y-up world meets SAPIEN's z-up world.

Ours: x right, y up, z toward the viewer of a top-down view. SAPIEN: x, y on the floor,
z up. A point (x, y, z) of ours is (x, −z, y) in SAPIEN: a quarter turn about x, so yaw θ
about our +y is yaw θ about SAPIEN's +z.
"""

from __future__ import annotations

import numpy as np
import sapien

from haisor_bench import exact
from haisor_bench.spatial import matrix_to_quat

Y_UP_TO_Z_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def to_sapien(rotation: np.ndarray | None = None, translation=(0.0, 0.0, 0.0)) -> sapien.Pose:
    """A pose of ours (rotation matrix, translation) as a SAPIEN pose."""
    rot = np.eye(3) if rotation is None else np.asarray(rotation, float)
    p = exact.matmul(Y_UP_TO_Z_UP, np.asarray(translation, float))
    q = matrix_to_quat(exact.matmul(exact.matmul(Y_UP_TO_Z_UP, rot), Y_UP_TO_Z_UP.T))
    return sapien.Pose(p.astype(np.float32), q.astype(np.float32))


def points_to_sapien(points: np.ndarray) -> np.ndarray:
    return exact.matmul(np.asarray(points, float), Y_UP_TO_Z_UP.T)


def points_from_sapien(points: np.ndarray) -> np.ndarray:
    return exact.matmul(np.asarray(points, float), Y_UP_TO_Z_UP)
