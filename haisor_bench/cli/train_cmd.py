"""``train MODEL ...``: train a model the benchmark ships with its recipe (one per entry of
``haisor_bench.training.TRAINERS``) and record it in the checkpoint folder's manifest
(command, seed, data, metrics, hash).

Checkpoints go to a working folder (``runs/checkpoints``) unless ``--out`` says otherwise:
the shipped ones in ``assets/checkpoints`` are replaced only when asked for by name.
"""

from __future__ import annotations

import shlex
from pathlib import Path

import haisor_bench.generators  # noqa: F401 - registers the generators' trainers
import haisor_bench.metrics.rationality_train  # noqa: F401 - registers the regressors' trainer
from haisor_bench.assets import AssetLibrary
from haisor_bench.bench.executors import BACKENDS, make_executor
from haisor_bench.cli.common import add_assets_option
from haisor_bench.generators.batch import make_scenes
from haisor_bench.manifest import checkpoints_dir
from haisor_bench.training import TRAIN_SEED, TRAINERS, TrainContext

WORKING_FOLDER = Path("runs") / "checkpoints"


def configure(parser) -> None:
    sub = parser.add_subparsers(dest="model", metavar="MODEL", required=True, parser_class=type(parser))
    for name in TRAINERS:
        trainer = TRAINERS.get(name)()
        cmd = sub.add_parser(name, help=TRAINERS.description(name), description=TRAINERS.description(name))
        trainer.add_arguments(cmd)
        cmd.add_argument("--seed", type=int, default=TRAIN_SEED,
                         help=f"seed of the training rooms and of training (default: {TRAIN_SEED})")
        cmd.add_argument("--out", type=Path, default=WORKING_FOLDER, metavar="DIR",
                         help=f"checkpoint folder, recorded in its manifest.json (default: {WORKING_FOLDER}; "
                              "--out assets/checkpoints replaces the shipped checkpoint)")
        cmd.add_argument("--workers", type=int, default=2, help="parallel workers making rooms (default: 2)")
        cmd.add_argument("--backend", choices=BACKENDS, default="local",
                         help="local: this machine's processes; ray: a Ray cluster (default: local)")
        cmd.add_argument("--address", default=None, metavar="ADDR", help="the Ray cluster's address")
        add_assets_option(cmd)
        cmd.set_defaults(trainer=trainer)


def run(args) -> int:
    library = AssetLibrary(args.assets)
    executor = make_executor(args.backend, args.workers, args.address)
    ctx = TrainContext(
        out=args.out, library=library,
        scenes=lambda spec, room, seed, indices, desc: make_scenes(spec, room, seed, indices, library, executor, desc),
        command=shlex.join(args.command_line), executor=executor)
    checkpoint = args.trainer.run(args, ctx)
    if checkpoint.parent.resolve() != checkpoints_dir().resolve():
        print(f"{checkpoint} is not a shipped checkpoint; --out {checkpoints_dir()} would replace the shipped one")
    return 0
