"""3D-FRONT: importing the data set's houses, and reading a folder of imported rooms.

A house JSON has ``furniture`` (``uid`` → ``jid``, the 3D-FUTURE model), ``mesh`` (``uid``,
``type`` such as "Floor", flat ``xyz`` and ``faces``) and ``scene.room[]``, each room with a
``type`` and ``children`` that refer (``ref``) to furniture or meshes and place them with
``pos``, ``rot`` (a quaternion x, y, z, w) and ``scale``. A model's extents come from
``3D-FUTURE-model/<jid>/raw_model.obj``, its class from ``model_info.json``.

Rooms whose type contains "bedroom" are bedrooms (Bedroom, MasterBedroom, SecondBedroom);
"living" living rooms (LivingRoom, LivingDiningRoom). The floor polygon is the
outline of the room's floor meshes; an object's position is the centre of the bottom of its
scaled model, turned by the yaw of its rotation.

Doors and windows are the room's meshes of type "Door", "Window" or "BayWindow" and its
furniture whose class names a door or a window. Each is projected onto the floor's nearest
wall: its extent along the wall is the opening's offset and width, its lowest and highest
points a window's sill and height (a door's height from the floor). The data set does not
record which way a door swings: imported doors swing into the room, hinged at the start of
their span, the stricter reading for the swing metric.
"""

from __future__ import annotations

import json
import math
import re
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from haisor_bench.assets import AssetLibrary, Retriever
from haisor_bench.assets.mesh import read_obj
from haisor_bench.errors import InputError
from haisor_bench.generators.base import GENERATORS
from haisor_bench.scene import load_scene
from haisor_bench.scene.io import MIN_OPENING
from haisor_bench.scene.categories import category_from_label
from haisor_bench.scene.model import Object, Opening, Room, Scene, polygon_is_simple, signed_area

ROOM_KEYWORDS = {"bedroom": "bedroom", "living": "livingroom"}
WELD = 1e-4  # m: floor-mesh vertices closer than this are one vertex
OPENING_MESHES = {"door": "door", "window": "window", "baywindow": "window"}  # mesh type (lower case) → kind
OPENING_LABEL = re.compile(r"\b(door|window)", re.IGNORECASE)  # in a furniture class; not "outdoor"
WALL_REACH = 0.5  # m: an opening farther than this from every wall is not one of the room's


@dataclass
class ImportReport:
    scenes: list[Scene] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


def room_type_of(front_type: str) -> str | None:
    key = front_type.lower()
    for keyword, room_type in ROOM_KEYWORDS.items():
        if keyword in key:
            return room_type
    return None


def load_model_info(path: Path) -> dict[str, str]:
    """``model_id`` → 3D-FUTURE category."""
    try:
        entries = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise InputError(f"{path}: cannot read model info: {exc}") from None
    return {e["model_id"]: e.get("category") or "" for e in entries if "model_id" in e}


