"""``validate SCENE.json...``: check scene files (status 2 at the first invalid one)."""

from __future__ import annotations

from pathlib import Path

from haisor_bench.assets import AssetLibrary
from haisor_bench.cli.common import add_assets_option
from haisor_bench.scene import load_scene


def configure(parser) -> None:
    parser.add_argument("scenes", nargs="+", type=Path, metavar="SCENE.json", help="haisor-scene/1 files to check")
    add_assets_option(parser)


def run(args) -> int:
    ids = AssetLibrary(args.assets).ids
    for path in args.scenes:
        scene = load_scene(path, asset_ids=ids)
        print(f"{path}: ok ({scene.room_type}, {len(scene.objects)} objects)")
    return 0
