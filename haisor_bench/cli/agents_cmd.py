"""``agents [NAME]``: every agent that can be named, with what it does; one agent's
settings."""

from __future__ import annotations

import inspect
import sys

from haisor_bench.agents import available_agents, describe_settings, load_agent
from haisor_bench.agents.registry import name_collisions
from haisor_bench.cli.common import print_names


def configure(parser) -> None:
    parser.add_argument("name", nargs="?", default=None, metavar="NAME",
                        help="show this agent's description and settings")


def run(args) -> int:
    if args.name:
        cls = load_agent(args.name)
        print(f"{args.name}: {inspect.getdoc(cls) or '(no description)'}")
        settings = describe_settings(cls)
        print("\nsettings (--agent-arg KEY=VALUE, or a task's [agent] table):" if settings else "\nno settings")
        for line in settings:
            print(f"  {line}")
        return 0
    print_names(available_agents(),
                "Any agent class can also be named as package.module:ClassName; `agents NAME` lists its settings.")
    collisions = name_collisions()
    for line in collisions:
        print(f"error: {line}", file=sys.stderr)
    return 2 if collisions else 0