def import_house(path: Path, future_dir: Path, model_info: dict[str, str],
                 retriever: Retriever | None, seed: int = 0) -> ImportReport:
    """The bedrooms and living rooms of one house as scenes.

    Args:
        retriever: furnishes every object with a library model (None: plain boxes).
        seed: seed of the retrieval picks.
    """
    report = ImportReport()
    try:
        house = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise InputError(f"{path}: cannot read 3D-FRONT house: {exc}") from None
    if not isinstance(house, dict) or "scene" not in house:
        raise InputError(f"{path}: not a 3D-FRONT house (no 'scene')")
    furniture = {f["uid"]: f for f in house.get("furniture", []) if "uid" in f}
    meshes = {m["uid"]: m for m in house.get("mesh", []) if "uid" in m}
    house_id = str(house.get("uid", Path(path).stem))
    extents: dict[str, tuple[np.ndarray, np.ndarray] | None] = {}
    for room_index, room in enumerate(house["scene"].get("room", [])):
        room_type = room_type_of(str(room.get("type", "")))
        if room_type is None:
            continue
        name = f"{house_id}/{room.get('instanceid', room_index)}"
        floor_tris = []
        placed = []
        openings = []  # (kind, (k, 3) world points, label)
        for child in room.get("children", []):
            ref = child.get("ref")
            rot = _rotation(child.get("rot", [0, 0, 0, 1]))
            pos = np.asarray(child.get("pos", [0, 0, 0]), float)
            scale = np.asarray(child.get("scale", [1, 1, 1]), float)
            if ref in meshes:
                mesh = meshes[ref]
                kind = OPENING_MESHES.get(str(mesh.get("type", "")).lower())
                if mesh.get("type") == "Floor":
                    xyz = np.asarray(mesh["xyz"], float).reshape(-1, 3) * scale @ rot.T + pos
                    faces = np.asarray(mesh["faces"], int).reshape(-1, 3)
                    floor_tris.append(xyz[faces][:, :, [0, 2]])
                elif kind is not None and len(mesh.get("xyz", [])) >= 3:
                    openings.append((kind, np.asarray(mesh["xyz"], float).reshape(-1, 3) * scale @ rot.T + pos,
                                     f"{mesh.get('type')} mesh {ref}"))
                continue
            item = furniture.get(ref)
            if item is None:
                continue
            jid = item.get("jid", "")
            label = model_info.get(jid) or item.get("category") or item.get("title") or ""
            opening = OPENING_LABEL.search(label)
            if opening is not None:
                if jid not in extents:
                    extents[jid] = _model_extents(future_dir / jid / "raw_model.obj")
                if extents[jid] is None:
                    report.warnings.append(f"{name}: {jid}: {label!r} dropped, no {jid}/raw_model.obj")
                    continue
                corners = np.array(np.meshgrid(*zip(*extents[jid]), indexing="ij")).reshape(3, -1).T
                openings.append((opening.group(1).lower(), corners * scale @ rot.T + pos, f"{label!r} ({jid})"))
                continue
            try:
                category = category_from_label(label)
            except KeyError:
                report.warnings.append(f"{name}: {jid}: dropped, unknown category {label!r}")
                continue
            if category is None:
                report.warnings.append(f"{name}: {jid}: dropped, {label!r} does not stand on the floor")
                continue
            if item.get("valid") is False:
                report.warnings.append(f"{name}: {jid}: dropped, marked invalid in the house")
                continue
            if jid not in extents:
                extents[jid] = _model_extents(future_dir / jid / "raw_model.obj")
            if extents[jid] is None:
                report.warnings.append(f"{name}: {jid}: dropped, no {jid}/raw_model.obj")
                continue
            lo, hi = extents[jid]
            bottom = np.array([(lo[0] + hi[0]) / 2, lo[1], (lo[2] + hi[2]) / 2]) * scale
            position = pos + rot @ bottom
            tilt = math.degrees(math.acos(min(1.0, abs(rot[1, 1]))))
            if tilt > 1.0:
                report.warnings.append(f"{name}: {jid}: tilted by {tilt:.1f}°, only its yaw is kept")
            placed.append((category, position, math.atan2(rot[0, 2], rot[2, 2]),
                           (hi - lo) * np.abs(scale)))
        if not floor_tris:
            report.warnings.append(f"{name}: skipped, the room has no floor mesh")
            continue
        floor = floor_outline(np.concatenate(floor_tris))
        if floor is None:
            report.warnings.append(f"{name}: skipped, its floor meshes do not outline a simple polygon")
            continue
        if not placed:
            report.warnings.append(f"{name}: skipped, no floor furniture")
            continue
        rng = np.random.default_rng([seed, room_index, _stable_hash(house_id)])
        counts: dict[str, int] = {}
        objects = []
        for category, position, yaw, size in placed:
            k = counts[category] = counts.get(category, -1) + 1
            size = tuple(float(v) for v in size)
            asset = retriever.pick(category, size, rng) if retriever is not None else None
            objects.append(Object(f"{category}_{k}", category, tuple(float(v) for v in position),
                                  float(yaw), size, asset))
        scene_id = re.sub(r"[^A-Za-z0-9_.-]+", "-", f"{house_id}-{room.get('instanceid', room_index)}")
        on_walls = wall_openings(Room(floor), openings, name, report.warnings)
        report.scenes.append(Scene(scene_id, room_type, Room(floor), tuple(objects), on_walls))
    return report


