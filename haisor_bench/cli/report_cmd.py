"""``report RUN_DIR... [--suite table1|table3] [--out DIR]``: the report of several runs."""

from __future__ import annotations

import tempfile
from pathlib import Path

from haisor_bench.bench.publish import write_publication
from haisor_bench.bench.results import load_results
from haisor_bench.bench.suites import available_suites, load_suite
from haisor_bench.metrics import second_tables

SUITE_TITLES = {"table1": "Table 1: comparison with other optimisation methods",
                "table3": "Table 3: ablations of HAISOR"}


def configure(parser) -> None:
    parser.add_argument("runs", nargs="+", type=Path, metavar="RUN_DIR", help="run folders, or suite folders")
    parser.add_argument("--suite", choices=available_suites(), default=None,
                        help="report the runs as this suite: its title, its agents' order, HAISOR as reference")
    parser.add_argument("--out", type=Path, default=None, metavar="DIR",
                        help="write report.md, report.html, results.csv and figures/ there (default: print "
                             "report.md)")
    parser.add_argument("--reference", default=None, metavar="AGENT",
                        help="the agent every other is compared with, scene by scene (default: the last "
                             "agent, or haisor in a suite)")
    parser.add_argument("--allow-mixed", action="store_true",
                        help="report runs that differ in scenes, step budget or manipulation fidelity, saying so")
    parser.add_argument("--title", default=None, help="the report's heading (default: from the suite or the runs)")
    parser.add_argument("--metrics", action="append", choices=second_tables(), default=[],
                        help="add a second table: another benchmark's scene metrics, or doors and windows; "
                             "repeatable (default: none)")


def run(args) -> int:
    df = load_results(*args.runs)
    title, reference = args.title, args.reference
    if args.suite:
        suite = load_suite(args.suite)
        order = {agent: k for k, agent in enumerate(("input", *suite.agents))}
        df = df.iloc[sorted(range(len(df)), key=lambda k: order.get(df["agent"].iloc[k], len(order)))]
        title = title or SUITE_TITLES.get(args.suite, args.suite)
        reference = reference or ("haisor" if "haisor" in suite.agents else None)
    title = title or "Benchmark report: " + ", ".join(str(r) for r in args.runs)
    if args.out is not None:
        written = write_publication(df, args.runs, args.out, title, reference, args.allow_mixed, tuple(args.metrics))
        print("wrote " + ", ".join(str(p) for p in written[:3]) + f" and {len(written) - 3} figures")
        return 0
    with tempfile.TemporaryDirectory() as folder:
        write_publication(df, args.runs, Path(folder), title, reference, args.allow_mixed, tuple(args.metrics))
        print((Path(folder) / "report.md").read_text(encoding="utf-8"))
    return 0
