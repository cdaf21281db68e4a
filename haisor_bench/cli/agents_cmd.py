"""``agents``: every agent that can be named, with what it does."""

from __future__ import annotations

from haisor_bench.agents import available_agents


def configure(parser) -> None:
    pass


def run(args) -> int:
    agents = available_agents()
    width = max(map(len, agents), default=0)
    for name, description in agents.items():
        print(f"{name:{width}s}  {description}")
    print("\nAny agent class can also be named as package.module:ClassName.")
    return 0
