"""Helpers shared by the subcommands."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from tqdm import tqdm

from haisor_bench.env import EnvConfig
from haisor_bench.errors import InputError
from haisor_bench.geometry import BODIES
from haisor_bench.generators import GENERATORS
from haisor_bench.metrics import FREE_SPACE_SAMPLING, MANIPULATION_LEVELS


def add_agent_options(parser, required: bool = True) -> None:
    parser.add_argument("--agent", required=required, metavar="NAME",
                        help="a registered agent (see `agents`) or package.module:ClassName"
                        + ("" if required else " (a suite names its own)"))
    parser.add_argument("--agent-arg", action="append", default=[], metavar="KEY=VALUE",
                        help="a setting of the agent, repeatable (`agents NAME` lists them; default: none)")


def add_env_options(parser, override: bool = False, steps: bool = True) -> None:
    """``--steps``, ``--manip``, ``--body`` and ``--free-space-sampling``, defaulting to ``EnvConfig``;
    with ``override`` they default to None (a task file's values stand unless given)."""
    env = EnvConfig()

    def default(value):
        return None if override else value

    if steps:
        parser.add_argument("--steps", type=int, default=default(env.steps),
                            help=f"step budget per scene (default: {env.steps})")
    parser.add_argument("--manip", choices=MANIPULATION_LEVELS, default=default(env.manip),
                        help="movable-manipulation fidelity: the SAPIEN humanoid (physics, the reference), the "
                             f"fast proxy (kinematic) or none (default: {env.manip})")
    add_body_option(parser, "whose free space and reach", default(env.body))
    parser.add_argument("--free-space-sampling", choices=FREE_SPACE_SAMPLING,
                        default=default(env.free_space_sampling),
                        help=f"random points in every grid cell (eight draws from the floor's seed, averaged), or "
                             f"the cell centres (default: {env.free_space_sampling})")


def add_body_option(parser, what: str, default: str | None = EnvConfig().body) -> None:
    parser.add_argument("--body", choices=list(BODIES), default=default,
                        help=f"{what}: the paper's adult, a wheelchair user or a child (docs/metrics.md, Bodies; "
                             f"another body's physics manipulation is the kinematic trial; default: "
                             f"{default or EnvConfig().body})")


FILE_OPTIONS = {"format": "a file's format when its content is ambiguous (see `export --help` and docs/importing.md)",
                "floors": "where the rooms that a file only names are (ATISS's preprocessed rooms, import-3dfront's)",
                "sizes": "JSON map of model id → {size, category}, for files that name models, not sizes",
                "classes": "class names of index or one-hot labels (ATISS's dataset_stats.txt, or a JSON list)",
                "unit": "LayoutGPT's unit, px or m (default: the one its file name says)"}


def add_file_options(parser) -> None:
    """``--format``, ``--floors``, ``--sizes``, ``--classes``, ``--unit``: the options of a
    ``--gen file:PATH`` source, written into its spec (``file:PATH?format=...``)."""
    group = parser.add_argument_group("file sources (--gen file:PATH)")
    for key, text in FILE_OPTIONS.items():
        group.add_argument(f"--{key}", default=None, metavar="NAME" if key in ("format", "unit") else "PATH",
                           help=text, dest=f"file_{key}")


def file_spec(spec: str | None, args) -> str | None:
    """``spec`` with the given file options added to its query; they need a ``file:`` source."""
    given = [(key, getattr(args, f"file_{key}")) for key in FILE_OPTIONS if getattr(args, f"file_{key}") is not None]
    if not given:
        return spec
    if spec is None or not spec.startswith("file:"):
        raise InputError(f"--{given[0][0]} is an option of a file source: it needs --gen file:PATH")
    query = "&".join(f"{key}={value}" for key, value in given)
    return f"{spec}{'&' if '?' in spec else '?'}{query}"


def add_assets_option(parser) -> None:
    parser.add_argument("--assets", type=Path, default=None, metavar="DIR",
                        help="asset library folder (default: the bundled library)")


def add_checkpoints_option(parser) -> None:
    parser.add_argument("--checkpoints", type=Path, default=None, metavar="DIR",
                        help="folder of the rationality checkpoints (default: assets/checkpoints)")


def print_names(described: dict[str, str], footer: str) -> None:
    """One line per name with its description, aligned, then ``footer``."""
    width = max(map(len, described), default=0)
    for name, description in described.items():
        print(f"{name:{width}s}  {description}")
    print(f"\n{footer}")


def print_json(data) -> None:
    json.dump(_rounded(data), sys.stdout, indent=2)
    sys.stdout.write("\n")


def progress(items, desc: str, min_items: int = 0, total: int | None = None):
    """A progress bar on stderr for long loops (quiet for short ones); ``total`` for
    iterators without a length."""
    total = len(items) if total is None else total
    return tqdm(items, desc=desc, unit="it", file=sys.stderr, total=total, disable=total < min_items,
                dynamic_ncols=True)


def _rounded(value, digits: int = 6):
    if isinstance(value, float):
        return round(value, digits) + 0.0
    if isinstance(value, dict):
        return {k: _rounded(v, digits) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_rounded(v, digits) for v in value]
    return value


def add_source_list(parser) -> None:
    """Append every scene source ``--gen`` can name, with what it is, to the parser's epilog."""
    width = max(map(len, GENERATORS))
    listed = "\n".join(f"  {name:{width}s}  {GENERATORS.description(name)}" for name in GENERATORS)
    parser.epilog = f"{parser.epilog}\n\nscene sources (--gen):\n{listed}" if parser.epilog else \
        f"scene sources (--gen):\n{listed}"


def examples(lines) -> str:
    """A parser's epilog: its example command lines."""
    return "examples:\n" + "\n".join(f"  python -m haisor_bench {line}" for line in lines)
