"""``holodeck``: Holodeck's and ProcTHOR's houses (AI2-THOR's house JSON).

A house holds ``rooms`` (``id``, ``roomType``, ``floorPolygon``: ``{x, y, z}`` points),
``walls`` (``id``, ``roomId``, ``polygon``: the wall's corners, its two lowest the ends, the
first the start), ``doors`` and ``windows`` (``wall0``, optionally ``wall1`` the same wall
seen from the other room, ``holePolygon``: the lower and upper corners of the hole, x along
``wall0`` from its start, y up from the floor; along ``wall1`` the x is mirrored) and
``objects`` (``assetId``, ``roomId``, ``position``: the centre of the object's box in metres,
``rotation``: ``{x, y, z}`` in degrees, the yaw its ``y``, clockwise seen from above; at 0 the
object faces +z). AI2-THOR is Unity's left-handed frame; ours takes (x, y, z) to
(x, y, −z), the mirror SceneEval's Holodeck conversion makes too, so a yaw ψ becomes π − ψ.

The house does not say how large an asset is: ``sizes=FILE`` maps each ``assetId`` to
``{"size": [x, y, z]}`` (full extents, from Objathor's or ProcTHOR's asset database), with
an optional ``category``; without it the category comes from Holodeck's ``object_name``
(``double bed-0``) or the asset's AI2-THOR type (``Sofa_208_1``, ``Bed|3|1``). Every bedroom
and living room of the house is one of our rooms, its doors and windows kept; the house's
other rooms (kitchens, bathrooms) are left out with a count.
"""

from __future__ import annotations

import math
import re
from collections import Counter
from pathlib import Path

import numpy as np

from haisor_bench.errors import InputError
from haisor_bench.generators.formats.base import (
    Format, RawBox, RawRoom, ReadContext, declared_room_type, hole_corners, load_sizes, register_format)



def read(path: Path, house: dict, ctx: ReadContext) -> list[RawRoom]:
    source = str(path)
    sizes = _sizes(path, ctx)
    objects = [o for o in house.get("objects") or [] if isinstance(o, dict)]
    unknown = sorted({str(o.get("assetId")) for o in objects if o.get("assetId") not in sizes})
    if unknown:
        raise InputError(f"{source}: {len(unknown)} assets have no size in {ctx.options.sizes} (first: {unknown[0]})")
    walls = {w["id"]: w for w in house.get("walls") or [] if isinstance(w, dict) and "id" in w}
    holes = [(kind, h) for kind, key in (("door", "doors"), ("window", "windows")) for h in house.get(key) or []
             if isinstance(h, dict)]
    rooms, others = [], Counter()
    for room in house.get("rooms") or []:
        kind = declared_room_type(str(room.get("roomType", "")), str(room.get("id", "")))
        if kind is None:
            others[str(room.get("roomType"))] += 1
            continue
        room_id = str(room.get("id"))
        floor = tuple((float(p["x"]), -float(p["z"])) for p in room.get("floorPolygon") or [])
        boxes = [_box(source, o, sizes[o["assetId"]]) for o in objects if str(o.get("roomId")) == room_id]
        openings = [found for k, hole in holes for found in _openings(k, hole, walls, room_id)]
        name = f"{house.get('id') or path.stem}-{room_id}".replace(" ", "-")
        rooms.append(RawRoom(name, ctx.options.room_type or kind, floor, boxes, openings, f"{source} [room {room_id}]"))
    if others:
        ctx.warn(f"{source}: left out " + ", ".join(f"{n} {t}" for t, n in sorted(others.items())) +
                 " (not a bedroom or living room)")
    return rooms


def _sizes(path: Path, ctx: ReadContext) -> dict:
    if ctx.options.sizes is None:
        raise InputError(f"{path}: a house names its assets, not their sizes; give sizes=FILE (a JSON map of "
                         "assetId → {\"size\": [x, y, z]}, from the asset database)")
    return load_sizes(ctx.options.sizes, category=False)


def _box(source: str, obj: dict, asset: dict) -> RawBox:
    try:
        p = obj["position"]
        centre = (float(p["x"]), float(p["y"]), -float(p["z"]))
        yaw = math.pi - math.radians(float((obj.get("rotation") or {}).get("y", 0.0)))
    except (KeyError, TypeError, ValueError):
        raise InputError(f"{source}: object {obj.get('id')!r} has no position {{x, y, z}} of numbers") from None
    return RawBox(asset.get("category") or _thor_type(obj), centre, tuple(float(v) for v in asset["size"]),
                  math.atan2(math.sin(yaw), math.cos(yaw)))


def _thor_type(obj: dict) -> str:
    """Holodeck's ``object_name`` without its number, else the asset's or id's AI2-THOR type."""
    if isinstance(obj.get("object_name"), str):
        return re.sub(r"-\d+$", "", obj["object_name"])
    for key in ("assetId", "id"):
        if isinstance(obj.get(key), str) and obj[key]:
            return re.split(r"[|_]", obj[key])[0]
    return "unknown"


def _openings(kind: str, hole: dict, walls: dict, room_id: str) -> list:
    """The hole as a thin box in our frame, if it is in a wall of the room."""
    for key, mirrored in (("wall0", False), ("wall1", True)):
        wall = walls.get(hole.get(key))
        if wall is None or str(wall.get("roomId")) != room_id:
            continue
        corners, span = wall.get("polygon") or [], hole.get("holePolygon") or []
        if len(corners) < 2 or len(span) < 2:
            return []
        low = min(float(c["y"]) for c in corners)
        ends = [np.array([float(c["x"]), -float(c["z"])]) for c in corners if float(c["y"]) == low][:2]
        if len(ends) < 2:
            return []
        (start, end), (lo, hi) = ends, span[:2]
        length = float(np.linalg.norm(end - start))
        u0, u1 = sorted(float(v["x"]) for v in (lo, hi))
        if mirrored:
            u0, u1 = length - u1, length - u0
        v0, v1 = sorted(float(v["y"]) for v in (lo, hi))
        return [(kind, hole_corners(start, end, (u0, u1), (v0, v1)), str(hole.get("id", kind)), None)]
    return []


def sniff(data: object) -> bool:
    return (isinstance(data, dict) and isinstance(data.get("rooms"), list) and "objects" in data and "walls" in data
            and all(isinstance(r, dict) and "floorPolygon" in r for r in data["rooms"]))


FORMAT = register_format(Format("holodeck", ".json", sniff, read, None,
                                "Holodeck's and ProcTHOR's house JSON (AI2-THOR), sizes from sizes=FILE"))
