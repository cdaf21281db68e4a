"""``sceneeval``: SceneEval's scene-state JSON (``format: sceneState``, ``scene@1.0.2``).

SceneEval's frame is z up (``scene.up`` [0, 0, 1], ``front`` [0, 1, 0]), lengths in
``scene.unit`` metres. Ours maps to it by the rotation (x, y, z) → (x, −z, y), the one its
converted 3D-FRONT-style scenes use: a y-up model lies upright after its transform.

- ``scene.arch.elements``: ``Floor`` elements (``points``, the floor polygon at z = 0, one
  room each) and ``Wall`` elements (``points``, the wall's two ends; ``holes``, each a
  ``Door`` or ``Window`` with a ``box`` whose ``min`` and ``max`` are (distance along the
  wall from its first point, height above the floor)).
- ``scene.object``: ``modelId`` and ``transform.data``, a 4×4 matrix in column-major order
  placing the model (rotation, scale, translation). The file says neither an object's size
  nor its class: both come from a map of model id → ``{"size": [x, y, z], "category":
  NAME, "origin": "bottom"|"center"}`` (the model's full extents in its own frame, y up,
  and where its origin sits; ``bottom`` by default), given as ``sizes=FILE`` or as
  ``sizes.json`` beside the file. An object stands in the room whose floor holds it.

The export writes each room as ``OUT/ROOM.json``, each model as a mesh of unit extents,
bottom-centred, ``OUT/models/ID/ID.obj``, scaled by its objects' transforms, and the map of
the models as ``OUT/sizes.json``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from haisor_bench.assets import AssetLibrary
from haisor_bench.assets.mesh import Mesh, box_mesh, write_obj
from haisor_bench.assets.partnet import canonical_mesh
from haisor_bench.errors import InputError
from haisor_bench.generators.formats.base import (
    Format, RawBox, RawRoom, ReadContext, declared_room_type, hole_corners, inside_polygon, load_sizes, register_format,
    rows)
from haisor_bench.paths import write_text_atomic
from haisor_bench.scene.model import Scene

TO_SCENEEVAL = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])
"""Our frame (y up) → SceneEval's (z up)."""
WALL_HEIGHT = 2.8  # m: the walls the export writes
PREFIX = "haisor"
ROOM_TYPES = {"bedroom": "Bedroom", "livingroom": "LivingRoom"}


def read(path: Path, data: dict, ctx: ReadContext) -> list[RawRoom]:
    source = str(path)
    scene = data.get("scene")
    if not isinstance(scene, dict):
        raise InputError(f"{source}: no scene object")
    if [float(v) for v in scene.get("up", [0, 0, 1])] != [0.0, 0.0, 1.0]:
        raise InputError(f"{source}: scene.up is {scene.get('up')}, but only z-up scene states are read")
    unit = float(scene.get("unit", 1.0))
    elements = (scene.get("arch") or {}).get("elements") or []
    floors = [e for e in elements if isinstance(e, dict) and e.get("type") == "Floor"]
    if not floors:
        raise InputError(f"{source}: no Floor element in scene.arch.elements")
    sizes = _sizes(path, ctx)
    objects = scene.get("object") or []
    unknown = sorted({str(o.get("modelId")) for o in objects if o.get("modelId") not in sizes})
    if unknown:
        raise InputError(f"{source}: {len(unknown)} models are not in the sizes map (first: {unknown[0]}); "
                         "give sizes=FILE, a JSON map of model id → {size, category}")
    boxes = [_box(source, o, sizes[o["modelId"]], unit) for o in objects]
    walls = [e for e in elements if isinstance(e, dict) and e.get("type") == "Wall"]
    region_types = {str(r.get("id")): str(r.get("type", "")) for r in (scene.get("arch") or {}).get("regions") or []
                    if isinstance(r, dict)}
    polygons = [rows(source, e.get("points"), 3, "a Floor's points")[:, :2] * unit * [1.0, -1.0] for e in floors]
    home = _rooms_of(np.array([[b.center[0], b.center[2]] for b in boxes]).reshape(-1, 2), polygons)
    rooms = []
    for k, (element, polygon) in enumerate(zip(floors, polygons)):
        room_id = str(element.get("roomId", k))
        kind = ctx.options.room_type or declared_room_type(region_types.get(room_id, ""), room_id, path.stem)
        name = str(scene.get("id") or path.stem) + ("" if len(floors) == 1 else f"-{room_id}")
        openings = [found for wall in walls if len(floors) == 1 or str(wall.get("roomId")) == room_id
                    for found in _holes(source, wall, unit)]
        mine = [b for b, h in zip(boxes, home) if h == k]
        rooms.append(RawRoom(name, kind, tuple(map(tuple, polygon.tolist())), mine, openings,
                             f"{source} [room {room_id}]"))
    return rooms


