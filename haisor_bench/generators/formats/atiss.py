"""``atiss-npz``: the ATISS family's box lists (ATISS, DiffuScene, InstructScene, PhyScene).

One room per ``.npz``, as ATISS's ``preprocess_data.py`` writes ``ROOM/boxes.npz`` and as the
family's sampling scripts hold a generated room (``dataset.post_process(...)``):

- ``class_labels``: one row per box, one-hot or scores per class (the box's class is the
  largest), or class indices, or class names. Index and one-hot labels are named by a
  ``class_names`` array in the file, the ``classes=`` option, or ATISS's
  ``dataset_stats.txt`` (its ``class_labels``) beside the file or up to three folders above
  it; one column more than there are names is DiffuScene's and PhyScene's empty class.
- ``translations``: box centres (the middle of the box, not its bottom) relative to
  ``floor_plan_centroid``, the middle of the floor's bounding box; y up, metres.
- ``sizes``: half extents along the box's own x, y, z.
- ``angles``: yaw about +y in radians, (n,) or (n, 1).
- ``objectness`` (optional, DiffuScene and PhyScene): the empty class's channel; a slot is
  empty where it is true (DiffuScene's boolean) or, as raw network output, ≥ 0 (PhyScene's
  ``keep_empty`` samples). A slot whose class is ``empty``, ``start`` or ``end`` is empty too.
- ``floor_plan_vertices`` (V, 3) and ``floor_plan_faces`` (F, 3): the floor mesh, in absolute
  coordinates (not relative to the centroid); ``floor_plan_centroid`` (3,), zero if absent.
  A file without them (InstructScene's rooms are not conditioned on a floor) takes the floor
  of its ``scene_uid`` from ``floors=DIR``, as PhyScene's and LayoutGPT's files do.
- ``scene_type`` (``bedroom``, ``livingroom``, or 3D-FRONT's room types), else the file's name
  or the ``room_type=`` option says the room type; ``scene_uid`` or ``scene_id`` its id.
- ``doors`` and ``windows`` (optional, (k, 6)): each opening's box centre relative to the
  centroid and its half extents along x, y, z, projected onto the nearest wall.
- ``model_ids`` (optional, written by our export): each box's model in our library.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from haisor_bench.assets import AssetLibrary
from haisor_bench.errors import InputError
from haisor_bench.generators.formats.base import (
    Format, ImportOptions, RawBox, RawRoom, ReadContext, box_openings, declared_room_type, mesh_floor, register_format,
    rows)
from haisor_bench.scene.model import Scene, triangulate
from haisor_bench.scene.categories import CATEGORIES

BOXES = ("class_labels", "translations", "sizes", "angles")
FLOOR = ("floor_plan_vertices", "floor_plan_faces")


def read(path: Path, data: dict, ctx: ReadContext) -> list[RawRoom]:
    source, options = str(path), ctx.options
    room_id = _text(data.get("scene_uid")) or _text(data.get("scene_id")) or path.stem
    missing = [k for k in BOXES + FLOOR if k not in data]
    named = all(k not in data for k in FLOOR) and options.floors is not None  # InstructScene's: no floor
    if missing and not (named and not [k for k in missing if k in BOXES]):
        raise InputError(f"{source}: no {', '.join(missing)} (an ATISS box file has {', '.join(BOXES + FLOOR)}; "
                         "one without its floor needs floors=DIR)")
    labels = class_labels(path, data["class_labels"], data.get("class_names"), options)
    translations = rows(source, data["translations"], 3, "translations")
    sizes = rows(source, data["sizes"], 3, "sizes") * 2.0
    angles = rows(source, data["angles"], 1, "angles")[:, 0]
    if not len(labels) == len(translations) == len(sizes) == len(angles):
        raise InputError(f"{source}: class_labels, translations, sizes and angles have different lengths "
                         f"({len(labels)}, {len(translations)}, {len(sizes)}, {len(angles)})")
    empty = empty_slots(source, data.get("objectness"), len(labels))
    if named:
        known = ctx.floor(room_id, source)
        floor, openings = known.floor, list(known.openings)
        centroid = np.array([known.centroid[0], 0.0, known.centroid[1]])
    else:
        centroid = rows(source, data.get("floor_plan_centroid", np.zeros(3)), 3, "floor_plan_centroid")[0]
        floor = mesh_floor(source, data["floor_plan_vertices"], data["floor_plan_faces"])
        openings = box_openings(source, data, centroid)
    models = [str(m) for m in np.asarray(data["model_ids"]).reshape(-1)] if "model_ids" in data else []
    boxes = [RawBox(label, tuple(t + centroid), tuple(s), float(a), models[i] if i < len(models) else None)
             for i, (label, t, s, a) in enumerate(zip(labels, translations, sizes, angles)) if not empty[i]]
    kind = options.room_type or declared_room_type(_text(data.get("scene_type")), path.stem) or (
        known.room_type if named else None)
    if kind is None:
        raise InputError(f"{source}: scene_type {_text(data.get('scene_type'))!r} and the file's name say no "
                         "room type; add scene_type='bedroom' or 'livingroom' to the file, or room_type=")
    return [RawRoom(room_id, kind, floor, boxes, openings, source, (float(centroid[0]), float(centroid[2])))]


def class_labels(path: Path, raw, names, options: ImportOptions) -> list[str]:
    """Each box's class name from names, indices, or one-hot or score rows."""
    raw = np.asarray(raw)
    if raw.size == 0:
        return []
    if raw.dtype.kind in "US":
        return [str(v) for v in raw.reshape(-1)]
    names = [str(v) for v in np.asarray(names).reshape(-1)] if names is not None else class_names(path, options)
    if raw.ndim == 2:
        if raw.shape[1] == len(names) + 1:
            names = [*names, "empty"]
        elif raw.shape[1] != len(names):
            raise InputError(f"{path}: class_labels has {raw.shape[1]} columns but there are {len(names)} class names")
        index = raw.argmax(axis=-1) if len(raw) else np.zeros(0, dtype=np.int64)
    else:
        index = raw.astype(np.int64).reshape(-1)
    if len(index) and (index.max() >= len(names) or index.min() < 0):
        raise InputError(f"{path}: class index {int(index.max())} but {len(names)} class names")
    return [names[i] for i in index]


