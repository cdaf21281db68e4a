"""A model's training as the command line runs it: its recipe's options, parsed, and the
``TrainContext`` it is given (where to write, the asset library, the rooms of its data, the
executor). ``train MODEL ...`` and every training stage of ``reproduce`` go through
``train_model``, so a stage is exactly the command its manifest entry records."""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from haisor_bench.assets import AssetLibrary
from haisor_bench.bench.executors import BACKENDS, make_executor
from haisor_bench.errors import InputError
from haisor_bench.generators import make_source
from haisor_bench.generators.batch import make_scenes
from haisor_bench.scene import ROOM_TYPES
from haisor_bench.training import TRAIN_SEED, TrainContext, load_trainer
from haisor_bench.training.data import DataSettings, TrainingData

WORKING_FOLDER = Path("runs") / "checkpoints"


def add_data_options(parser) -> None:
    """``--data``, ``--splits``, ``--invalid-rooms`` and ``--blacklist``: where a training's
    rooms come from (``training.data``)."""
    parser.add_argument("--data", default="designer", metavar="SOURCE",
                        help="the rooms to learn from: designer, 3dfront:DIR (rooms written by import-3dfront) or "
                             "file:PATH (default: designer)")
    parser.add_argument("--splits", type=Path, default=None, metavar="FILE",
                        help="an ATISS split file (ROOM_ID,train|val|test rows) for a stored source (default: split "
                             "by the SHA-256 of the room ids, 80/10/10)")
    parser.add_argument("--invalid-rooms", type=Path, default=None, metavar="FILE",
                        help="ATISS's invalid_threed_front_rooms.txt: room ids a stored source's split leaves out")
    parser.add_argument("--blacklist", type=Path, default=None, metavar="FILE",
                        help="ATISS's black_list.txt: 3D-FUTURE model ids whose rooms the split leaves out")


def model_parser(name: str, trainer, parser_class=argparse.ArgumentParser) -> argparse.ArgumentParser:
    """The options of ``train NAME``: the trainer's own and the ones every training takes."""
    lines = trainer.examples or (f"train {name}",)
    parser = parser_class(prog=f"python -m haisor_bench train {name}", description=trainer.description,
                          epilog="examples:\n" + "\n".join(f"  python -m haisor_bench {line}" for line in lines),
                          formatter_class=argparse.RawDescriptionHelpFormatter)
    trainer.add_arguments(parser)
    add_data_options(parser)
    parser.add_argument("--seed", type=int, default=TRAIN_SEED,
                        help=f"seed of the training rooms and of training (default: {TRAIN_SEED})")
    parser.add_argument("--out", type=Path, default=WORKING_FOLDER, metavar="DIR",
                        help=f"checkpoint folder, recorded in its manifest.json (default: {WORKING_FOLDER}; "
                             "--out assets/checkpoints replaces the shipped checkpoint)")
    parser.add_argument("--workers", type=int, default=2, help="parallel workers making rooms and, for models that "
                        "collect experience, stepping the training's environments; the result is the same for any "
                        "count (default: 2)")
    parser.add_argument("--backend", choices=BACKENDS, default="local",
                        help="local: this machine's processes; ray: a Ray cluster (default: local)")
    parser.add_argument("--address", default=None, metavar="ADDR", help="the Ray cluster's address")
    parser.add_argument("--assets", type=Path, default=None, metavar="DIR",
                        help="asset library folder (default: the bundled library)")
    return parser


def train_model(name: str, argv: list[str], command: list[str] | None = None, progress: bool = True,
                parser_class=argparse.ArgumentParser, executor=None, log=None) -> Path:
    """Train model ``name`` with the options ``argv`` (what follows ``train NAME`` on the
    command line) and return its checkpoint. ``command`` is what its manifest records
    (default: ``python -m haisor_bench train NAME ARGV``)."""
    trainer = load_trainer(name)()
    options = model_parser(name, trainer, parser_class).parse_args(argv)
    if options.workers < 1:
        raise InputError(f"train {name}: --workers must be at least 1")
    library = AssetLibrary(options.assets)
    executor = executor or make_executor(options.backend, options.workers, options.address)

    def scenes(spec, room, seed, indices, desc):
        return make_scenes(spec, room, seed, indices, library, executor, desc, progress=progress)

    log = log or (lambda line: print(line, file=sys.stderr))
    settings = DataSettings.from_options(options.data, options.splits, options.invalid_rooms, options.blacklist)
    ctx = TrainContext(out=options.out, library=library, scenes=scenes,
                       command=shlex.join(command or ["python", "-m", "haisor_bench", "train", name, *argv]),
                       data=TrainingData(settings, make_source(settings.source, library), ROOM_TYPES, scenes, log=log),
                       executor=executor, progress=progress, log=log)
    return trainer.run(options, ctx)
