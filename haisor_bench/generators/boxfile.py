"""``--gen file:PATH``: rooms from files, to benchmark the output of the official generators.

PATH is one file or a folder of them (read in name order, one list per room type):

- ``*.json``: ``haisor-scene/1`` scenes.
- ``*.npz``: box lists in ATISS's layout, as its ``boxes.npz`` and its ``generate_scenes.py``
  post-processing produce: ``class_labels`` (one-hot or scores per class, or class indices,
  or names), ``translations`` (box centres relative to ``floor_plan_centroid``),
  ``sizes`` (half extents), ``angles`` (yaw about +y), ``floor_plan_vertices`` and
  ``floor_plan_faces`` (the floor mesh), and optionally ``floor_plan_centroid``,
  ``scene_type`` and ``scene_id``/``scene_uid``. The class names come from a
  ``class_names`` array in the file or from ATISS's ``dataset_stats.txt`` (its
  ``class_labels``) beside the file or in a folder above it. Boxes are furnished by
  retrieval as generated rooms are (top-10, paper §7.1); labels with no floor category
  (lamps hanging from the ceiling, ATISS's start and end tokens) are dropped with a warning.
  Optional ``doors`` and ``windows`` arrays (k, 6) hold each opening's box, its centre
  relative to ``floor_plan_centroid`` and its half extents along x, y and z, projected onto
  the nearest wall as ``import-3dfront`` does.
"""

from __future__ import annotations

import json
import sys
import zlib
from pathlib import Path

import numpy as np

from haisor_bench.assets import AssetLibrary, Retriever
from haisor_bench.errors import InputError
from haisor_bench.generators.base import GENERATORS, scene_rng
from haisor_bench.generators.threedfront import floor_outline, room_type_of, wall_openings
from haisor_bench.scene.categories import category_from_label
from haisor_bench.scene.io import load_scene
from haisor_bench.scene.model import Object, Room, Scene
from haisor_bench.training.data import StoredRoom

NPZ_KEYS = ("class_labels", "translations", "sizes", "angles", "floor_plan_vertices", "floor_plan_faces")


def read_atiss_boxes(path: Path, library: AssetLibrary, retriever: Retriever | None, room_type: str | None = None,
                     warn=None) -> Scene:
    """One room from an ATISS box file."""
    path = Path(path)
    warn = warn or (lambda message: print(f"warning: {message}", file=sys.stderr))
    try:
        data = dict(np.load(path, allow_pickle=False))
    except (OSError, ValueError) as exc:
        raise InputError(f"{path}: not a readable .npz file ({exc})") from None
    missing = [k for k in NPZ_KEYS if k not in data]
    if missing:
        raise InputError(f"{path}: no {', '.join(missing)} (an ATISS box file has {', '.join(NPZ_KEYS)})")
    labels = _labels(path, data)
    translations = _rows(path, data, "translations", 3)
    sizes = _rows(path, data, "sizes", 3) * 2.0
    angles = np.asarray(data["angles"], dtype=float).reshape(-1)
    if not len(labels) == len(translations) == len(sizes) == len(angles):
        raise InputError(f"{path}: class_labels, translations, sizes and angles have different lengths")
    centroid = np.asarray(data.get("floor_plan_centroid", np.zeros(3)), dtype=float).reshape(-1)[:3]
    vertices = np.asarray(data["floor_plan_vertices"], dtype=float).reshape(-1, 3)
    faces = np.asarray(data["floor_plan_faces"], dtype=np.int64).reshape(-1, 3)
    if len(faces) == 0 or faces.max() >= len(vertices) or faces.min() < 0:
        raise InputError(f"{path}: floor_plan_faces index outside floor_plan_vertices")
    floor = floor_outline(vertices[faces][:, :, [0, 2]])
    if floor is None:
        raise InputError(f"{path}: the floor plan mesh does not outline a simple polygon")
    kind = room_type or _room_type(path, data)
    rng = scene_rng("file", kind, 0, zlib.crc32(path.name.encode()))  # the same models every time
    counts: dict[str, int] = {}
    objects = []
    for label, t, size, yaw in zip(labels, translations, sizes, angles):
        try:
            category = category_from_label(label)
        except KeyError:
            warn(f"{path.name}: dropped a box of unknown class {label!r}")
            continue
        if category is None:
            warn(f"{path.name}: dropped a {label!r} box, which does not stand on the floor")
            continue
        centre = t + centroid
        size = tuple(float(v) for v in np.maximum(size, 0.01))
        k = counts[category] = counts.get(category, -1) + 1
        asset = retriever.pick(category, size, rng) if retriever is not None else None
        bottom = (float(centre[0]), float(centre[1] - size[1] / 2), float(centre[2]))
        objects.append(Object(f"{category}_{k}", category, bottom, float(yaw), size, asset))
    scene_id = str(data.get("scene_uid", data.get("scene_id", path.stem)))
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    found = [(kind_, centroid + box[:3] + corners * np.abs(box[3:]), f"{key}[{i}]", None)
             for kind_, key in (("door", "doors"), ("window", "windows")) if key in data
             for i, box in enumerate(_rows(path, data, key, 6))]
    dropped: list[str] = []
    openings = wall_openings(Room(floor), found, path.name, dropped)
    for message in dropped:
        warn(message)
    return Scene(scene_id, kind, Room(floor), tuple(objects), openings)


