"""``run``: a benchmark run of one agent on a task."""

from __future__ import annotations

import re
import sys
from pathlib import Path

from haisor_bench.agents import parse_agent_args
from haisor_bench.bench import RunSpec, Task, failed_rows, load_task, override, read_rows, run_benchmark
from haisor_bench.bench.executors import BACKENDS, make_executor
from haisor_bench.cli.common import add_agent_options, add_assets_option, add_checkpoints_option, add_env_options
from haisor_bench.scene import ROOM_TYPES

DEFAULTS = Task()


def configure(parser) -> None:
    add_agent_options(parser)
    parser.add_argument("--gen", default=None, metavar="NAME", help=f"scene source (default: {DEFAULTS.generator})")
    parser.add_argument("--room", choices=ROOM_TYPES, default=None,
                        help="one room type (default: both)")
    parser.add_argument("--scenes", type=int, default=None,
                        help=f"scenes per room type (default: {DEFAULTS.scenes})")
    parser.add_argument("--seed", type=int, default=None,
                        help=f"seed of scenes and episodes (default: {DEFAULTS.seed})")
    add_env_options(parser, override=True)
    parser.add_argument("--task", default=None, metavar="FILE",
                        help="a task file, or the name of one in tasks/; options given here override it")
    parser.add_argument("--out", type=Path, default=None, metavar="DIR",
                        help="run directory (default: runs/AGENT-TASK-seedS)")
    parser.add_argument("--workers", type=int, default=1, help="parallel workers (default: 1)")
    parser.add_argument("--backend", choices=BACKENDS, default="local",
                        help="local: this machine's processes; ray: a Ray cluster (default: local)")
    parser.add_argument("--address", default=None, metavar="ADDR",
                        help="the Ray cluster's address (default: start a local Ray instance)")
    parser.add_argument("--resume", action="store_true", help="continue an interrupted run in --out")
    parser.add_argument("--no-images", action="store_true", help="skip the before/after pictures")
    add_assets_option(parser)
    add_checkpoints_option(parser)


def run(args) -> int:
    task = load_task(args.task) if args.task else DEFAULTS
    task = override(task, generator=args.gen, rooms=(args.room,) if args.room else None, scenes=args.scenes,
                    seed=args.seed, steps=args.steps, manip=args.manip, free_space_sampling=args.free_space_sampling,
                    agent=parse_agent_args(args.agent_arg) or None)
    if not args.task:
        task = override(task, name=f"{task.generator}-{'-'.join(task.rooms) if args.room else 'all'}")
    out = args.out or Path("runs") / _slug(f"{args.agent}-{task.name}-seed{task.seed}")
    spec = RunSpec(task=task, agent=args.agent, out=out, assets=str(args.assets) if args.assets else None,
                   checkpoints=str(args.checkpoints) if args.checkpoints else None,
                   images=not args.no_images)
    executor = make_executor(args.backend, args.workers, args.address)
    run_benchmark(spec, executor, resume=args.resume, command=args.command_line)
    print((out / "report.md").read_text(encoding="utf-8"))
    print(f"results in {out}")
    failed = failed_rows(read_rows(out))
    if failed:
        print(f"{len(failed)} scene runs failed (status \"failed\" in {out / 'results.jsonl'}; tracebacks in "
              f"{out / 'errors'})", file=sys.stderr)
        return 3
    return 0


def _slug(text: str) -> str:
    """A directory name from agent and task names, which may hold ``module:Class`` or a path."""
    return re.sub(r"[^A-Za-z0-9._-]+", ".", text).strip(".")
