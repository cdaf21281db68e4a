"""``physcene``: PhyScene's result JSON, the rooms its evaluation samples and scores.

``scripts/eval/calc_ckl.py`` with ``evaluation.save_result`` writes every sampled room of a
run into one file (``evaluation.jsonname``): ``class_labels`` (rooms × slots × classes,
the raw class channels whose largest is the slot's class, the last one the empty class),
``translations`` (box centres relative to the room's ``floor_plan_centroid``, y up,
metres), ``sizes`` (half extents), ``angles`` (yaw about +y in radians, rooms × slots × 1),
``objectness`` (the empty class's channel: a slot is empty where it is ≥ 0), ``objfeats_32``
(unused here) and ``scene_ids``: the 3D-FRONT room each sample was made for
(``MasterBedroom-2679``), whose floor the file does not hold. The floors come from
``floors=DIR``, a folder of ATISS's preprocessed rooms or of rooms ``import-3dfront`` made;
the class names from ``classes=`` or ATISS's ``dataset_stats.txt`` beside or above the file.
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np

from haisor_bench.errors import InputError
from haisor_bench.generators.formats.atiss import class_labels, empty_slots
from haisor_bench.generators.formats.base import (
    Format, RawBox, RawRoom, ReadContext, RoomError, declared_room_type, register_format, rows)

KEYS = ("class_labels", "translations", "sizes", "angles", "scene_ids")


def read(path: Path, data: dict, ctx: ReadContext) -> list:
    source = str(path)
    scene_ids = data["scene_ids"]
    if not isinstance(scene_ids, list) or not all(isinstance(s, str) for s in scene_ids):
        raise InputError(f"{source}: scene_ids is not a list of room ids")
    n, seen = len(scene_ids), Counter(scene_ids)
    arrays = {}
    for key in ("class_labels", "translations", "sizes", "angles", "objectness"):
        if key not in data:
            continue
        try:
            arrays[key] = np.asarray(data[key], dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"{source}: {key} is not a rooms × slots array of numbers") from None
        if arrays[key].ndim != 3 or len(arrays[key]) != n:
            raise InputError(f"{source}: {key} is not {n} rooms × slots × values (shape {arrays[key].shape})")
    out = []
    for i, room_id in enumerate(scene_ids):
        where = f"{source} [{i}: {room_id}]"
        kind = ctx.options.room_type or declared_room_type(room_id, path.stem)
        try:
            floor = ctx.floor(room_id, where)
            labels = class_labels(path, arrays["class_labels"][i], None, ctx.options)
            t = rows(where, arrays["translations"][i], 3, "translations")
            s = rows(where, arrays["sizes"][i], 3, "sizes")
            a = rows(where, arrays["angles"][i], 1, "angles")[:, 0]
            if not len(labels) == len(t) == len(s) == len(a):
                raise InputError(f"{where}: class_labels, translations, sizes and angles have different "
                                 "numbers of slots")
            empty = empty_slots(where, arrays["objectness"][i] if "objectness" in arrays else None, len(labels))
        except InputError as exc:
            out.append(RoomError(str(exc), kind))
            continue
        cx, cz = floor.centroid
        boxes = [RawBox(label, (cx + t[k, 0], t[k, 1], cz + t[k, 2]), tuple(2.0 * s[k]), float(a[k]))
                 for k, label in enumerate(labels) if not empty[k]]
        name = room_id if seen[room_id] == 1 else f"{room_id}-{i:04d}"
        out.append(RawRoom(name, floor.room_type or kind, floor.floor, boxes, list(floor.openings),
                           where, (cx, cz)))
    return out


def sniff(data: object) -> bool:
    return isinstance(data, dict) and all(k in data for k in KEYS)


FORMAT = register_format(Format("physcene", ".json", sniff, read, None,
                                "PhyScene's result JSON (calc_ckl.py save_result), floors from floors=DIR"))
