"""``assets list|inspect|build``."""

from __future__ import annotations

import sys
from argparse import RawDescriptionHelpFormatter
from pathlib import Path

from haisor_bench.assets import AssetLibrary, build_library, load_partnet_model, read_model_info
from haisor_bench.cli.common import add_assets_option, examples, print_json, progress
from haisor_bench.errors import AssetError, InputError
from haisor_bench.paths import bundled_library_dir


def configure(parser) -> None:
    sub = parser.add_subparsers(dest="action", metavar="ACTION", required=True,
                                parser_class=type(parser))
    ls = sub.add_parser("list", help="list the library's models", formatter_class=RawDescriptionHelpFormatter,
                        epilog=examples(["assets list", "assets list --json --assets /data/partnet-mobility"]))
    ls.add_argument("--json", action="store_true", help="print JSON")
    add_assets_option(ls)
    inspect = sub.add_parser("inspect", help="show the parts of one model", formatter_class=RawDescriptionHelpFormatter,
                             epilog=examples(["assets inspect wardrobe-02", "assets inspect /data/pm/45189 --json"]))
    inspect.add_argument("path", metavar="PATH", help="a model folder, or a model id of the library")
    inspect.add_argument("--json", action="store_true", help="print JSON")
    add_assets_option(inspect)
    build = sub.add_parser("build", help="write the bundled furniture library from its catalog",
                           formatter_class=RawDescriptionHelpFormatter,
                           epilog=examples(["assets build", "assets build --out /tmp/library"]))
    build.add_argument("--out", type=Path, default=None, metavar="DIR",
                       help=f"output folder (default: {bundled_library_dir()})")


def run(args) -> int:
    return {"list": _list, "inspect": _inspect, "build": _build}[args.action](args)


def _list(args) -> int:
    warnings: list[str] = []
    library = AssetLibrary(args.assets, warn=warnings.append)
    ids = sorted(library.ids)
    rows, broken = [], list(library.broken.values())
    warnings.clear()  # the folders left out are listed one by one below
    for model_id in progress(ids, "loading models", min_items=200):
        try:
            model = library.model(model_id)
        except AssetError as exc:
            broken.append(str(exc))
            continue
        rows.append({"id": model_id, "category": model.category, "size": list(model.size),
                     "n_movable": model.n_movable})
    if args.json:
        print_json(rows)
    else:
        print(f"{'id':24s} {'category':16s} {'size (x y z) m':22s} movable")
        for r in rows:
            size = " ".join(f"{v:.2f}" for v in r["size"])
            print(f"{r['id']:24s} {r['category']:16s} {size:22s} {r['n_movable']}")
        print(f"{len(rows)} models in {library.directory}")
    for line in warnings:
        print(f"warning: {line}", file=sys.stderr)
    for problem in broken:
        print(f"error: {problem}", file=sys.stderr)
    if broken:
        print(f"{len(broken)} model folders cannot be read and were skipped", file=sys.stderr)
        return 2
    return 0


def _inspect(args) -> int:
    path = Path(args.path)
    if not path.is_dir():
        library = AssetLibrary(args.assets)
        if args.path not in library.ids:
            raise InputError(f"{args.path}: neither a model folder nor a model id of {library.directory}")
        path = library.directory / args.path
    model = load_partnet_model(path, read_model_info(path).category)
    data = model_json(model)
    for line in model.warnings:
        print(f"warning: {line}", file=sys.stderr)
    if args.json:
        print_json(data)
        return 0
    size = " × ".join(f"{v:.3f}" for v in model.size)
    print(f"{model.id}: {model.category or 'unmapped'} ({model.model_cat}), {size} m, "
          f"front {model.front} ({model.front_source})")
    for p in data["parts"]:
        joint = "static" if p["joint"] is None else (
            f"{p['joint']} [{p['limit'][0]:.3f}, {p['limit'][1]:.3f}] axis "
            + " ".join(f"{v:+.2f}" for v in p["axis_direction"]))
        ext = " ".join(f"{v:.3f}" for v in p["obb"]["extent"])
        print(f"  {p['link']:8s} {p['name']:18s} extent {ext:20s} {joint}")
    return 0


def _build(args) -> int:
    out = args.out or bundled_library_dir()
    ids = build_library(out, progress=lambda items: progress(items, "building models"))
    print(f"wrote {len(ids)} models to {out}")
    return 0


def model_json(model) -> dict:
    """The ``assets inspect --json`` document of a model."""
    parts = []
    for part in model.parts:
        joint = part.joint
        parts.append({
            "name": part.name,
            "link": part.link,
            "movable": part.movable,
            "joint": joint.type if joint else None,
            "limit": list(joint.limit) if joint else None,
            "axis_origin": list(joint.origin) if joint else None,
            "axis_direction": list(joint.direction) if joint else None,
            "obb": {"center": list(part.center), "extent": list(part.extent),
                    "quat": part.quat.tolist()},
            "states": [{"q": q, "center": c.tolist(), "extent": e.tolist(), "quat": r.tolist()}
                       for q, c, e, r in part.states()],
        })
    return {"id": model.id, "category": model.category, "size": list(model.size),
            "front": model.front, "parts": parts, "warnings": list(model.warnings)}


