"""The scene data model: a room, the objects in it, and the parts of an object.

World frame is y-up with the floor in the x–z plane. An object's frame has its origin at
the centre of its bottom face; at yaw 0 its front (where drawers and doors open) faces +z.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from haisor_bench.scene.categories import RoomType
from haisor_bench.spatial import axis_angle_matrix, matrix_to_quat, yaw_matrix

Vec3 = tuple[float, float, float]
JointType = Literal["hinge", "slider"]
OpeningKind = Literal["door", "window"]
Swing = Literal["in", "out", "none"]
Hinge = Literal["start", "end"]


@dataclass(frozen=True)
class Room:
    """A room: a simple counter-clockwise floor polygon of (x, z) vertices. Walls are its
    edges, extended infinitely up and down (paper §4.3)."""

    floor: tuple[tuple[float, float], ...]

    @property
    def vertices(self) -> np.ndarray:
        """(V, 2) array of (x, z) floor vertices."""
        return np.asarray(self.floor, dtype=float)

    @property
    def walls(self) -> np.ndarray:
        """(V, 2, 2) array of wall segments, each from one vertex to the next."""
        v = self.vertices
        return np.stack([v, np.roll(v, -1, axis=0)], axis=1)

    @property
    def area(self) -> float:
        return signed_area(self.vertices)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(x_min, z_min, x_max, z_max) of the floor."""
        v = self.vertices
        return (*v.min(axis=0), *v.max(axis=0))


@dataclass(frozen=True)
class Object:
    """A piece of furniture placed in a room.

    Attributes:
        id: unique within the scene.
        category: one of ``CATEGORIES``.
        position: (x, y, z) of the centre of the bottom face; y = 0 stands on the floor.
        yaw: rotation about +y in radians.
        size: full extents (x width, y height, z depth) in the object's frame.
        asset: a model id in the asset library, or None for a plain box.
    """

    id: str
    category: str
    position: Vec3
    yaw: float
    size: Vec3
    asset: str | None = None


@dataclass(frozen=True)
class Joint:
    """The joint that moves a part, in the object frame.

    ``closed`` is the joint value of the part's rest state (the state it is modelled in,
    drawer shut, door closed); ``opened`` is the limit farthest from it. A part "opens"
    from ``closed`` to ``opened``.
    """

    type: JointType
    origin: Vec3
    direction: Vec3
    limit: tuple[float, float]
    closed: float = 0.0
    continuous: bool = False  # a hinge without limits (knob, swivel seat): never "opened"

    @property
    def opened(self) -> float:
        lo, hi = self.limit
        return hi if abs(hi - self.closed) >= abs(lo - self.closed) else lo

    @property
    def travel(self) -> float:
        """Full travel from closed to opened (metres or radians)."""
        return abs(self.opened - self.closed)

    def motion(self, q: float) -> tuple[np.ndarray, np.ndarray]:
        """Rigid motion (R, t) taking a point of the closed part to joint value ``q``:
        p ↦ R p + t."""
        d = np.asarray(self.direction, float)
        delta = q - self.closed
        if self.type == "slider":
            return np.eye(3), d * delta
        rot = axis_angle_matrix(d, delta)
        o = np.asarray(self.origin, float)
        return rot, o - rot @ o


