"""``import-3dfront HOUSE.json|DIR --future-dir DIR --model-info FILE --out DIR``."""

from __future__ import annotations

import sys
from pathlib import Path

from haisor_bench.assets import AssetLibrary, Retriever
from haisor_bench.cli.common import add_assets_option, progress
from haisor_bench.errors import InputError
from haisor_bench.generators.threedfront import import_house, load_model_info
from haisor_bench.scene import save_scene


def configure(parser) -> None:
    parser.add_argument("houses", type=Path, metavar="HOUSE.json|DIR",
                        help="a 3D-FRONT house file, or a folder of them")
    parser.add_argument("--future-dir", type=Path, required=True, metavar="DIR",
                        help="the 3D-FUTURE-model folder (<jid>/raw_model.obj)")
    parser.add_argument("--model-info", type=Path, required=True, metavar="FILE",
                        help="3D-FUTURE's model_info.json")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR",
                        help="folder the rooms go to, one haisor-scene/1 file each")
    parser.add_argument("--seed", type=int, default=0, help="seed of the furniture retrieval (default: 0)")
    parser.add_argument("--boxes", action="store_true",
                        help="keep plain boxes instead of furnishing them with library models")
    add_assets_option(parser)


def run(args) -> int:
    if args.houses.is_dir():
        houses = sorted(args.houses.glob("*.json"))
    elif args.houses.is_file():
        houses = [args.houses]
    else:
        raise InputError(f"{args.houses}: no such house file or folder")
    if not houses:
        raise InputError(f"{args.houses}: no house JSON files")
    if not args.future_dir.is_dir():
        raise InputError(f"{args.future_dir}: no such 3D-FUTURE-model folder")
    model_info = load_model_info(args.model_info)
    retriever = None if args.boxes else Retriever(AssetLibrary(args.assets))
    written = 0
    for house in progress(houses, "houses", min_items=2):
        try:
            report = import_house(house, args.future_dir, model_info, retriever, args.seed)
        except InputError as exc:
            if len(houses) == 1:
                raise
            print(f"warning: skipped {exc}", file=sys.stderr)  # a folder may hold other JSON
            continue
        for warning in report.warnings:
            print(f"warning: {warning}", file=sys.stderr)
        for scene in report.scenes:
            save_scene(scene, args.out / f"{scene.id}.json")
            written += 1
    print(f"wrote {written} rooms from {len(houses)} houses to {args.out}")
    return 0
