"""``reproduce --data SOURCE --out DIR``: the paper's protocol on one data set, resumable
stage by stage (``haisor_bench.bench.reproduce``)."""

from __future__ import annotations

from pathlib import Path

from haisor_bench.bench.executors import BACKENDS
from haisor_bench.bench.reproduce import BUDGETS, Reproduction
from haisor_bench.bench.training import add_data_options
from haisor_bench.errors import InputError
from haisor_bench.training.data import DataSettings


def configure(parser) -> None:
    add_data_options(parser)
    parser.add_argument("--out", type=Path, required=True, metavar="DIR",
                        help="where every stage writes (split, checkpoints, suites, reports); the command started "
                             "again goes on where it stopped")
    parser.add_argument("--budget", choices=sorted(BUDGETS), default="small",
                        help="tiny: a few minutes; small: about an hour on 2 cores for 200 rooms per type; paper: "
                             "the paper's sizes and the shipped recipes (default: small)")
    parser.add_argument("--ablations", action="store_true",
                        help="also train the Table 3 variants and run the Table 3 suite")
    parser.add_argument("--workers", type=int, default=2, help="parallel workers of every stage (default: 2)")
    parser.add_argument("--backend", choices=BACKENDS, default="local",
                        help="local: this machine's processes; ray: a Ray cluster (default: local)")
    parser.add_argument("--address", default=None, metavar="ADDR", help="the Ray cluster's address")


def run(args) -> int:
    if args.workers < 1:
        raise InputError("reproduce: --workers must be at least 1")
    settings = DataSettings.from_options(args.data, args.splits, args.invalid_rooms, args.blacklist)
    reports = Reproduction(settings, args.out, BUDGETS[args.budget], args.ablations, args.workers, args.backend,
                           args.address, command=args.command_line).run()
    for report in reports:
        if report.name == "report.md":
            print(report.read_text(encoding="utf-8"))
    print(f"reproduced in {args.out}: " + ", ".join(str(r) for r in reports if r.name == "report.md"))
    return 0
