"""The checkpoint manifest, ``assets/checkpoints/manifest.json``: for every shipped
checkpoint the command, seed, data and metrics that produced it, and its hash."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from haisor_bench.paths import assets_dir

MANIFEST = "manifest.json"


def checkpoints_dir() -> Path:
    return assets_dir() / "checkpoints"


def file_sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def read_manifest(folder: Path | None = None) -> dict[str, Any]:
    path = (folder or checkpoints_dir()) / MANIFEST
    if not path.is_file():
        return {}
    return json.loads(path.read_text(encoding="utf-8"))


def record(name: str, entry: dict[str, Any], folder: Path | None = None) -> Path:
    """Set the manifest entry of checkpoint file ``name`` (written atomically, keys sorted
    so that the file diffs cleanly)."""
    folder = folder or checkpoints_dir()
    folder.mkdir(parents=True, exist_ok=True)
    manifest = read_manifest(folder)
    manifest[name] = entry
    path = folder / MANIFEST
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    tmp.replace(path)
    return path