def _rooms_of(centres: np.ndarray, polygons: list[np.ndarray]) -> np.ndarray:
    """Each object's room: the first floor that holds its centre, else the floor whose middle
    is nearest (an object across a wall stays with its room)."""
    holds = np.array([inside_polygon(centres, p) for p in polygons]).reshape(len(polygons), -1)
    middles = np.array([(p.min(axis=0) + p.max(axis=0)) / 2 for p in polygons])
    nearest = np.linalg.norm(centres[None] - middles[:, None], axis=2).argmin(axis=0) if len(centres) else []
    return np.where(holds.any(axis=0), holds.argmax(axis=0), nearest)


def _sizes(path: Path, ctx: ReadContext) -> dict:
    file = ctx.options.sizes or path.parent / "sizes.json"
    if not file.is_file():
        raise InputError(f"{path}: a scene state names models, not sizes; give sizes=FILE (a JSON map of model id "
                         f"→ {{size, category}}); {file} does not exist")
    return load_sizes(file, category=True)


def _box(source: str, obj: dict, model: dict, unit: float) -> RawBox:
    data = (obj.get("transform") or {}).get("data")
    m = rows(source, data, 4, f"object {obj.get('index')}'s transform").reshape(4, 4).T
    ours = np.linalg.inv(TO_SCENEEVAL) @ m
    turn = ours[:3, :3]
    scale = np.linalg.norm(turn, axis=0)
    if not np.all(scale > 0):
        raise InputError(f"{source}: object {obj.get('index')}'s transform is singular")
    turn = turn / scale
    size = np.asarray(model["size"], dtype=float) * scale * unit
    origin = ours[:3, 3] * unit
    centre = origin if model.get("origin") == "center" else origin + [0.0, size[1] / 2, 0.0]
    return RawBox(model["category"], tuple(centre), tuple(size), math.atan2(turn[0, 2], turn[0, 0]),
                  model.get("asset"))


def _holes(source: str, wall: dict, unit: float) -> list:
    """A wall's doors and windows as thin boxes in our frame."""
    ends = rows(source, wall.get("points"), 3, "a Wall's points")[:2] * unit
    a, b = np.array([ends[0, 0], -ends[0, 1]]), np.array([ends[1, 0], -ends[1, 1]])
    out = []
    for i, hole in enumerate(wall.get("holes") or []):
        kind = {"Door": "door", "Window": "window"}.get(str(hole.get("type")))
        box = hole.get("box") or {}
        if kind is None or "min" not in box or "max" not in box:
            continue
        (u0, v0), (u1, v1) = np.asarray(box["min"], float) * unit, np.asarray(box["max"], float) * unit
        points = hole_corners(a, b, (u0, u1), (v0, v1))
        out.append((kind, points, f"{wall.get('id', 'wall')} hole {i}", None))
    return out


