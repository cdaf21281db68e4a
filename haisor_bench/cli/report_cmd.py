"""``report RUN_DIR... [--out DIR]``: one table from several runs' results."""

from __future__ import annotations

import json
from pathlib import Path

from haisor_bench.bench.report import merge_runs, write_report
from haisor_bench.errors import InputError


def configure(parser) -> None:
    parser.add_argument("runs", nargs="+", type=Path, metavar="RUN_DIR")
    parser.add_argument("--out", type=Path, default=None, metavar="DIR",
                        help="write report.md there (default: print it)")
    parser.add_argument("--title", default=None)


def run(args) -> int:
    sources = []
    for run_dir in args.runs:
        path = run_dir / "results.jsonl"
        if not path.is_file():
            raise InputError(f"{run_dir}: no results.jsonl (not a run directory)")
        rows = [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines() if line.strip()]
        sources.append((run_dir, rows))
    rows = merge_runs(sources)
    title = args.title or "Benchmark report: " + ", ".join(str(r) for r in args.runs)
    target = (args.out or Path(".")) / "report.md"
    write_report(rows, target, title=title)
    if args.out is None:
        print(target.read_text(encoding="utf-8"))
        target.unlink()
    else:
        print(f"wrote {target}")
    return 0
