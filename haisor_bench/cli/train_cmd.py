"""``train MODEL ...``: train a model the benchmark ships with its recipe and record it in
the checkpoint folder's manifest (command, seed, data, metrics, hash).

The recipes are trainers: registered with ``@register_trainer`` or declared in the
``haisor_bench.trainers`` entry-point group (the built-in ones are), and loaded only when
named, so that no other command imports them. ``train`` alone lists them; ``train MODEL
--help`` shows a model's options. Every training takes its rooms from ``--data`` (designer
rooms by default; ``haisor_bench.training.data``).

Checkpoints go to a working folder (``runs/checkpoints``) unless ``--out`` says otherwise:
the shipped ones in ``assets/checkpoints`` are replaced only when asked for by name.
"""

from __future__ import annotations

import argparse

from haisor_bench.bench.training import train_model
from haisor_bench.cli.common import print_names
from haisor_bench.manifest import checkpoints_dir
from haisor_bench.training import available_trainers


def configure(parser) -> None:
    parser.add_argument("model", nargs="?", metavar="MODEL",
                        help="what to train: rationality, atiss, sync2gen, haisor, … (`train` alone lists them; "
                             "`train MODEL --help` shows its options)")
    parser.add_argument("options", nargs=argparse.REMAINDER, help=argparse.SUPPRESS)
    parser.set_defaults(parser_class=type(parser))


def run(args) -> int:
    if args.model is None:
        print_names(available_trainers(), "`train MODEL --help` shows a model's options.")
        return 0
    checkpoint = train_model(args.model, args.options, command=args.command_line, parser_class=args.parser_class)
    if checkpoint.parent.resolve() != checkpoints_dir().resolve():
        print(f"{checkpoint} is not a shipped checkpoint; --out {checkpoints_dir()} would replace the shipped one")
    return 0
