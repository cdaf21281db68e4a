"""``haisor-scene``: this suite's own rooms (``haisor-scene/1``, the README's file format)."""

from __future__ import annotations

from pathlib import Path

from haisor_bench.generators.formats.base import Format, ReadContext, register_format
from haisor_bench.scene.io import FORMAT as TAG
from haisor_bench.scene.io import load_scene
from haisor_bench.scene.model import Scene


def read(path: Path, content: object, ctx: ReadContext) -> list[Scene]:
    return [load_scene(path, asset_ids=ctx.library.ids)]


def sniff(data: object) -> bool:
    """Ours by its tag, or untagged with our keys (``load_scene`` then says what is wrong)."""
    return isinstance(data, dict) and (data.get("format") == TAG or ("format" not in data and "floor" in data))


FORMAT = register_format(Format("haisor-scene", ".json", sniff, read, None, "this suite's haisor-scene/1 rooms"))