def write(scenes: list[Scene], out: Path, library: AssetLibrary) -> list[Path]:
    out = Path(out)
    models: dict[str, dict] = {}
    written = []
    for scene in scenes:
        state = _state(scene, library, models, out)
        path = out / f"{scene.id}.json"
        write_text_atomic(path, json.dumps(state, indent=1) + "\n")
        written.append(path)
    sizes = out / "sizes.json"
    earlier = json.loads(sizes.read_text(encoding="utf-8")) if sizes.is_file() else {}
    write_text_atomic(sizes, json.dumps({**earlier, **models}, indent=1, sort_keys=True) + "\n")
    return [*written, sizes]


def _state(scene: Scene, library: AssetLibrary, models: dict, out: Path) -> dict:
    floor = scene.room.vertices
    elements = [{"id": "floor|0", "type": "Floor", "roomId": "0", "depth": 0.05,
                 "points": [[float(x), float(-z), 0.0] for x, z in floor[::-1]]}]  # counter-clockwise in x–y
    for k, (a, b) in enumerate(scene.room.walls):
        holes = [{"id": o.id, "type": o.kind.capitalize(),
                  "box": {"min": [o.offset, o.sill], "max": [o.offset + o.width, o.sill + o.height]}}
                 for o in scene.openings if o.wall == k]
        elements.append({"id": f"wall|0|{k}", "type": "Wall", "roomId": "0", "height": WALL_HEIGHT, "depth": 0.1,
                         "points": [[float(a[0]), float(-a[1]), 0.0], [float(b[0]), float(-b[1]), 0.0]],
                         "holes": holes})
    objects = []
    for index, obj in enumerate(scene.objects):
        # One dot: SceneEval's retriever splits the prefix at it; the map keeps the model's own id.
        model_id = f"{PREFIX}.{obj.category}-{(obj.asset or 'box').replace('.', '_')}"
        if model_id not in models:
            _write_model(out / "models", model_id, obj, library)
            models[model_id] = {"size": [1.0, 1.0, 1.0], "category": obj.category, "origin": "bottom",
                                **({"asset": obj.asset} if obj.asset else {})}
        c, s = math.cos(obj.yaw), math.sin(obj.yaw)
        place = np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]]) @ np.diag([*obj.size, 1.0])
        place[:3, 3] = obj.position
        matrix = TO_SCENEEVAL @ place
        objects.append({"id": obj.id, "index": index, "modelId": model_id, "parentId": "", "parentIndex": -1,
                        "transform": {"rows": 4, "cols": 4, "data": [float(v) for v in matrix.T.reshape(-1)]}})
    return {"format": "sceneState", "scene": {
        "version": "scene@1.0.2", "id": scene.id, "up": [0, 0, 1], "front": [0, 1, 0], "unit": 1.0,
        "assetSource": [PREFIX], "object": objects,
        "arch": {"version": "arch@1.0.2", "id": scene.id, "up": [0, 0, 1], "front": [0, 1, 0], "scaleToMeters": 1,
                 "elements": elements, "regions": [{"id": "0", "type": ROOM_TYPES[scene.room_type],
                                                    "walls": [e["id"] for e in elements[1:]]}]}}}


def _write_model(folder: Path, model_id: str, obj, library: AssetLibrary) -> None:
    """The model as a mesh of unit extents with its origin at the middle of its bottom."""
    mesh = canonical_mesh(library.model(obj.asset)) if obj.asset else box_mesh((0, 0, 0), (1, 1, 1))
    lo, hi = mesh.vertices.min(axis=0), mesh.vertices.max(axis=0)
    base = np.array([(lo[0] + hi[0]) / 2, lo[1], (lo[2] + hi[2]) / 2])
    unit = Mesh((mesh.vertices - base) / np.maximum(hi - lo, 1e-9), mesh.faces)
    (folder / model_id).mkdir(parents=True, exist_ok=True)
    write_obj(folder / model_id / f"{model_id}.obj", unit, f"haisor-bench export: {model_id}")


def sniff(data: object) -> bool:
    return isinstance(data, dict) and data.get("format") == "sceneState"


FORMAT = register_format(Format("sceneeval", ".json", sniff, read, write,
                                "SceneEval's scene-state JSON (z up, 4x4 transforms), sizes from sizes=FILE"))
