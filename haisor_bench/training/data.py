"""Training data: which rooms of a scene source a training may use, and the record of it.

Every training takes its rooms from one source (``--data SOURCE``):

- ``designer`` is *procedural*: rooms by seed and index, as many as asked for. Its split is
  by seed: a training learns from rooms of its ``--seed`` and is measured on the held-out
  seeds of ``heldout.py``.
- ``3dfront:DIR`` and ``file:PATH`` are *stored*: a fixed set of rooms, each with an id.
  Each room type's rooms are split once into train, val and test:

  * by a split file in ATISS's format (``--splits FILE``, its ``*_threed_front_splits.csv``:
    one ``ROOM_ID,SPLIT`` row per room, SPLIT one of ``train``, ``val``, ``test``). A room
    matches a row by its scene id or by the 3D-FRONT room id its import recorded (ATISS's
    ``MasterBedroom-28057``); a room no row names is skipped, as ATISS's loader drops it;
  * otherwise by a stable hash of the room id: u = the first 8 bytes of SHA-256(id) over
    2^64; train where u < 0.8, val where u < 0.9, test above (``SPLIT_SHARES``).

  ATISS's invalid-room list (``--invalid-rooms FILE``, one room id per line) and
  blacklisted-model list (``--blacklist FILE``, one 3D-FUTURE model id per line, matched
  against the models the import recorded for each room) drop rooms the same way. Every
  skipped room is counted with its reason.

No training accepts a room of its source's test split (``TrainingData.rooms``); the test
split is what a training measures what it ships on, and what the benchmark's tables are
generated on. A manifest entry's ``data`` says which rooms a checkpoint saw:
``TrainingData.entry``.
"""

from __future__ import annotations

import csv
import hashlib
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Protocol

from haisor_bench.errors import InputError
from haisor_bench.manifest import file_sha256, read_manifest
from haisor_bench.training.heldout import refuse_test_split

SPLITS = ("train", "val", "test")
SPLIT_SHARES = (0.8, 0.1, 0.1)
"""The hash split's shares of train, val and test."""
PROCEDURAL = "designer"
"""The one procedural source a training can take."""


@dataclass(frozen=True)
class DataSettings:
    """What ``--data``, ``--splits``, ``--invalid-rooms`` and ``--blacklist`` said."""

    source: str = PROCEDURAL
    splits: str | None = None
    """An ATISS split file (its path as given, resolved)."""
    invalid_rooms: str | None = None
    blacklist: str | None = None

    @property
    def procedural(self) -> bool:
        return self.source == PROCEDURAL

    def files(self) -> dict[str, str | None]:
        return {"splits": self.splits, "invalid_rooms": self.invalid_rooms, "blacklist": self.blacklist}

    @classmethod
    def from_options(cls, source: str, splits: Path | None = None, invalid_rooms: Path | None = None,
                     blacklist: Path | None = None) -> DataSettings:
        """The settings of the command line's options; the lists need a stored source."""
        files = {"--splits": splits, "--invalid-rooms": invalid_rooms, "--blacklist": blacklist}
        given = [flag for flag, path in files.items() if path is not None]
        if source == PROCEDURAL and given:
            raise InputError(f"{', '.join(given)}: the designer's rooms are split by seed; "
                             "a split file or a list applies to a source of stored rooms (--data 3dfront:DIR)")
        for flag, path in files.items():
            if path is not None and not Path(path).is_file():
                raise InputError(f"{flag} {path}: no such file")
        resolve = lambda p: str(Path(p).resolve()) if p is not None else None  # noqa: E731
        kind, _, path = source.partition(":")
        if path:  # what a checkpoint records must mean the same from any folder
            source = f"{kind}:{resolve(path)}"
        return cls(source, resolve(splits), resolve(invalid_rooms), resolve(blacklist))


@dataclass(frozen=True)
class StoredRoom:
    """One room of a stored source, as the split sees it."""

    index: int
    """The room's scene index in its source (``source.scene(room_type, seed, index)``); −1
    for a room that cannot be read."""
    id: str
    """The scene id, or the file's name when it cannot be read."""
    info: dict = field(default_factory=dict)
    """What the import recorded of it: ``instanceid`` (the 3D-FRONT room id), ``models``."""
    problem: str | None = None
    """Why the room cannot be used (an unreadable or invalid file), or None."""


class StoredSource(Protocol):
    """A scene source of stored rooms: every room of a type, readable or not, in the
    source's order."""

    name: str

    def stored_rooms(self, room_type: str) -> list[StoredRoom]: ...


