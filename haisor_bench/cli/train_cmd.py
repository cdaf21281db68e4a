"""``train MODEL ...``: train a model the benchmark ships with its recipe and record it in
the checkpoint folder's manifest (command, seed, data, metrics, hash).

The recipes are trainers: registered with ``@register_trainer`` or declared in the
``haisor_bench.trainers`` entry-point group (the built-in ones are), and loaded only when
named, so that no other command imports them. ``train`` alone lists them; ``train MODEL
--help`` shows a model's options.

Checkpoints go to a working folder (``runs/checkpoints``) unless ``--out`` says otherwise:
the shipped ones in ``assets/checkpoints`` are replaced only when asked for by name.
"""

from __future__ import annotations

import argparse
import shlex
from pathlib import Path

from haisor_bench.assets import AssetLibrary
from haisor_bench.bench.executors import BACKENDS, make_executor
from haisor_bench.cli.common import add_assets_option, examples, print_names
from haisor_bench.generators.batch import make_scenes
from haisor_bench.manifest import checkpoints_dir
from haisor_bench.training import TRAIN_SEED, TrainContext, available_trainers, load_trainer

WORKING_FOLDER = Path("runs") / "checkpoints"


def configure(parser) -> None:
    parser.add_argument("model", nargs="?", metavar="MODEL",
                        help="what to train: rationality, atiss, sync2gen, haisor, … (`train` alone lists them; "
                             "`train MODEL --help` shows its options)")
    parser.add_argument("options", nargs=argparse.REMAINDER, help=argparse.SUPPRESS)
    parser.set_defaults(parser_class=type(parser))


def model_parser(name: str, trainer, parser_class=argparse.ArgumentParser) -> argparse.ArgumentParser:
    """The options of ``train NAME``: the trainer's own and the ones every training takes."""
    parser = parser_class(prog=f"python -m haisor_bench train {name}", description=trainer.description,
                          epilog=examples(trainer.examples or (f"train {name}",)),
                          formatter_class=argparse.RawDescriptionHelpFormatter)
    trainer.add_arguments(parser)
    parser.add_argument("--seed", type=int, default=TRAIN_SEED,
                        help=f"seed of the training rooms and of training (default: {TRAIN_SEED})")
    parser.add_argument("--out", type=Path, default=WORKING_FOLDER, metavar="DIR",
                        help=f"checkpoint folder, recorded in its manifest.json (default: {WORKING_FOLDER}; "
                             "--out assets/checkpoints replaces the shipped checkpoint)")
    parser.add_argument("--workers", type=int, default=2, help="parallel workers making rooms and, for models that collect experience, stepping "
                             "the training's environments; the result is the same for any count (default: 2)")
    parser.add_argument("--backend", choices=BACKENDS, default="local",
                        help="local: this machine's processes; ray: a Ray cluster (default: local)")
    parser.add_argument("--address", default=None, metavar="ADDR", help="the Ray cluster's address")
    add_assets_option(parser)
    return parser


def run(args) -> int:
    if args.model is None:
        print_names(available_trainers(), "`train MODEL --help` shows a model's options.")
        return 0
    trainer = load_trainer(args.model)()
    options = model_parser(args.model, trainer, args.parser_class).parse_args(args.options)
    library = AssetLibrary(options.assets)
    executor = make_executor(options.backend, options.workers, options.address)
    ctx = TrainContext(
        out=options.out, library=library,
        scenes=lambda spec, room, seed, indices, desc: make_scenes(spec, room, seed, indices, library, executor, desc),
        command=shlex.join(args.command_line), executor=executor)
    checkpoint = trainer.run(options, ctx)
    if checkpoint.parent.resolve() != checkpoints_dir().resolve():
        print(f"{checkpoint} is not a shipped checkpoint; --out {checkpoints_dir()} would replace the shipped one")
    return 0
