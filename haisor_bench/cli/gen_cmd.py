"""``gen --gen NAME --room ROOM --scenes N``: write a scene source's scenes as files (a house
source's houses, ``--room`` left out)."""

from __future__ import annotations

from pathlib import Path

from haisor_bench.assets import AssetLibrary
from haisor_bench.cli.common import add_assets_option, add_file_options, add_source_list, file_spec, progress
from haisor_bench.errors import InputError
from haisor_bench.generators import make_source
from haisor_bench.paths import inside
from haisor_bench.scene import ROOM_TYPES, save_scene
from haisor_bench.scene.house import save_house


def configure(parser) -> None:
    parser.add_argument("--gen", required=True, metavar="NAME",
                        help="scene source, listed below (NAME:ARG for sources that read files)")
    add_source_list(parser)
    parser.add_argument("--room", choices=ROOM_TYPES, default=None,
                        help="room type of the scenes (a house source's houses have all of them)")
    parser.add_argument("--scenes", "-n", type=int, required=True, metavar="N", help="number of scenes")
    parser.add_argument("--seed", type=int, default=0, help="seed of the run (default: 0)")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR", help="folder the scene files go to")
    parser.add_argument("--force", action="store_true", help="overwrite scene files that are there already")
    add_assets_option(parser)
    add_file_options(parser)


def run(args) -> int:
    if args.scenes < 1:
        raise InputError(f"gen: --scenes must be at least 1, not {args.scenes}")
    library = AssetLibrary(args.assets)
    source = make_source(file_spec(args.gen, args), library)
    houses = getattr(source, "kind", None) == "house"
    if houses and args.room:
        raise InputError(f"gen: {args.gen} makes houses, whose rooms are of every type: leave out --room")
    if not houses and not args.room:
        raise InputError(f"gen: --room is needed: {args.gen} makes rooms of one type at a time "
                         f"({', '.join(ROOM_TYPES)})")
    what = "houses" if houses else f"{args.room} scenes"
    scenes = [source.house(args.seed, index) if houses else source.scene(args.room, args.seed, index)
              for index in progress(range(args.scenes), f"{args.gen} {args.room or 'houses'}", min_items=2)]
    paths = [inside(args.out, scene.id, ".json") for scene in scenes]
    there = [p for p in paths if p.exists()]
    if there and not args.force:
        raise InputError(f"gen: {len(there)} of the {len(paths)} scene files are in {args.out} already "
                         f"(first {there[0].name}); --force overwrites them")
    for scene, path in zip(scenes, paths):
        (save_house if houses else save_scene)(scene, path)
    replaced = f", {len(there)} of them replacing files that were there" if there else ""
    print(f"wrote {len(paths)} {what} to {args.out}{replaced}")
    return 0
