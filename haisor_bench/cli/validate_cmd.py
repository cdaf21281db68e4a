"""``validate SCENE.json...``: check scene files, every file and every problem in each
(one line per problem; status 2 when any file is invalid)."""

from __future__ import annotations

import sys
from pathlib import Path

from haisor_bench.assets import AssetLibrary
from haisor_bench.cli.common import add_assets_option
from haisor_bench.errors import SceneFormatError
from haisor_bench.scene import load_scene


def configure(parser) -> None:
    parser.add_argument("scenes", nargs="+", type=Path, metavar="SCENE.json", help="haisor-scene/1 files to check")
    add_assets_option(parser)


def run(args) -> int:
    ids = AssetLibrary(args.assets).ids
    invalid = 0
    for path in args.scenes:
        try:
            scene = load_scene(path, asset_ids=ids)
        except SceneFormatError as exc:
            invalid += 1
            for problem in exc.problems:
                print(f"error: {problem}", file=sys.stderr)
            continue
        print(f"{path}: ok ({scene.room_type}, {len(scene.objects)} objects)")
    if invalid:
        print(f"{invalid} of {len(args.scenes)} files invalid", file=sys.stderr)
        return 2
    return 0
