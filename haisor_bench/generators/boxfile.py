"""``--gen file:PATH[?key=value&...]``: rooms from files, to benchmark other systems' rooms.

PATH is one file or a folder of them (``.json`` and ``.npz``, read in name order); each
file's format is detected from its content (``generators/formats``: our ``haisor-scene/1``,
the ATISS family's box lists, PhyScene's result JSON, LayoutGPT's layouts, SceneEval's scene
states), or named with ``format=NAME``. The options after ``?`` say what a file may not
(``ImportOptions``): ``format``, ``floors`` (where rooms that a file only names are found),
``sizes`` (model sizes and classes), ``classes`` (the class names of index labels), ``unit``
(LayoutGPT's) and ``room_type``. Boxes are furnished by retrieval as generated rooms are
(top-10, paper §7.1).
"""

from __future__ import annotations

import sys
from pathlib import Path

from haisor_bench.assets import AssetLibrary, Retriever
from haisor_bench.errors import InputError
from haisor_bench.generators.base import GENERATORS
from haisor_bench.generators.formats import SUFFIXES, ImportOptions, ReadContext, RoomError, read_rooms
from haisor_bench.generators.formats.base import counted, declared_room_type
from haisor_bench.scene.model import Scene
from haisor_bench.training.data import StoredRoom

ROOM_NAMES = {"bedroom": ("bedroom", "bedrooms"), "livingroom": ("living room", "living rooms")}


class FileSource:
    """The readable rooms of the files, in name order (and a file's own order), per room type."""

    def __init__(self, path: Path, library: AssetLibrary, options: ImportOptions = ImportOptions(), warn=None):
        self.path = Path(path)
        self.options = options
        query = options.query()
        self.name = f"file:{self.path}" + (f"?{query}" if query else "")
        if not self.path.exists():
            raise InputError(f"{self.path}: no such file or folder")
        self.library = library
        self.retriever = Retriever(library, top_k=10)
        self.warn = warn or (lambda message: print(f"warning: {message}", file=sys.stderr))
        files = sorted(p for p in self.path.glob("**/*") if p.is_file()) if self.path.is_dir() else [self.path]
        self.files = [f for f in files if f.suffix in SUFFIXES and f.name != "sizes.json"]
        if not self.files:
            raise InputError(f"{self.path}: no room files (.json or .npz)")
        self._by_type: dict[str, list[Scene]] | None = None
        self.unreadable: list[RoomError] = []
        """The rooms that could not be read, each listed once when the files are read."""
        self.summary = ""
        """What the files gave, once read: rooms per type, rooms left out, boxes dropped."""

    def scenes(self) -> dict[str, list[Scene]]:
        """The rooms per room type that can be read. Every one that cannot is one line (the
        file, the room, the problem) and left out; a source of one file that cannot be read
        is that line as an error."""
        if self._by_type is None:
            context = ReadContext(self.options, self.library, self.warn)
            by_type: dict[str, list[Scene]] = {}
            for f in self.files:
                try:
                    rooms = read_rooms(f, context, self.retriever)
                except InputError as exc:
                    if len(self.files) == 1:
                        raise
                    rooms = [RoomError(str(exc), self.options.room_type or declared_room_type(f.stem))]
                for room in rooms:
                    if isinstance(room, Scene):
                        by_type.setdefault(room.room_type, []).append(room)
                    else:
                        self.warn(f"left out: {room}")
                        self.unreadable.append(room)
            self._by_type = by_type
            self.summary = import_summary(self.name, len(self.files), by_type, len(self.unreadable), context.dropped)
            if context.dropped or self.unreadable:
                self.warn(self.summary)
        return self._by_type

    def counts(self) -> dict[str, int]:
        """Rooms per room type that can be read."""
        return {kind: len(rooms) for kind, rooms in self.scenes().items()}

    def stored_rooms(self, room_type: str) -> list[StoredRoom]:
        """Every room of the type: the readable ones by their scene index, then the ones
        that cannot be read, with their problem (index −1)."""
        rooms = [StoredRoom(i, room.id, {}) for i, room in enumerate(self.scenes().get(room_type, []))]
        return rooms + [StoredRoom(-1, f"{room_type}-unreadable-{k}", {}, "unreadable or invalid file")
                        for k, room in enumerate(self.unreadable) if room.room_type == room_type]

    def scene(self, room_type: str, seed: int, index: int) -> Scene:
        rooms = self.scenes().get(room_type, [])
        if index >= len(rooms):
            raise InputError(f"{self.path}: has {len(rooms)} {room_type} scenes, scene {index} was asked for")
        return rooms[index]


def import_summary(name: str, files: int, by_type: dict[str, list[Scene]], unreadable: int, dropped) -> str:
    """``file:X: 12 bedrooms and 3 living rooms from 15 files; 1 room left out; dropped 4 'pendant_lamp' …``."""
    rooms = " and ".join(f"{len(scenes)} {ROOM_NAMES[kind][len(scenes) != 1]}" for kind, scenes in by_type.items())
    line = f"{name}: {rooms or 'no rooms'} from {files} file{'s' * (files != 1)}"
    if unreadable:
        line += f"; {unreadable} room{'s' * (unreadable != 1)} left out (unreadable)"
    return line + (f"; dropped {counted(dropped)}" if dropped else "")


def parse_file_spec(argument: str) -> tuple[Path, ImportOptions]:
    """``PATH[?key=value&...]`` → the path and its options."""
    path, _, query = argument.partition("?")
    return Path(path), ImportOptions.parse(query, f"file:{argument}")


@GENERATORS.register("file", "rooms from files in any format the suite reads, file:PATH[?format=NAME&...]")
def _file(argument: str | None, library: AssetLibrary) -> FileSource:
    if not argument:
        raise InputError("--gen file needs a path: file:PATH")
    path, options = parse_file_spec(argument)
    return FileSource(path, library, options)