def class_names(path: Path, options: ImportOptions) -> list[str]:
    """The class names of ``classes=``, else of a ``dataset_stats.txt`` beside or above the file."""
    candidates = [options.classes] if options.classes else [
        folder / "dataset_stats.txt" for folder in [path.parent, *path.parent.parents][:4]]
    for stats in candidates:
        if stats.is_file():
            try:
                data = json.loads(stats.read_text(encoding="utf-8"))
                names = data["class_labels"] if isinstance(data, dict) else data
                if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
                    raise TypeError("not a list of names")
                return names
            except (json.JSONDecodeError, KeyError, TypeError, UnicodeDecodeError) as exc:
                raise InputError(f"{stats}: no list of class names ({exc})") from None
        if options.classes:
            raise InputError(f"{stats}: no such class list")
    raise InputError(f"{path}: class labels are indices but there is no class_names array in the file, "
                     "no classes= option and no dataset_stats.txt beside it or above it")


def empty_slots(source: str, objectness, n: int) -> np.ndarray:
    """(n,) true where ``objectness`` marks an empty slot (see the module docstring)."""
    if objectness is None:
        return np.zeros(n, dtype=bool)
    values = np.asarray(objectness)
    if values.size != n:
        raise InputError(f"{source}: objectness has {values.size} values for {n} boxes")
    values = values.reshape(-1)
    if values.dtype == bool or np.isin(values, (0, 1)).all():
        return values.astype(bool)
    return values.astype(float) >= 0


def _text(value) -> str:
    return "" if value is None else str(np.asarray(value).reshape(-1)[0]) if np.asarray(value).size else ""


def write(scenes: list[Scene], out: Path, library: AssetLibrary) -> list[Path]:
    """``OUT/ROOM/boxes.npz`` per room, as ATISS's preprocessing lays them out, with our
    category names as ``class_names`` and each box's model as ``model_ids``."""
    written = []
    for scene in scenes:
        vertices2 = scene.room.vertices
        x0, z0, x1, z1 = scene.room.bounds
        centroid = np.array([(x0 + x1) / 2, 0.0, (z0 + z1) / 2])
        vertices = np.column_stack([vertices2[:, 0], np.zeros(len(vertices2)), vertices2[:, 1]])
        objects = scene.objects
        size = np.array([o.size for o in objects], dtype=float).reshape(-1, 3)
        centre = np.array([o.position for o in objects], dtype=float).reshape(-1, 3) + size * [0, 0.5, 0]
        labels = np.eye(len(CATEGORIES))[[CATEGORIES.index(o.category) for o in objects]].reshape(-1, len(CATEGORIES))
        openings = {f"{kind}s": _opening_boxes(scene, kind, centroid) for kind in ("door", "window")}
        folder = Path(out) / scene.id
        folder.mkdir(parents=True, exist_ok=True)
        path = folder / "boxes.npz"
        np.savez_compressed(
            path, class_labels=labels, class_names=np.array(CATEGORIES), translations=centre - centroid,
            sizes=size / 2.0, angles=np.array([[o.yaw] for o in objects], dtype=float).reshape(-1, 1),
            floor_plan_vertices=vertices, floor_plan_faces=triangulate(vertices2), floor_plan_centroid=centroid,
            scene_type=np.array(scene.room_type), scene_id=np.array(scene.id), scene_uid=np.array(scene.id),
            model_ids=np.array([o.asset or "" for o in objects]), **openings)
        written.append(path)
    return written


def _opening_boxes(scene: Scene, kind: str, centroid: np.ndarray) -> np.ndarray:
    """(k, 6): each opening of ``kind`` as a thin box in its wall, centre relative to the centroid, half extents."""
    out = []
    for opening in scene.openings:
        if opening.kind != kind:
            continue
        start, end, inward = opening.span(scene.room)
        mid = (start + end) / 2
        half_x, half_z = np.abs(end - start) / 2 + 0.01 * np.abs(inward)  # 1 cm deep across its wall
        centre = np.array([mid[0], opening.sill + opening.height / 2, mid[1]]) - centroid
        out.append([*centre, half_x, opening.height / 2, half_z])
    return np.array(out, dtype=float).reshape(-1, 6)


FORMAT = register_format(Format(
    "atiss-npz", ".npz", lambda data: isinstance(data, dict) and "class_labels" in data and "translations" in data,
    read, write, "the ATISS family's box lists (ATISS, DiffuScene, InstructScene, PhyScene): ROOM/boxes.npz"))
