"""The two-layer scene graph (paper §4.1, Eq. 1–2): objects and parts as nodes, edges
between boxes that are close, and the ownership of parts by objects."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from haisor_bench.exact import sin_cos
from haisor_bench.geometry.layout import Layout
from haisor_bench.geometry.walls import wall_distances
from haisor_bench.scene.categories import CATEGORIES
from haisor_bench.spatial import rotate_xz

NODE_COLUMNS = {
    "p_x": "box centre x (m, world frame; an object's box centre is at half its height)",
    "p_y": "box centre y (m, up)",
    "p_z": "box centre z (m)",
    "e_x": "box extent along its own x (m, full width)",
    "e_y": "box extent along its own y (m, full height)",
    "e_z": "box extent along its own z (m, full depth)",
    "o_w": "orientation quaternion w (a turn about +y: cos(yaw/2) for an object)",
    "o_x": "orientation quaternion x",
    "o_y": "orientation quaternion y (sin(yaw/2) for an object)",
    "o_z": "orientation quaternion z",
    "f": "an object: 1 if it has a movable part; a part: 1 if it is movable",
}
"""The columns [p, e, o, f] of every node of both graphs (§4.1), in order."""
PART_FEATURES = len(NODE_COLUMNS)
OBJECT_FEATURES = PART_FEATURES + len(CATEGORIES)  # ... then l, the one-hot category (C)


def observation_columns() -> list[tuple[str, str, str]]:
    """(column, the graphs that have it, meaning) of every node feature column, in order."""
    rows = [(name, "objects, parts", meaning) for name, meaning in NODE_COLUMNS.items()]
    return rows + [(f"l_{c}", "objects", f"1 if the object is a {c}") for c in CATEGORIES]


@dataclass(frozen=True)
class SceneGraph:
    """Arrays ready for ``torch_geometric``.

    Shapes:
        obj_x: (N, 11 + C) object nodes [p, e, o, f, l]; p the box centre, e its full
            extents, o its (w, x, y, z) quaternion, f whether it has movable parts, l the
            one-hot category.
        obj_edge_index: (2, E) both directions of every undirected edge.
        obj_edge_attr: (E, 3) p_source − p_target.
        part_x: (M, 11) part nodes: a fixed part once, a movable part three times, at its
            joint's lower limit, middle and upper limit (§4.2), so M ≥ the layout's parts.
        part_edge_index, part_edge_attr: as for objects.
        part_owner: (M,) the object each part node belongs to (Eq. 2, zero-based).
        wall: (N, 4) object–wall distances in +x, −x, +z, −z (§4.3).
    """

    obj_x: np.ndarray
    obj_edge_index: np.ndarray
    obj_edge_attr: np.ndarray
    part_x: np.ndarray
    part_edge_index: np.ndarray
    part_edge_attr: np.ndarray
    part_owner: np.ndarray
    wall: np.ndarray


class GraphBuilder:
    """Builds graphs of one layout as its objects move. The boxes of every node are fixed
    in their object's frame (objects only translate), so a graph costs a translation and
    the edge tests."""

    def __init__(self, layout: Layout):
        self.n_objects = layout.n_objects
        n_cat = len(CATEGORIES)
        owner, center, extent, quat, flag = [], [], [], [], []
        for k, part in enumerate(layout.parts):
            i = int(layout.part_owner[k])
            boxes = ([(part.center, part.extent, part.quat)] if part.joint is None
                     else [(c, e, q) for _, c, e, q in part.states()])
            for c, e, q in boxes:
                owner.append(i)
                center.append(c)
                extent.append(e)
                quat.append(_compose_yaw(layout.obj_yaw[i], q))
                flag.append(float(part.joint is not None))
        self.part_owner = np.array(owner, dtype=np.int64)
        self.part_local = np.array(center, dtype=float).reshape(-1, 3)
        self.part_rest = np.column_stack([
            np.array(extent, dtype=float).reshape(-1, 3), np.array(quat).reshape(-1, 4),
            np.array(flag).reshape(-1, 1),
        ])
        size = layout.obj_size
        yaw = layout.obj_yaw
        has_movable = np.zeros(self.n_objects)
        np.maximum.at(has_movable, layout.part_owner, layout.part_movable.astype(float))
        half_sin, half_cos = sin_cos(yaw / 2)
        self.obj_rest = np.column_stack([
            size, np.column_stack([half_cos, np.zeros_like(yaw), half_sin, np.zeros_like(yaw)]),
            has_movable, np.eye(n_cat)[layout.obj_category] if self.n_objects else np.zeros((0, n_cat)),
        ])

    def build(self, layout: Layout, wall: np.ndarray | None = None) -> SceneGraph:
        """The graph of the layout's current positions; ``wall`` passes the object–wall
        distances when the caller keeps them up to date."""
        pos, yaw = layout.obj_pos, layout.obj_yaw
        obj_p = pos + np.column_stack([np.zeros(self.n_objects), layout.obj_size[:, 1] / 2,
                                       np.zeros(self.n_objects)])
        o = self.part_owner
        xz = rotate_xz(self.part_local[:, [0, 2]], yaw[o]) + pos[o][:, [0, 2]]
        part_p = np.column_stack([xz[:, 0], self.part_local[:, 1] + pos[o, 1], xz[:, 1]])
        obj_edges = proximity_edges(obj_p, layout.obj_size)
        linked = np.eye(self.n_objects, dtype=bool)
        linked[obj_edges[0], obj_edges[1]] = True
        part_edges = proximity_edges(part_p, self.part_rest[:, :3], o, linked)
        return SceneGraph(
            obj_x=np.column_stack([obj_p, self.obj_rest]),
            obj_edge_index=obj_edges,
            obj_edge_attr=obj_p[obj_edges[0]] - obj_p[obj_edges[1]],
            part_x=np.column_stack([part_p, self.part_rest]),
            part_edge_index=part_edges,
            part_edge_attr=part_p[part_edges[0]] - part_p[part_edges[1]],
            part_owner=self.part_owner,
            wall=wall_distances(layout) if wall is None else wall,
        )


def proximity_edges(p: np.ndarray, e: np.ndarray, owner: np.ndarray | None = None,
                    linked: np.ndarray | None = None) -> np.ndarray:
    """(2, E) directed edges (both ways) between nodes with ‖p1 − p2‖ ≤ (‖e1‖ + ‖e2‖)/2
    (Eq. 1), in row-major order, no self-loops; with ``owner`` (n,) and ``linked`` (k, k),
    only between nodes whose owners are linked."""
    n = len(p)
    if owner is None:
        owner, linked = np.zeros(n, dtype=np.int64), np.ones((1, 1), dtype=bool)
    reach = np.linalg.norm(e, axis=1)
    return _proximity_edges(np.ascontiguousarray(p, dtype=float), reach, np.ascontiguousarray(owner, dtype=np.int64),
                            np.ascontiguousarray(linked))


@njit(cache=True)
def _proximity_edges(p, reach, owner, linked):
    n = p.shape[0]
    close = np.zeros((n, n), dtype=np.bool_)
    count = 0
    for i in range(n):
        for j in range(n):
            if i != j and linked[owner[i], owner[j]]:
                dx, dy, dz = p[i, 0] - p[j, 0], p[i, 1] - p[j, 1], p[i, 2] - p[j, 2]
                if np.sqrt(dx * dx + dy * dy + dz * dz) <= (reach[i] + reach[j]) / 2:
                    close[i, j] = True
                    count += 1
    out = np.empty((2, count), dtype=np.int64)
    k = 0
    for i in range(n):
        for j in range(n):
            if close[i, j]:
                out[0, k], out[1, k] = i, j
                k += 1
    return out


def _compose_yaw(yaw: float, q: np.ndarray) -> np.ndarray:
    """Quaternion of a rotation about +y by ``yaw`` applied after ``q`` (w, x, y, z)."""
    y1, w1 = sin_cos(yaw / 2)
    w2, x2, y2, z2 = q
    return np.array([w1 * w2 - y1 * y2, w1 * x2 + y1 * z2, w1 * y2 + y1 * w2, w1 * z2 - y1 * x2])
