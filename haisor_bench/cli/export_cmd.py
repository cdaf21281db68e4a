"""``export SCENES... --format 3dfront|atiss-npz|layoutgpt|sceneeval --out DIR``: rooms in
another data set's or benchmark's layout, which ``--gen file:`` (or ``import-3dfront``)
reads back."""

from __future__ import annotations

from pathlib import Path

from haisor_bench.assets import AssetLibrary
from haisor_bench.cli.common import add_assets_option, progress
from haisor_bench.errors import InputError
from haisor_bench.generators.formats import writers
from haisor_bench.generators.front_export import export_3dfront
from haisor_bench.scene import load_scene

FORMATS = {"3dfront": (export_3dfront, "3D-FRONT houses with a 3D-FUTURE-style model folder "
                                       "(import-3dfront reads them back)"),
           **{name: (lambda scenes, out, library, progress, fmt=fmt: fmt.write(scenes, out, library), fmt.description)
              for name, fmt in writers().items()}}


def configure(parser) -> None:
    parser.add_argument("scenes", nargs="+", type=Path, metavar="SCENE.json|DIR",
                        help="haisor-scene/1 files, or folders of them (a run's scenes/, a gen --out folder)")
    parser.add_argument("--format", required=True, choices=sorted(FORMATS),
                        help="; ".join(f"{name}: {text}" for name, (_, text) in FORMATS.items()))
    parser.add_argument("--out", type=Path, required=True, metavar="DIR", help="folder the export goes to")
    add_assets_option(parser)


def run(args) -> int:
    files = []
    for path in args.scenes:
        if path.is_dir():
            found = sorted(path.glob("*.json"))
            if not found:
                raise InputError(f"{path}: no scene files (*.json)")
            files += found
        elif path.is_file():
            files.append(path)
        else:
            raise InputError(f"{path}: no such scene file or folder")
    library = AssetLibrary(args.assets)
    scenes = [load_scene(f, asset_ids=library.ids) for f in progress(files, "reading", min_items=50)]
    ids = [s.id for s in scenes]
    repeated = sorted({i for i in ids if ids.count(i) > 1})
    if repeated:
        raise InputError(f"export: scene id {repeated[0]!r} is in more than one file; each room needs its own id")
    export, _ = FORMATS[args.format]
    written = export(scenes, args.out, library, progress=lambda items, desc: progress(items, desc, min_items=50))
    print(f"wrote {len(scenes)} rooms as {args.format} to {args.out} ({len(written)} files)")
    return 0
