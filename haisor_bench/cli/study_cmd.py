"""``study make RUN... --out DIR`` and ``study report ANSWERS... --key DIR/key.json --out DIR``:
the paper's perceptual study (Table 2) as a kit (docs/study.md)."""

from __future__ import annotations

import sys
from argparse import RawDescriptionHelpFormatter
from pathlib import Path

from haisor_bench.assets import AssetLibrary
from haisor_bench.cli.common import add_assets_option, examples
from haisor_bench.study.make import make_study
from haisor_bench.study.protocol import PAPER_SCENES, StudyConfig
from haisor_bench.study.report import write_study_report


def configure(parser) -> None:
    sub = parser.add_subparsers(dest="action", metavar="ACTION", required=True, parser_class=type(parser))
    make = sub.add_parser("make", help="the rating sets, their key and the survey page from runs",
                          formatter_class=RawDescriptionHelpFormatter,
                          epilog=examples(["study make runs/table1 --out study/",
                                           "study make runs/a runs/b --scenes 10 --seed 1 --out study-small/"]))
    make.add_argument("runs", nargs="+", type=Path, metavar="RUN", help="run folders, or suite folders")
    make.add_argument("--scenes", type=int, default=PAPER_SCENES, metavar="N",
                      help=f"rooms per generator and room type (default: {PAPER_SCENES}, as the paper)")
    make.add_argument("--seed", type=int, default=0, help="which rooms, and the order of each set (default: 0)")
    make.add_argument("--out", type=Path, required=True, metavar="DIR",
                      help="the study's folder: index.html, its scripts, images/ and key.json")
    add_assets_option(make)
    report = sub.add_parser("report", help="Table 2 and its statistics from the participants' answer files",
                            formatter_class=RawDescriptionHelpFormatter,
                            epilog=examples(["study report answers/*.json --key study/key.json --out study-report/"]))
    report.add_argument("answers", nargs="+", type=Path, metavar="ANSWERS", help="the answer files the page exported")
    report.add_argument("--key", type=Path, required=True, metavar="KEY", help="the study's key.json")
    report.add_argument("--out", type=Path, required=True, metavar="DIR", help="write report.md and trials.csv there")
    report.add_argument("--reference", default=None, metavar="METHOD",
                        help="the method every other is tested against (default: haisor, else the last agent)")


def run(args) -> int:
    return {"make": _make, "report": _report}[args.action](args)


def _make(args) -> int:
    key = make_study(args.runs, args.out, StudyConfig(scenes=args.scenes, seed=args.seed), AssetLibrary(args.assets),
                     command=args.command_line)
    for group in key["groups"]:
        short = f" (of {args.scenes} asked for: only {group['available']} rooms every run finished)" \
            if group["scenes"] < args.scenes else ""
        print(f"{group['generator']} {group['room_type']}: {group['scenes']} sets of {len(group['methods'])} "
              f"results{short}")
    print(f"wrote {args.out / 'index.html'} and {len(key['sets'])} sets; the key is {args.out / 'key.json'}: "
          "publish the folder without it")
    return 0


def _report(args) -> int:
    answers = write_study_report(args.answers, args.key, args.out, args.reference)
    for line in answers.refused:
        print(f"left out: {line}", file=sys.stderr)
    print(f"wrote {args.out / 'report.md'} and {args.out / 'trials.csv'}: "
          f"{answers.trials.drop_duplicates(['participant', 'set']).shape[0]} trials counted, "
          f"{len(answers.refused)} left out")
    return 0
