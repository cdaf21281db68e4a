"""The checkpoint manifest, ``assets/checkpoints/manifest.json``: for every shipped
checkpoint the command, seed, data and metrics that produced it, and its hash."""

from __future__ import annotations

import hashlib
import json
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

from haisor_bench.errors import InputError
from haisor_bench.paths import assets_dir

MANIFEST = "manifest.json"


def checkpoints_dir() -> Path:
    return assets_dir() / "checkpoints"


T = TypeVar("T")


def write_checkpoint(path: Path, payload: dict) -> None:
    """``torch.save`` of a checkpoint's contents, written atomically."""
    import torch

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    torch.save(payload, tmp)
    tmp.replace(path)


def read_checkpoint(path: Path, fmt: str, what: str, remedy: str, build: Callable[[dict], T],
                    expect: dict[str, Any] | None = None) -> T:
    """``build(contents)`` of a checkpoint of format ``fmt``. Bad input, naming the file, what
    it should be and ``remedy`` (the command that makes it): a missing file, a file whose
    SHA-256 is not the one its folder's manifest records, another format, contents whose
    fields differ from ``expect`` (a bedroom file under a living-room name), weights that
    are not finite, a truncated file or weights that do not fit."""
    import torch

    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: no {what}{remedy}")
    recorded = read_manifest(path.parent).get(path.name, {}).get("sha256")
    if recorded and recorded != file_sha256(path):
        raise InputError(f"{path}: not the {what} its manifest records (SHA-256 {recorded[:12]}…): the file was "
                         f"changed or replaced{remedy}")
    try:
        with warnings.catch_warnings():  # a damaged file's pickle-protocol warnings would precede the error
            warnings.simplefilter("ignore")
            data = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # noqa: BLE001 - torch's own message is pages of advice about pickles
        raise InputError(f"{path}: not a usable {what} (damaged, or not a checkpoint: {type(exc).__name__})"
                         f"{remedy}") from None
    try:
        if not isinstance(data, dict) or data.get("format") != fmt:
            raise ValueError(f"format is {data.get('format') if isinstance(data, dict) else None!r}, not {fmt}")
        for key, value in (expect or {}).items():
            if data.get(key) != value:
                raise ValueError(f"it holds {key} {data.get(key)!r}, not {value!r}")
        if not all(torch.isfinite(t).all() for t in _tensors(data) if t.is_floating_point()):
            raise ValueError("weights that are not finite")
        return build(data)
    except Exception as exc:  # noqa: BLE001 - whatever the file holds, it is not the checkpoint
        reason = (str(exc).splitlines() or [type(exc).__name__])[0]
        raise InputError(f"{path}: not a usable {what} ({reason}){remedy}") from None


def _tensors(value):
    import torch

    if isinstance(value, torch.Tensor):
        yield value
    elif isinstance(value, dict):
        for item in value.values():
            yield from _tensors(item)
    elif isinstance(value, (list, tuple)):
        for item in value:
            yield from _tensors(item)


def file_sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def read_manifest(folder: Path | None = None) -> dict[str, Any]:
    path = (folder or checkpoints_dir()) / MANIFEST
    if not path.is_file():
        return {}
    try:
        manifest = json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError) as exc:
        raise InputError(f"{path}: not a readable manifest ({type(exc).__name__})") from None
    if not isinstance(manifest, dict) or not all(isinstance(v, dict) for v in manifest.values()):
        raise InputError(f"{path}: not a manifest (an object of checkpoint entries)")
    return manifest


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
