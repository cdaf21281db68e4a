"""Where the embedded defaults live, which names from data may name files, and how files
are written (atomically, so a reader never sees half of one). Everything is found relative
to the package, so a clone works wherever it is checked out; every command takes an option
to look elsewhere."""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

from haisor_bench.errors import InputError

NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,127}")
"""What a scene id, an object id or another name from data may be: letters, digits, ``_``,
``.`` and ``-``, at most 128, not starting with ``.`` or ``-``. Such a name never leaves
the folder it is joined to."""


def repo_root() -> Path:
    return Path(__file__).resolve().parent.parent


def assets_dir() -> Path:
    """The repository's ``assets/``: the bundled furniture library and the checkpoints."""
    return repo_root() / "assets"


def bundled_library_dir() -> Path:
    return assets_dir() / "partnet_mobility"


def library_model_ids(library_dir: Path) -> frozenset[str]:
    """Model ids of a PartNet-Mobility-layout folder: its sub-folders with a mobility.urdf."""
    if not library_dir.is_dir():
        return frozenset()
    return frozenset(p.name for p in library_dir.iterdir() if (p / "mobility.urdf").is_file())


def inside(folder: Path, name: str, suffix: str = "") -> Path:
    """``folder / (name + suffix)`` for a ``name`` taken from data (a scene id): refused
    unless the name is a ``NAME`` and the path resolves to a file directly in ``folder``."""
    path = folder / f"{name}{suffix}"
    if not NAME.fullmatch(name) or path.resolve().parent != folder.resolve():
        raise InputError(f"{name!r} cannot name a file in {folder} (a name is letters, digits, '_', '.' and '-', "
                         f"at most 128, not starting with '.' or '-')")
    return path


def within(folder: Path, relative: str) -> Path:
    """``folder / relative`` for a path a data file gives (a URDF's mesh), refused unless it
    resolves inside ``folder``."""
    path = (folder / relative).resolve()
    if not path.is_relative_to(folder.resolve()):
        raise InputError(f"{relative!r} points outside {folder}")
    return path


def write_text_atomic(path: Path, text: str) -> None:
    write_bytes_atomic(path, text.encode("utf-8"))


def write_bytes_atomic(path: Path, data: bytes) -> None:
    """Write through a temporary file and a rename: a reader never sees a partial file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.fchmod(fd, 0o666 & ~_umask())  # mkstemp's 0600 would hide results from everyone else
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _umask() -> int:
    """The process's umask, read without setting it (``os.umask`` can only swap it)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except OSError:
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask
