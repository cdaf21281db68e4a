"""``validate SCENE.json|HOUSE.json|DIR...``: check scene and house files (a folder: every
``*.json`` under it), every file and every problem in each (one line per problem; status 2
when any is invalid)."""

from __future__ import annotations

import sys
from pathlib import Path

from haisor_bench.assets import AssetLibrary
from haisor_bench.cli.common import add_assets_option
from haisor_bench.errors import InputError, SceneFormatError
from haisor_bench.scene import load_scene
from haisor_bench.scene.house import is_house_file, load_house


def configure(parser) -> None:
    parser.add_argument("scenes", nargs="+", type=Path, metavar="SCENE.json|DIR",
                        help="haisor-scene/1 or haisor-house/1 files to check, or folders of them (every *.json "
                             "under each)")
    add_assets_option(parser)


def scene_files(paths: list[Path]) -> list[Path]:
    """The files named, a folder's ``*.json`` files (at any depth) in place of the folder;
    a folder without any is bad input."""
    files = []
    for path in paths:
        if path.is_dir():
            found = sorted(path.rglob("*.json"))
            if not found:
                raise InputError(f"validate: {path} is a folder without .json files")
            files += found
        else:
            files.append(path)
    return files


def run(args) -> int:
    ids = AssetLibrary(args.assets).ids
    files = scene_files(args.scenes)
    invalid = 0
    for path in files:
        try:
            if is_house_file(path):
                house = load_house(path, asset_ids=ids)
                what = f"house, {len(house.rooms)} rooms, {len(house.doors)} doors"
            else:
                scene = load_scene(path, asset_ids=ids)
                what = f"{scene.room_type}, {len(scene.objects)} objects"
        except SceneFormatError as exc:
            invalid += 1
            for problem in exc.problems:
                print(f"error: {problem}", file=sys.stderr)
            continue
        print(f"{path}: ok ({what})")
    if invalid:
        print(f"{invalid} of {len(files)} files invalid", file=sys.stderr)
        return 2
    return 0
