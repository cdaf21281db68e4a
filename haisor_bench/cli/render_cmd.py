"""``render SCENE.json|HOUSE.json --out FILE.png``: a colour top-down picture (or the raster;
a house with the region walkable from its entrance)."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from haisor_bench.assets import AssetLibrary
from haisor_bench.cli.common import add_assets_option
from haisor_bench.errors import InputError
from haisor_bench.raster import rasterize, render_scenes
from haisor_bench.cli.common import add_body_option
from haisor_bench.geometry import body_named
from haisor_bench.raster.render import render_house
from haisor_bench.scene import CATEGORIES, load_scene
from haisor_bench.scene.house import is_house_file, load_house


def configure(parser) -> None:
    parser.add_argument("scenes", nargs="+", type=Path, metavar="SCENE.json",
                        help="one scene, or several drawn side by side (before and after), or one house")
    parser.add_argument("--out", type=Path, required=True, metavar="FILE.png", help="the picture to write")
    parser.add_argument("--no-paths", action="store_true", help="leave out the drawer and door paths")
    parser.add_argument("--channels", action="store_true",
                        help="draw the 22-channel raster of one scene instead, one tile per channel")
    parser.add_argument("--resolution", type=int, default=64, help="raster resolution (default: 64)")
    add_body_option(parser, "whose walkable region a house's picture shows")
    add_assets_option(parser)


def run(args) -> int:
    if args.out.suffix.lower() != ".png":
        raise InputError(f"{args.out}: the output must be a .png file")
    library = AssetLibrary(args.assets)
    if any(is_house_file(p) for p in args.scenes):
        if len(args.scenes) != 1 or args.channels:
            raise InputError("a house is drawn alone, from above (no --channels)")
        render_house(load_house(args.scenes[0], asset_ids=library.ids), library.parts, args.out,
                     body_named(args.body))
        print(f"wrote {args.out}")
        return 0
    scenes = [load_scene(p, asset_ids=library.ids) for p in args.scenes]
    if args.channels:
        if len(scenes) != 1:
            raise InputError("--channels draws one scene")
        _channel_sheet(rasterize(scenes[0], args.resolution, library.parts), args.out)
    else:
        render_scenes(scenes, library.parts, args.out, show_paths=not args.no_paths)
    print(f"wrote {args.out}")
    return 0


def _channel_sheet(raster: np.ndarray, out: Path) -> None:
    """The channels as labelled tiles, six to a row."""
    names = ["floor", "layout", *CATEGORIES]
    tile = max(96, raster.shape[1])
    tiles = []
    for name, channel in zip(names, raster):
        img = cv2.resize(channel, (tile, tile), interpolation=cv2.INTER_NEAREST)
        img = cv2.copyMakeBorder(img, 14, 2, 2, 2, cv2.BORDER_CONSTANT, value=90)
        cv2.putText(img, name, (3, 11), cv2.FONT_HERSHEY_SIMPLEX, 0.33, 255, 1, cv2.LINE_AA)
        tiles.append(img)
    while len(tiles) % 6:
        tiles.append(np.full_like(tiles[0], 90))
    rows = [np.hstack(tiles[i:i + 6]) for i in range(0, len(tiles), 6)]
    out.parent.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(out), np.vstack(rows))
