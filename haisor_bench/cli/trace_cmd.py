"""``manip-trace SCENE.json --part OBJECT/LINK --out trace.png``: one physical
manipulation trial drawn from above."""

from __future__ import annotations

from pathlib import Path

from haisor_bench.assets import AssetLibrary
from haisor_bench.cli.common import add_assets_option
from haisor_bench.errors import InputError
from haisor_bench.raster import render_trace
from haisor_bench.scene import load_scene
from haisor_bench.sim import trial_of


def configure(parser) -> None:
    parser.add_argument("scene", type=Path, metavar="SCENE.json", help="a haisor-scene/1 file")
    parser.add_argument("--part", required=True, metavar="OBJECT/LINK",
                        help="the drawer or door, as the object's id and the part's link, e.g. dresser_0/link_1 "
                             "(`metrics SCENE.json` lists them)")
    parser.add_argument("--out", type=Path, required=True, metavar="FILE.png", help="the picture to write")
    add_assets_option(parser)


def run(args) -> int:
    if args.out.suffix.lower() != ".png":
        raise InputError(f"{args.out}: the output must be a .png file")
    object_id, slash, link = args.part.partition("/")
    if not slash or not object_id or not link:
        raise InputError(f"--part {args.part!r}: expected OBJECT/LINK, e.g. dresser_0/link_1")
    library = AssetLibrary(args.assets)
    scene = load_scene(args.scene, asset_ids=library.ids)
    result, k = trial_of(scene, library, object_id, link)
    render_trace(scene, library.parts, k, result.trace, result.p, result.reason, args.out)
    print(f"{args.part}: p = {result.p:.3f} ({result.reason})")
    print(f"wrote {args.out}")
    return 0
