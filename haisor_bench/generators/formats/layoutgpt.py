"""``layoutgpt``: LayoutGPT's 3D layouts (``llm_output/3D/*.json``).

``run_layoutgpt_3d.py`` writes a list of predictions, each ``query_id`` (the ATISS room it
was prompted with, ``HOUSE_ROOM``), ``iter`` and ``object_list``: ``[class name, {length,
width, height, left, top, depth, orientation}]`` pairs. ``length``, ``height`` and ``width``
are the box's full extents along its own x, y and z; ``left`` and ``top`` the x and z of its
centre, measured from the floor's smallest x and smallest z (not from the centroid);
``depth`` the height of its centre; ``orientation`` its yaw about +y in degrees. In pixel
mode (``--unit px --normalize``, the published runs; ``.px`` in the file name) every length is
in pixels of 256 to the room's shorter side (as its ``render_from_files.py`` reads them back);
in metre mode (``.m``) in metres. The unit comes from the file name or ``unit=``; the room,
which the file only names, from ``floors=DIR`` (ATISS's preprocessed rooms, which LayoutGPT
reads too, or rooms ``import-3dfront`` made).
"""

from __future__ import annotations

import json
import math
import re
from collections import Counter
from pathlib import Path

import numpy as np

from haisor_bench.assets import AssetLibrary
from haisor_bench.errors import InputError
from haisor_bench.generators.formats.atiss import write as write_boxes
from haisor_bench.generators.formats.base import (
    Format, RawBox, RawRoom, ReadContext, RoomError, declared_room_type, register_format)
from haisor_bench.paths import write_text_atomic
from haisor_bench.scene.model import Scene

FIELDS = ("length", "width", "height", "left", "top", "depth", "orientation")
PIXELS = 256.0
"""LayoutGPT's pixels to the room's shorter side."""


def unit_of(path: Path, given: str | None) -> str:
    if given:
        return given
    found = re.search(r"\.(px|m)(_[^.]*)?\.json$", path.name)
    if found is None:
        raise InputError(f"{path}: the file's name does not say px or m (LayoutGPT's gpt4.ROOM...k_8.px.json); "
                         "give unit=px or unit=m")
    return found.group(1)


def read(path: Path, data: list, ctx: ReadContext) -> list:
    source, unit = str(path), unit_of(path, ctx.options.unit)
    seen = Counter(str(item.get("query_id", "")) for item in data)
    out = []
    for i, item in enumerate(data):
        room_id = str(item.get("query_id", ""))
        where = f"{source} [{i}: {room_id}]"
        kind = ctx.options.room_type or declared_room_type(room_id, path.stem)
        try:
            floor = ctx.floor(room_id, where)
            x0, z0 = floor.min_corner
            v = np.asarray(floor.floor)
            scale = min(*(v.max(axis=0) - v.min(axis=0))) / PIXELS if unit == "px" else 1.0
            boxes = [_box(where, entry, scale, x0, z0) for entry in item.get("object_list", [])]
        except InputError as exc:
            out.append(RoomError(str(exc), kind))
            continue
        name = room_id if seen[room_id] == 1 else f"{room_id}-{i:04d}"
        out.append(RawRoom(name, floor.room_type or kind, floor.floor, boxes, list(floor.openings), where))
    return out


def _box(where: str, entry, scale: float, x0: float, z0: float) -> RawBox:
    if not (isinstance(entry, list) and len(entry) == 2 and isinstance(entry[0], str) and isinstance(entry[1], dict)):
        raise InputError(f"{where}: an object_list entry is not [class name, {{{', '.join(FIELDS)}}}]")
    label, box = entry
    missing = [k for k in FIELDS if k not in box]
    if missing:
        raise InputError(f"{where}: a {label!r} has no {', '.join(missing)}")
    try:
        b = {k: float(box[k]) for k in FIELDS}
    except (TypeError, ValueError):
        raise InputError(f"{where}: a {label!r} has a value that is not a number") from None
    centre = (x0 + b["left"] * scale, b["depth"] * scale, z0 + b["top"] * scale)
    return RawBox(label, centre, (b["length"] * scale, b["height"] * scale, b["width"] * scale),
                  math.radians(b["orientation"]))


def sniff(data: object) -> bool:
    return (isinstance(data, list) and bool(data) and
            all(isinstance(d, dict) and "object_list" in d and "query_id" in d for d in data))


def write(scenes: list[Scene], out: Path, library: AssetLibrary) -> list[Path]:
    """``OUT/layoutgpt.3d.px.json``: every room as a prediction in pixel mode, with its room
    as ATISS's ``OUT/rooms/ROOM/boxes.npz`` for ``floors=`` (and for LayoutGPT's own tools)."""
    out = Path(out)
    predictions = []
    for scene in scenes:
        x0, z0, x1, z1 = scene.room.bounds
        per_pixel = PIXELS / min(x1 - x0, z1 - z0)
        objects = []
        for o in scene.objects:
            w, h, d = o.size
            x, y, z = o.position
            objects.append([o.category, {
                "length": w * per_pixel, "width": d * per_pixel, "height": h * per_pixel,
                "left": (x - x0) * per_pixel, "top": (z - z0) * per_pixel, "depth": (y + h / 2) * per_pixel,
                "orientation": math.degrees(o.yaw)}])
        predictions.append({"query_id": scene.id, "iter": 0, "prompt": "", "object_list": objects})
    rooms = write_boxes(scenes, out / "rooms", library)
    path = out / "layoutgpt.3d.px.json"
    write_text_atomic(path, json.dumps(predictions, indent=1))
    return [path, *rooms]


FORMAT = register_format(Format("layoutgpt", ".json", sniff, read, write,
                                "LayoutGPT's llm_output/3D/*.json, floors from floors=DIR"))
