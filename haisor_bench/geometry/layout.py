"""A scene's parts as world-frame arrays, ready for vectorised geometry."""

from __future__ import annotations

import copy

import numpy as np

from haisor_bench.scene.categories import CATEGORY_INDEX
from haisor_bench.scene.model import Joint, Scene
from haisor_bench.spatial import rotate_xz

_UNIT_CORNERS = np.array([[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]])


class Layout:
    """The part boxes of every object of a scene, in the world frame.

    Parts of object ``i`` are rows ``part_start[i]:part_start[i + 1]``. Movable parts are
    in their closed state. ``translate`` moves one object and refreshes only its rows.

    Args:
        scene: the scene.
        parts_of: returns the parts (object frame) of an object, e.g.
            ``AssetLibrary.parts``.
    """

    def __init__(self, scene: Scene, parts_of):
        self.floor = np.ascontiguousarray(scene.room.vertices, dtype=float)
        self.floor_area = scene.room.area
        objs = scene.objects
        self.object_ids = [o.id for o in objs]
        self.obj_pos = np.array([o.position for o in objs], dtype=float).reshape(-1, 3)
        self.obj_yaw = np.array([o.yaw for o in objs], dtype=float)
        self.obj_size = np.array([o.size for o in objs], dtype=float).reshape(-1, 3)
        self.obj_category = np.array([CATEGORY_INDEX[o.category] for o in objs], dtype=np.int64)
        parts = [parts_of(o) for o in objs]
        self.part_start = np.concatenate([[0], np.cumsum([len(p) for p in parts])]).astype(np.int64)
        flat = [p for ps in parts for p in ps]
        self.parts = flat
        self.part_owner = np.repeat(np.arange(len(objs)), [len(p) for p in parts]).astype(np.int64)
        self.part_local_center = np.array([p.center for p in flat], dtype=float).reshape(-1, 3)
        self.part_local_yaw = np.array([p.yaw for p in flat], dtype=float)
        self.part_extent = np.array([p.extent for p in flat], dtype=float).reshape(-1, 3)
        self.part_joint: list[Joint | None] = [p.joint for p in flat]
        self.part_movable = np.array([p.movable for p in flat], dtype=bool)
        self.part_volume = np.prod(self.part_extent, axis=1)
        self.part_radius = 0.5 * np.hypot(self.part_extent[:, 0], self.part_extent[:, 2])
        n = len(flat)
        self.part_center = np.zeros((n, 3))
        self.part_yaw = np.zeros(n)
        self.part_poly = np.zeros((n, 4, 2))
        self.part_y = np.zeros((n, 2))
        self._refresh(slice(0, n), self.part_owner)
        self.path_cache: dict = {}
        """Opening paths of movable parts by (part, yaw): shared with copies, as moves
        only translate (``geometry.manipulation``)."""
        self.trial_cache: dict = {}
        """Kinematic trials by the positions of the objects within a part's reach, shared
        with copies likewise: a search meets the same neighbourhoods again and again."""

    @property
    def n_objects(self) -> int:
        return len(self.object_ids)

    def parts_of(self, i: int) -> slice:
        return slice(int(self.part_start[i]), int(self.part_start[i + 1]))

    def translate(self, i: int, dx: float, dz: float) -> None:
        self.obj_pos[i, 0] += dx
        self.obj_pos[i, 2] += dz
        rows = self.parts_of(i)
        self.part_center[rows, 0] += dx
        self.part_center[rows, 2] += dz
        self.part_poly[rows, :, 0] += dx
        self.part_poly[rows, :, 1] += dz

    def _refresh(self, rows: slice, owners: np.ndarray) -> None:
        yaw = self.obj_yaw[owners]
        local = self.part_local_center[rows]
        xz = rotate_xz(local[:, [0, 2]], yaw) + self.obj_pos[owners][:, [0, 2]]
        y = local[:, 1] + self.obj_pos[owners, 1]
        self.part_center[rows] = np.column_stack([xz[:, 0], y, xz[:, 1]])
        self.part_yaw[rows] = yaw + self.part_local_yaw[rows]
        ext = self.part_extent[rows]
        corners = _UNIT_CORNERS[None] * ext[:, None, [0, 2]]
        self.part_poly[rows] = rotate_xz(corners, self.part_yaw[rows][:, None]) + xz[:, None, :]
        self.part_y[rows] = np.column_stack([y - ext[:, 1] / 2, y + ext[:, 1] / 2])

    def copy(self) -> Layout:
        """An independent copy: the arrays that moves change are copied, the rest shared."""
        new = copy.copy(self)
        for name in ("obj_pos", "part_center", "part_poly"):
            setattr(new, name, getattr(self, name).copy())
        return new

    def object_footprint_area(self) -> float:
        """Σ_i A_i: the footprint areas of the objects' boxes."""
        return float(np.sum(self.obj_size[:, 0] * self.obj_size[:, 2]))