def is_stored(source: Any) -> bool:
    return callable(getattr(source, "stored_rooms", None))


@dataclass(frozen=True)
class Split:
    """One room type's rooms of a stored source, split."""

    room_type: str
    indices: dict[str, tuple[int, ...]]
    """Split name → the source indices of its rooms, in the source's order."""
    ids: dict[str, tuple[str, ...]]
    skipped: dict[str, int]
    """Reason → rooms skipped for it."""

    def count(self, name: str) -> int:
        return len(self.indices[name])

    @property
    def total(self) -> int:
        return sum(map(len, self.indices.values()))

    def summary(self, source: str) -> str:
        """``3dfront:DIR bedrooms: 230 rooms (184 train, 23 val, 23 test), skipped 4: 3 …``."""
        parts = ", ".join(f"{self.count(s)} {s}" for s in SPLITS)
        line = f"{source} {plural(self.room_type)}: {self.total:,} rooms ({parts})"
        if self.skipped:
            reasons = ", ".join(f"{n:,} {reason}" for reason, n in sorted(self.skipped.items(), key=lambda kv: -kv[1]))
            line += f", skipped {sum(self.skipped.values()):,}: {reasons}"
        return line


def plural(room_type: str) -> str:
    return {"livingroom": "living rooms"}.get(room_type, f"{room_type}s")


def hash_split(room_id: str) -> str:
    """The split of a room by the SHA-256 of its id."""
    u = int.from_bytes(hashlib.sha256(room_id.encode("utf-8")).digest()[:8], "big") / 2**64
    edges = [sum(SPLIT_SHARES[:k + 1]) for k in range(len(SPLITS))]
    return next(name for name, edge in zip(SPLITS, edges) if u < edge)


def id_parity(room_id: str) -> int:
    """A stored room's half (0 → A, 1 → B): the parity of bytes 8–15 of SHA-256(id),
    independent of its split. The designer's rooms take their index's parity instead."""
    return int.from_bytes(hashlib.sha256(room_id.encode("utf-8")).digest()[8:16], "big") % 2


def read_split_file(path: str | Path) -> dict[str, str]:
    """Room id → split of an ATISS split file; a malformed row is one line of bad input."""
    path = Path(path)
    out: dict[str, str] = {}
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            for line, row in enumerate(csv.reader(fh), 1):
                if not row or not "".join(row).strip():
                    continue
                if len(row) != 2 or row[1].strip() not in SPLITS:
                    raise InputError(f"{path}:{line}: not a ROOM_ID,SPLIT row with SPLIT one of "
                                     f"{', '.join(SPLITS)} ({','.join(row)[:80]!r})")
                room, split = row[0].strip(), row[1].strip()
                if out.get(room, split) != split:
                    raise InputError(f"{path}:{line}: room {room!r} is in both {out[room]} and {split}")
                out[room] = split
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the split file ({type(exc).__name__})") from None
    return out


def read_id_list(path: str | Path) -> frozenset[str]:
    """The ids of a list file (ATISS's invalid rooms, its blacklisted models): one per line."""
    try:
        return frozenset(line.strip() for line in Path(path).read_text(encoding="utf-8").splitlines() if line.strip())
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the list ({type(exc).__name__})") from None


def write_split_file(path: Path, splits: Iterable[Split]) -> None:
    """The rooms of ``splits`` in ATISS's format (one ``ROOM_ID,SPLIT`` row each), written
    atomically."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    tmp.write_text("".join(f"{room_id},{name}\n" for split in splits for name in SPLITS for room_id in split.ids[name]),
                   encoding="utf-8")
    tmp.replace(path)


def split_rooms(rooms: Sequence[StoredRoom], room_type: str, settings: DataSettings) -> Split:
    """Split one room type's stored rooms as ``settings`` say (module docstring)."""
    assigned = read_split_file(settings.splits) if settings.splits else None
    invalid = read_id_list(settings.invalid_rooms) if settings.invalid_rooms else frozenset()
    blacklist = read_id_list(settings.blacklist) if settings.blacklist else frozenset()
    indices: dict[str, list[int]] = {name: [] for name in SPLITS}
    ids: dict[str, list[str]] = {name: [] for name in SPLITS}
    skipped: Counter[str] = Counter()
    seen: set[str] = set()
    for room in rooms:
        names = {room.id, room.info.get("instanceid")} - {None}
        if room.problem is not None:
            skipped[room.problem] += 1
            continue
        if room.id in seen:
            skipped["duplicate id"] += 1
            continue
        seen.add(room.id)
        if names & invalid:
            skipped["invalid room (--invalid-rooms)"] += 1
            continue
        if blacklist.intersection(room.info.get("models", ())):
            skipped["blacklisted model (--blacklist)"] += 1
            continue
        if assigned is None:
            name = hash_split(room.id)
        else:
            found = [assigned[n] for n in sorted(names) if n in assigned]
            if not found:
                skipped["not in the split file"] += 1
                continue
            name = found[0]
        indices[name].append(room.index)
        ids[name].append(room.id)
    return Split(room_type, {k: tuple(v) for k, v in indices.items()}, {k: tuple(v) for k, v in ids.items()},
                 dict(skipped))