def wall_openings(room: Room, found: list[tuple[str, np.ndarray, str]], name: str,
                  warnings: list[str]) -> tuple[Opening, ...]:
    """The doors and windows ``found`` (kind, world points, label) projected onto the
    nearest wall of ``room``; one that is far from every wall, too small once clipped to
    its wall, or overlapping one before it on the same wall is left out with a warning."""
    walls = room.walls
    starts, ends = walls[:, 0], walls[:, 1]
    lengths = np.linalg.norm(ends - starts, axis=1)
    along = (ends - starts) / lengths[:, None]
    out: list[Opening] = []
    counts: dict[str, int] = {}
    for kind, points, label in found:
        center = points[:, [0, 2]].mean(axis=0)
        t = np.clip(np.einsum("wk,wk->w", center - starts, along), 0.0, lengths)
        distance = np.linalg.norm(starts + along * t[:, None] - center, axis=1)
        wall = int(np.argmin(distance))
        if distance[wall] > WALL_REACH:
            warnings.append(f"{name}: {label}: dropped, {distance[wall]:.2f} m from the nearest wall")
            continue
        u = (points[:, [0, 2]] - starts[wall]) @ along[wall]
        lo, hi = max(float(u.min()), 0.0), min(float(u.max()), float(lengths[wall]))
        bottom = max(float(points[:, 1].min()), 0.0) if kind == "window" else 0.0
        height = float(points[:, 1].max()) - bottom
        if hi - lo < MIN_OPENING or height < MIN_OPENING:
            warnings.append(f"{name}: {label}: dropped, {hi - lo:.2f} × {height:.2f} m on its wall")
            continue
        if any(o.wall == wall and min(o.offset + o.width, hi) > max(o.offset, lo) for o in out):
            warnings.append(f"{name}: {label}: dropped, it overlaps another opening of its wall")
            continue
        k = counts[kind] = counts.get(kind, -1) + 1
        extra = {"swing": "in", "hinge": "start"} if kind == "door" else {"sill": bottom}
        out.append(Opening(f"{kind}_{k}", kind, wall, lo, hi - lo, height, **extra))
    return tuple(out)


def floor_outline(triangles: np.ndarray) -> tuple[tuple[float, float], ...] | None:
    """The outer boundary of a set of (x, z) triangles (T, 3, 2) as a counter-clockwise
    polygon: vertices are welded, edges are split where another mesh's vertex lies on them
    (meshes that meet in a T), edges used by one triangle only are the boundary, the
    largest closed loop is the outline, and collinear vertices are dropped."""
    keys = np.round(triangles.reshape(-1, 2) / WELD).astype(np.int64)
    uniq, index = np.unique(keys, axis=0, return_inverse=True)
    tri = index.reshape(-1, 3)
    tri = tri[(tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])]
    if not len(tri):
        return None
    points = uniq * WELD
    edges = _split_at_vertices(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]),
                               points, np.unique(tri))
    pairs, counts = np.unique(np.sort(edges, axis=1), axis=0, return_counts=True)
    boundary = pairs[counts == 1]
    if len(boundary) < 3:
        return None
    neighbours: dict[int, list[int]] = {}
    for a, b in boundary:
        neighbours.setdefault(int(a), []).append(int(b))
        neighbours.setdefault(int(b), []).append(int(a))
    loops, seen = [], set()
    for start in neighbours:
        if start in seen:
            continue
        loop, prev, cur = [start], None, start
        seen.add(start)
        while True:
            nxt = [v for v in neighbours[cur] if v != prev]
            if not nxt or len(neighbours[cur]) != 2:
                loop = None
                break
            prev, cur = cur, nxt[0]
            if cur == start:
                break
            loop.append(cur)
            seen.add(cur)
        if loop and len(loop) >= 3:
            loops.append(points[loop])
    if not loops:
        return None
    outline = max(loops, key=lambda p: abs(signed_area(p)))
    if signed_area(outline) < 0:
        outline = outline[::-1]
    outline = _drop_collinear(outline)
    if len(outline) < 3 or not polygon_is_simple(outline):
        return None
    return tuple((float(x), float(z)) for x, z in outline)


