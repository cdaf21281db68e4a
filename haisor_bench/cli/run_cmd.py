"""``run``: a benchmark run of one agent on a task."""

from __future__ import annotations

import re
import sys
from pathlib import Path

from haisor_bench.bench import RunSpec, Task, load_task, override, run_benchmark
from haisor_bench.cli.common import add_assets_option, add_checkpoints_option
from haisor_bench.metrics import MANIPULATION_LEVELS
from haisor_bench.scene import ROOM_TYPES


def configure(parser) -> None:
    parser.add_argument("--agent", required=True, metavar="NAME",
                        help="a registered agent (see `agents`) or package.module:ClassName")
    parser.add_argument("--gen", default=None, metavar="NAME", help="scene source (default: atiss)")
    parser.add_argument("--room", choices=ROOM_TYPES, default=None,
                        help="one room type (default: both)")
    parser.add_argument("--scenes", type=int, default=None, help="scenes per room type (default: 10)")
    parser.add_argument("--seed", type=int, default=None, help="seed of scenes and episodes (default: 0)")
    parser.add_argument("--steps", type=int, default=None, help="step budget per scene (default: 80)")
    parser.add_argument("--task", default=None, metavar="FILE",
                        help="a task file, or the name of one in tasks/; options given here override it")
    parser.add_argument("--out", type=Path, default=None, metavar="DIR",
                        help="run directory (default: runs/AGENT-TASK-seedS)")
    parser.add_argument("--workers", type=int, default=1, help="parallel processes (default: 1)")
    parser.add_argument("--backend", choices=("local", "ray"), default="local")
    parser.add_argument("--resume", action="store_true", help="continue an interrupted run in --out")
    parser.add_argument("--manip", choices=MANIPULATION_LEVELS, default=None,
                        help="movable-manipulation fidelity of evaluation and final reward (default: physics)")
    parser.add_argument("--no-images", action="store_true", help="skip the before/after pictures")
    add_assets_option(parser)
    add_checkpoints_option(parser)


def run(args) -> int:
    task = load_task(args.task) if args.task else Task(name="custom", generator="atiss")
    generator = args.gen
    task = override(task, generator=generator, rooms=(args.room,) if args.room else None,
                    scenes=args.scenes, seed=args.seed, steps=args.steps, manip=args.manip)
    if not args.task:
        task = override(task, name=f"{task.generator}-{'-'.join(task.rooms) if args.room else 'all'}")
    out = args.out or Path("runs") / _slug(f"{args.agent}-{task.name}-seed{task.seed}")
    spec = RunSpec(task=task, agent=args.agent, out=out, assets=str(args.assets) if args.assets else None,
                   checkpoints=str(args.checkpoints) if args.checkpoints else None,
                   images=not args.no_images)
    run_benchmark(spec, workers=args.workers, backend=args.backend, resume=args.resume,
                  command=sys.argv)
    print((out / "report.md").read_text(encoding="utf-8"))
    print(f"results in {out}")
    return 0


def _slug(text: str) -> str:
    """A directory name from agent and task names, which may hold ``module:Class`` or a path."""
    return re.sub(r"[^A-Za-z0-9._-]+", ".", text).strip(".")