def ids_sha256(ids: Iterable[str]) -> str:
    """SHA-256 of the sorted ids, one per line: which rooms, whatever their order."""
    return hashlib.sha256("".join(f"{i}\n" for i in sorted(ids)).encode("utf-8")).hexdigest()


class TrainingData:
    """The data of a training: its source and, for a stored source, each room type's split.

    Args:
        settings: the command line's data options.
        source: the scene source ``settings.source`` names (built by the caller, which
            knows the registry of sources).
        room_types: every room type there is (the dataset's record covers them all).
        scenes: ``scenes(spec, room_type, seed, indices, description)``, the rooms of a
            source (``TrainContext.scenes``).
        log: receives each room type's split summary when it is first made.
    """

    def __init__(self, settings: DataSettings, source: Any, room_types: Sequence[str],
                 scenes: Callable[[str, str, int, Sequence[int], str], list] | None = None,
                 log: Callable[[str], None] = print):
        if not settings.procedural and not is_stored(source):
            raise InputError(f"--data {settings.source}: a training takes designer rooms or stored rooms "
                             "(3dfront:DIR, file:PATH), not the rooms of a generator")
        self.settings, self.source, self.room_types, self.scenes, self.log = settings, source, tuple(room_types), \
            scenes, log
        self._splits: dict[str, Split] = {}
        self._dataset: dict | None = None

    @property
    def procedural(self) -> bool:
        return self.settings.procedural

    @property
    def source_word(self) -> str:
        return self.settings.source

    def split(self, room_type: str) -> Split:
        """The room type's split, made once (and its summary logged); a room type the source
        lacks is bad input."""
        if self.procedural:
            raise ValueError("the designer's rooms are split by seed")
        if room_type not in self._splits:
            split = split_rooms(self.source.stored_rooms(room_type), room_type, self.settings)
            if split.total == 0:
                raise InputError(f"{self.source_word} has no {room_type} rooms"
                                 + (f" ({split.summary(self.source_word)})" if split.skipped else ""))
            self._splits[room_type] = split
            self.log(split.summary(self.source_word))
        return self._splits[room_type]

    def indices(self, room_type: str, name: str, needs: int = 1, what: str = "training",
                select: Callable[[str], bool] | None = None) -> list[int]:
        """Source indices of the split ``name``'s rooms (those whose id ``select`` keeps); at
        least ``needs`` of them, or one line naming how many there are. A training reaches
        the test split only through ``test_rooms``, its measurement."""
        if name not in SPLITS:
            raise ValueError(f"unknown split {name!r}")
        split = self.split(room_type)
        chosen = [i for i, room_id in zip(split.indices[name], split.ids[name]) if select is None or select(room_id)]
        if len(chosen) < needs:
            raise InputError(f"{what}: {self.source_word} has {len(chosen)} {plural(room_type)} in its {name} split"
                             f"{' (of this half)' if select else ''}, {needs} needed")
        return chosen

    def rooms(self, room_type: str, name: str, limit: int | None = None, needs: int = 1, what: str = "training",
              select: Callable[[str], bool] | None = None) -> list:
        """The first ``limit`` rooms of a train or val split (``indices``), as scenes."""
        refuse_test_split(name, self.source_word, what)
        chosen = self.indices(room_type, name, needs, what, select)[:limit]
        return self.scenes(self.source_word, room_type, 0, chosen, f"{self.source_word} {plural(room_type)} ({name})")

    def test_rooms(self, room_type: str, limit: int | None = None, needs: int = 1, what: str = "measurement") -> list:
        """The first ``limit`` rooms of the test split: what a training measures what it
        ships on, never what it learns from."""
        chosen = self.indices(room_type, "test", needs, what)[:limit]
        return self.scenes(self.source_word, room_type, 0, chosen,
                           f"{self.source_word} {plural(room_type)} (test)")

    def dataset(self) -> dict:
        """What identifies the data (the same for every checkpoint trained on it): the
        source, and for a stored source the hash of every room id, the rooms per type in
        the splits and the split's and lists' hashes."""
        if self.procedural:
            return {"source": PROCEDURAL}
        if self._dataset is None:
            room_types = sorted(self.room_types)
            every = [room.id for room_type in room_types for room in self.source.stored_rooms(room_type)]
            counts = {room_type: self.split(room_type).total for room_type in room_types if self._has(room_type)}
            self._dataset = {"source": self.source_word, "rooms_sha256": ids_sha256(every), "rooms": counts,
                             "split": "file" if self.settings.splits else "hash",
                             **{f"{k}_sha256": file_sha256(v) if v else None for k, v in self.settings.files().items()}}
        return dict(self._dataset)

    def entry(self, room_type: str, parts: dict[str, Sequence[str]], **details) -> dict:
        """A manifest entry's ``data``: the dataset, the settings, and for each part of the
        training (``train``, ``val``, ``test``: the rooms it learned from, validated on and
        was measured on) how many rooms and the hash of their ids, with the recipe's
        ``details``."""
        return {"dataset": self.dataset(), "settings": asdict(self.settings), "room_type": room_type,
                **{name: {"rooms": len(ids), "room_ids_sha256": ids_sha256(ids)} for name, ids in parts.items()},
                **details}

    def require_same(self, checkpoint: Path, what: str) -> None:
        """A model a training builds on (a generator, a regressor) must come from the same
        data: its manifest entry's dataset, or designer rooms for a checkpoint without one."""
        checkpoint = Path(checkpoint)
        theirs = dataset_of(read_manifest(checkpoint.parent).get(checkpoint.name)) or {"source": PROCEDURAL}
        ours = self.dataset()
        if dataset_key(theirs) != dataset_key(ours):
            raise InputError(f"{what} {checkpoint} was trained on {describe_dataset(theirs)}, not on this training's "
                             f"{describe_dataset(ours)}: train it on --data {self.source_word} first")

    def _has(self, room_type: str) -> bool:
        try:
            self.split(room_type)
            return True
        except InputError:
            return False