def _split_at_vertices(edges: np.ndarray, points: np.ndarray, used: np.ndarray) -> np.ndarray:
    """Edges (E, 2) split into pieces at every used vertex lying inside them."""
    out = []
    for a, b in edges:
        pa, pb = points[a], points[b]
        d = pb - pa
        length2 = float(d @ d)
        rel = points[used] - pa
        t = rel @ d / length2
        off = np.abs(rel[:, 0] * d[1] - rel[:, 1] * d[0]) / np.sqrt(length2)
        inner = (t > 1e-9) & (t < 1 - 1e-9) & (off < WELD)
        chain = [a] + [int(v) for _, v in sorted(zip(t[inner], used[inner]))] + [b]
        out.extend(zip(chain[:-1], chain[1:]))
    return np.array(out, dtype=np.int64)


def _drop_collinear(poly: np.ndarray, tol: float = 1e-6) -> np.ndarray:
    keep = []
    n = len(poly)
    for i in range(n):
        a, b, c = poly[i - 1], poly[i], poly[(i + 1) % n]
        cross = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0])
        if abs(cross) > tol:
            keep.append(b)
    return np.array(keep)


def _rotation(q) -> np.ndarray:
    """Rotation matrix of a 3D-FRONT quaternion (x, y, z, w)."""
    x, y, z, w = (float(v) for v in q)
    norm = math.sqrt(x * x + y * y + z * z + w * w) or 1.0
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def _model_extents(path: Path) -> tuple[np.ndarray, np.ndarray] | None:
    if not path.is_file():
        return None
    v = read_obj(path).vertices
    if not len(v):
        return None
    return v.min(axis=0), v.max(axis=0)


def _stable_hash(text: str) -> int:
    return zlib.crc32(text.encode())


class FrontFolder:
    """``--gen 3dfront:DIR``: the imported rooms of a folder, in file-name order, one list
    per room type. The seed does not change which rooms are read."""

    def __init__(self, directory: Path, library: AssetLibrary):
        self.name = f"3dfront:{directory}"
        self.directory = Path(directory)
        if not self.directory.is_dir():
            raise InputError(f"{self.directory}: no such folder of imported 3D-FRONT scenes")
        self.library = library
        self._by_type: dict[str, list[Path]] | None = None

    def _files(self, room_type: str) -> list[Path]:
        if self._by_type is None:
            self._by_type = {}
            for path in sorted(self.directory.glob("*.json")):
                try:
                    kind = json.loads(path.read_text(encoding="utf-8")).get("room_type")
                except (OSError, json.JSONDecodeError, AttributeError):
                    continue
                self._by_type.setdefault(kind, []).append(path)
        return self._by_type.get(room_type, [])

    def scene(self, room_type: str, seed: int, index: int) -> Scene:
        files = self._files(room_type)
        if index >= len(files):
            raise InputError(f"{self.directory}: has {len(files)} {room_type} scenes, "
                             f"scene {index} was asked for")
        return load_scene(files[index], asset_ids=self.library.ids)


@GENERATORS.register("3dfront", "rooms imported from 3D-FRONT (3dfront:DIR, see import-3dfront)")
def _front_folder(argument: str | None, library: AssetLibrary) -> FrontFolder:
    if not argument:
        raise InputError("--gen 3dfront needs a folder: 3dfront:DIR")
    return FrontFolder(Path(argument), library)