@dataclass(frozen=True)
class Part:
    """An oriented box in the object frame, rotated about +y by ``yaw`` (the closed state).

    Static parts have ``joint`` None; movable parts (hinges and sliders) carry their joint.
    ``extent`` is the full size of the box along its own axes.
    """

    name: str
    link: str
    center: Vec3
    extent: Vec3
    yaw: float = 0.0
    joint: Joint | None = None

    @property
    def movable(self) -> bool:
        return self.joint is not None

    @property
    def quat(self) -> np.ndarray:
        return matrix_to_quat(yaw_matrix(self.yaw))

    def box_at(self, q: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(center, extent, quat) of the part's box with its joint at value ``q``."""
        rot, t = self.joint.motion(q)
        center = rot @ np.asarray(self.center) + t
        return center, np.asarray(self.extent, float), matrix_to_quat(rot @ yaw_matrix(self.yaw))

    def states(self) -> list[tuple[float, np.ndarray, np.ndarray, np.ndarray]]:
        """The three sampled states of a movable part (paper §4.2): joint at its lower
        limit, the middle, and the upper limit, as (q, center, extent, quat)."""
        if self.joint is None:
            return []
        lo, hi = self.joint.limit
        return [(q, *self.box_at(q)) for q in (lo, 0.5 * (lo + hi), hi)]


@dataclass(frozen=True)
class Opening:
    """A door or a window in a wall of the room.

    Attributes:
        id: unique among the scene's openings.
        kind: "door" or "window".
        wall: the floor edge from vertex ``wall`` to vertex ``wall + 1`` (the last edge closes
            the polygon).
        offset: distance along that edge from its start vertex to the opening's near side.
        width: along the wall; height: of the opening, from its sill (a door's is 0).
        swing: a door's leaf turns into the room ("in"), out of it ("out"), or there is no
            leaf ("none", a doorway). Windows: "none".
        hinge: the end of the opening ("start": nearer the wall's start vertex, or "end")
            the door's leaf turns on.
        sill: a window's height above the floor (doors: 0).
    """

    id: str
    kind: OpeningKind
    wall: int
    offset: float
    width: float
    height: float
    swing: Swing = "none"
    hinge: Hinge = "start"
    sill: float = 0.0

    def span(self, room: Room) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(start, end, inward): the opening's two ends on the wall, (x, z), from the wall's
        start vertex onward, and the unit normal pointing into the room (the floor is
        counter-clockwise, so the room is on the left of every edge)."""
        v = room.floor
        a, b = np.asarray(v[self.wall], float), np.asarray(v[(self.wall + 1) % len(v)], float)
        along = (b - a) / np.linalg.norm(b - a)
        start = a + along * self.offset
        return start, start + along * self.width, np.array([-along[1], along[0]])


@dataclass(frozen=True)
class Scene:
    id: str
    room_type: RoomType
    room: Room
    objects: tuple[Object, ...] = field(default_factory=tuple)
    openings: tuple[Opening, ...] = field(default_factory=tuple)
    """Doors and windows; optional in the file format (none: the room has no openings)."""

    def object(self, object_id: str) -> Object:
        for obj in self.objects:
            if obj.id == object_id:
                return obj
        raise KeyError(object_id)


def signed_area(vertices: np.ndarray) -> float:
    """Shoelace area of an (x, z) polygon; positive when counter-clockwise."""
    x, z = vertices[:, 0], vertices[:, 1]
    return 0.5 * float(np.dot(x, np.roll(z, -1)) - np.dot(np.roll(x, -1), z))


def polygon_is_simple(vertices: np.ndarray, eps: float = 1e-12) -> bool:
    """True when no two edges of the closed polygon meet except adjacent edges at their
    shared vertex (no repeated vertices, no crossings, no overlapping collinear edges)."""
    n = len(vertices)
    a = vertices
    b = np.roll(vertices, -1, axis=0)
    if np.any(np.linalg.norm(b - a, axis=1) <= eps):
        return False
    for i in range(n):
        for j in range(i + 1, n):
            adjacent = j == i + 1 or (i == 0 and j == n - 1)
            if adjacent:
                # Adjacent edges may only share their common vertex: reject folding back.
                p, q = (a[i], b[i]) if j == i + 1 else (a[j], b[j])
                r = b[j] if j == i + 1 else b[i]
                u, v = q - p, r - q
                if abs(u[0] * v[1] - u[1] * v[0]) <= eps and np.dot(u, v) < 0:
                    return False
                continue
            if _segments_intersect(a[i], b[i], a[j], b[j], eps):
                return False
    return True


def triangulate(vertices: np.ndarray) -> np.ndarray:
    """Triangles (T, 3) of vertex indices covering a simple counter-clockwise polygon, by
    ear clipping: repeatedly cut off a convex corner whose triangle holds no other vertex."""
    points = np.asarray(vertices, dtype=float)
    remaining = list(range(len(points)))
    triangles = []

    def cross(o, a, b) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    while len(remaining) > 3:
        n = len(remaining)
        for k in range(n):
            i, j, l = remaining[k - 1], remaining[k], remaining[(k + 1) % n]
            a, b, c = points[i], points[j], points[l]
            if cross(a, b, c) <= 1e-12:
                continue  # a reflex or straight corner is no ear
            others = points[[v for v in remaining if v not in (i, j, l)]]
            inside = ((cross(a, b, others.T) >= 0) & (cross(b, c, others.T) >= 0) & (cross(c, a, others.T) >= 0))
            if not inside.any():
                triangles.append((i, j, l))
                del remaining[k]
                break
        else:
            raise ValueError("not a simple counter-clockwise polygon")
    triangles.append(tuple(remaining))
    return np.asarray(triangles, dtype=np.int64)


def _segments_intersect(p1, p2, p3, p4, eps) -> bool:
    def orient(p, q, r):
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])

    def on_segment(p, q, r):
        return (min(p[0], q[0]) - eps <= r[0] <= max(p[0], q[0]) + eps
                and min(p[1], q[1]) - eps <= r[1] <= max(p[1], q[1]) + eps)

    d1, d2 = orient(p3, p4, p1), orient(p3, p4, p2)
    d3, d4 = orient(p1, p2, p3), orient(p1, p2, p4)
    if ((d1 > eps and d2 < -eps) or (d1 < -eps and d2 > eps)) and (
        (d3 > eps and d4 < -eps) or (d3 < -eps and d4 > eps)
    ):
        return True
    return any(
        abs(d) <= eps and on_segment(s, e, p)
        for d, s, e, p in ((d1, p3, p4, p1), (d2, p3, p4, p2), (d3, p1, p2, p3), (d4, p1, p2, p4))
    )


def box_part(size: Vec3, name: str = "body") -> Part:
    """The single static part of a plain box object filling ``size``."""
    w, h, d = size
    return Part(name=name, link="box", center=(0.0, h / 2.0, 0.0), extent=(w, h, d))
