"""Where the embedded defaults live. Everything is found relative to the package, so a
clone works wherever it is checked out; every command takes an option to look elsewhere."""

from __future__ import annotations

from pathlib import Path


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