def dataset_of(entry: dict | None) -> dict | None:
    """The dataset a manifest entry records (None for an entry without one)."""
    data = (entry or {}).get("data")
    return data.get("dataset") if isinstance(data, dict) else None


def dataset_key(dataset: dict | None) -> tuple:
    """What makes two datasets the same data: the kind of source and, for stored rooms,
    their ids, counts, split and lists, wherever the folder is."""
    if dataset is None:
        return ("unrecorded",)
    kind = str(dataset.get("source", "")).partition(":")[0]
    return (kind, *sorted((k, str(v)) for k, v in dataset.items() if k != "source"))


def describe_dataset(dataset: dict | None) -> str:
    """``designer rooms`` or ``3dfront:DIR: 3,912 bedrooms, 2,100 living rooms, split by …``."""
    if dataset is None:
        return "unrecorded data"
    if dataset.get("source") == PROCEDURAL:
        return "designer rooms"
    counts = ", ".join(f"{n:,} {plural(room_type)}" for room_type, n in dataset.get("rooms", {}).items())
    how = (f"split by file (SHA-256 {dataset['splits_sha256'][:12]}…)" if dataset.get("split") == "file"
           else "split by the SHA-256 of the room ids (80/10/10)")
    lists = [name for name in ("invalid_rooms", "blacklist") if dataset.get(f"{name}_sha256")]
    return f"{dataset['source']}: {counts}, {how}" + (f", with {' and '.join(lists)} lists" if lists else "")


def checkpoint_dataset(path: str | Path) -> dict | None:
    """The dataset the manifest beside a checkpoint records for it (None: no entry)."""
    path = Path(path)
    return dataset_of(read_manifest(path.parent).get(path.name))


def trained_on(datasets: dict[str, dict | None]) -> str:
    """What a run's checkpoints (file name → dataset) were trained on, in words: one
    dataset, or each file's when they differ."""
    keys = {dataset_key(d) for d in datasets.values()}
    if not datasets:
        return "no trained model"
    if len(keys) == 1:
        return describe_dataset(next(iter(datasets.values())))
    return "mixed data: " + "; ".join(f"{name} on {describe_dataset(d)}" for name, d in sorted(datasets.items()))