def _labels(path: Path, data: dict) -> list[str]:
    raw = np.asarray(data["class_labels"])
    if raw.dtype.kind in "US":
        return [str(v) for v in raw.reshape(-1)]
    names = _class_names(path, data)
    index = raw.argmax(axis=-1) if raw.ndim == 2 else raw.astype(np.int64).reshape(-1)
    if len(index) and (index.max() >= len(names) or index.min() < 0):
        raise InputError(f"{path}: class index {int(index.max())} but {len(names)} class names")
    return [names[i] for i in index]


def _class_names(path: Path, data: dict) -> list[str]:
    if "class_names" in data:
        return [str(v) for v in np.asarray(data["class_names"]).reshape(-1)]
    for folder in [path.parent, *path.parent.parents][:4]:
        stats = folder / "dataset_stats.txt"
        if stats.is_file():
            try:
                return list(json.loads(stats.read_text(encoding="utf-8"))["class_labels"])
            except (json.JSONDecodeError, KeyError, TypeError) as exc:
                raise InputError(f"{stats}: no class_labels list ({exc})") from None
    raise InputError(f"{path}: class labels are indices but there is no class_names array in the file "
                     "and no dataset_stats.txt beside it or above it")


def _rows(path: Path, data: dict, key: str, width: int) -> np.ndarray:
    rows = np.asarray(data[key], dtype=float)
    if rows.size % width:
        raise InputError(f"{path}: {key} is not a list of {width}-vectors")
    return rows.reshape(-1, width)


def _room_type(path: Path, data: dict) -> str:
    declared = str(data.get("scene_type", "")) or path.stem
    kind = room_type_of(declared)
    if kind is None:
        raise InputError(f"{path}: scene_type {declared!r} is not a bedroom or living room")
    return kind


class FileSource:
    """``--gen file:PATH``: the rooms of the files, in name order, per room type."""

    def __init__(self, path: Path, library: AssetLibrary):
        self.path = Path(path)
        self.name = f"file:{self.path}"
        if not self.path.exists():
            raise InputError(f"{self.path}: no such file or folder")
        self.library = library
        self.retriever = Retriever(library, top_k=10)
        files = sorted(self.path.glob("**/*")) if self.path.is_dir() else [self.path]
        self.files = [f for f in files if f.suffix in (".json", ".npz")]
        if not self.files:
            raise InputError(f"{self.path}: no .json scenes or .npz box files")
        self._by_type: dict[str, list[Scene]] | None = None

    def scenes(self) -> dict[str, list[Scene | Exception]]:
        """The rooms per room type, in name order. A file that cannot be read keeps its place
        as its error, so that its scene fails alone and the others keep their indices: in the
        room type its content declares or its name says (``bedroom-07.json``); one that says
        neither is left out with a warning."""
        if self._by_type is None:
            by_type: dict[str, list[Scene | Exception]] = {}
            for f in self.files:
                try:
                    if f.suffix == ".json":
                        scene = load_scene(f, asset_ids=self.library.ids)
                    else:
                        scene = read_atiss_boxes(f, self.library, self.retriever)
                    by_type.setdefault(scene.room_type, []).append(scene)
                except Exception as exc:  # noqa: BLE001 - the file's scene fails alone
                    kind = _declared_room_type(f)
                    if kind is None:
                        print(f"warning: {exc}; it names no room type, so it is left out", file=sys.stderr)
                    else:
                        by_type.setdefault(kind, []).append(exc)
            self._by_type = by_type
        return self._by_type

    def stored_rooms(self, room_type: str) -> list[StoredRoom]:
        """Every room of the type; a file that cannot be read is a room with its problem."""
        return [StoredRoom(i, room.id, {}) if isinstance(room, Scene)
                else StoredRoom(i, f"{room_type}-{i}", {}, "unreadable or invalid file")
                for i, room in enumerate(self.scenes().get(room_type, []))]

    def scene(self, room_type: str, seed: int, index: int) -> Scene:
        rooms = self.scenes().get(room_type, [])
        if index >= len(rooms):
            raise InputError(f"{self.path}: has {len(rooms)} {room_type} scenes, scene {index} was asked for")
        if isinstance(rooms[index], Exception):
            raise rooms[index]
        return rooms[index]


def _declared_room_type(path: Path) -> str | None:
    """The room type an unreadable file declares (``room_type``, ``scene_type``) or its name says."""
    try:
        if path.suffix == ".json":
            data = json.loads(path.read_text(encoding="utf-8"))
        else:
            with np.load(path, allow_pickle=False) as npz:
                data = {k: str(npz[k]) for k in ("scene_type",) if k in npz.files}
        declared = data.get("room_type") or data.get("scene_type") if isinstance(data, dict) else None
        kind = room_type_of(declared) if isinstance(declared, str) else None
    except Exception:  # noqa: BLE001 - a file too broken to say; its name may
        kind = None
    return kind or room_type_of(path.stem)


@GENERATORS.register("file", "rooms from files: haisor-scene/1 JSON or ATISS box lists (.npz), file:PATH")
def _file(argument: str | None, library: AssetLibrary) -> FileSource:
    if not argument:
        raise InputError("--gen file needs a path: file:PATH")
    return FileSource(Path(argument), library)
