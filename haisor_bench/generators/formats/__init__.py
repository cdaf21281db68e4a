"""Room files of other systems, read by ``--gen file:PATH`` and written by ``export``.

One module per format, each registering a ``Format`` (how to recognise its decoded content,
read it into plain rooms, and write it); ``read_rooms`` detects the format of a file from
its content (or takes ``format=NAME``) and furnishes its rooms as scenes.
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import numpy as np

from haisor_bench.assets import Retriever
from haisor_bench.errors import InputError
from haisor_bench.generators.formats import atiss, haisor, holodeck, layoutgpt, physcene, sceneeval  # noqa: F401
from haisor_bench.generators.formats.base import (
    FORMATS, Format, ImportOptions, RawRoom, ReadContext, RoomError, furnish)
from haisor_bench.scene.model import Scene

SUFFIXES = (".json", ".npz")


def decode(path: Path) -> object:
    """A file's content: the JSON value of a ``.json``, the arrays of a ``.npz``."""
    try:
        if path.suffix == ".npz":
            with np.load(path, allow_pickle=False) as npz:
                return {key: npz[key] for key in npz.files}
        return json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise InputError(f"{path}: not valid JSON (line {exc.lineno}: {exc.msg})") from None
    except (OSError, ValueError, EOFError, UnicodeDecodeError, zipfile.BadZipFile) as exc:
        raise InputError(f"{path}: cannot be read ({exc})") from None


def detect(path: Path, content: object, options: ImportOptions) -> Format:
    """The format ``options`` names, or the one format whose content this is."""
    if options.format:
        fmt = FORMATS.get(options.format)
        if fmt.suffix != path.suffix:
            raise InputError(f"{path}: format {fmt.name} is a {fmt.suffix} file")
        if not fmt.sniff(content):
            raise InputError(f"{path}: not a {fmt.name} file ({fmt.description})")
        return fmt
    found = [f for f in FORMATS.entries() if f.suffix == path.suffix and f.sniff(content)]
    if not found:
        known = ", ".join(f"{f.name} ({f.suffix})" for f in FORMATS.entries())
        raise InputError(f"{path}: not a room file of a known format (known: {known})")
    if len(found) > 1:
        raise InputError(f"{path}: could be {' or '.join(f.name for f in found)}; say which with format=NAME")
    return found[0]


def read_rooms(path: Path, ctx: ReadContext, retriever: Retriever | None) -> list[Scene | RoomError]:
    """The rooms of one file as scenes, in the file's order; a room of a many-room file that
    cannot be read keeps its place as its error. A file that cannot be read raises."""
    path = Path(path)
    content = decode(path)
    fmt = detect(path, content, ctx.options)
    out: list[Scene | RoomError] = []
    for room in fmt.read(path, content, ctx):
        if isinstance(room, RawRoom):
            try:
                room = furnish(room, ctx.library, retriever, ctx.warn, ctx.dropped)
            except InputError as exc:
                room = RoomError(str(exc), room.room_type)
        out.append(room)
    return out


def writers() -> dict[str, Format]:
    """The formats ``export`` can write, by name."""
    return {f.name: f for f in FORMATS.entries() if f.write is not None}


__all__ = ["FORMATS", "Format", "ImportOptions", "ReadContext", "RoomError", "SUFFIXES", "decode", "detect",
           "read_rooms", "writers"]
