"""``gen --gen NAME --room ROOM -n N``: write a scene source's scenes as files."""

from __future__ import annotations

from pathlib import Path

from haisor_bench.assets import AssetLibrary
from haisor_bench.cli.common import add_assets_option, progress
from haisor_bench.generators import GENERATORS, make_source
from haisor_bench.scene import ROOM_TYPES, save_scene


def configure(parser) -> None:
    parser.add_argument("--gen", required=True, metavar="NAME",
                        help=f"scene source: {', '.join(GENERATORS)} (NAME:ARG for sources that read files)")
    parser.add_argument("--room", required=True, choices=ROOM_TYPES)
    parser.add_argument("-n", type=int, required=True, metavar="N", help="number of scenes")
    parser.add_argument("--seed", type=int, default=0, help="seed of the run (default: 0)")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR")
    add_assets_option(parser)


def run(args) -> int:
    library = AssetLibrary(args.assets)
    source = make_source(args.gen, library)
    args.out.mkdir(parents=True, exist_ok=True)
    for index in progress(range(args.n), f"{args.gen} {args.room}", min_items=2):
        scene = source.scene(args.room, args.seed, index)
        save_scene(scene, args.out / f"{scene.id}.json")
    print(f"wrote {args.n} {args.room} scenes to {args.out}")
    return 0
