"""Where the embedded defaults live. Everything is found relative to the package, so a
clone works wherever it is checked out; every command takes an option to look elsewhere."""

from __future__ import annotations

import re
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
