"""The agent plug-in API: what an agent is (``base``), where agents are found
(``registry``), how their settings are typed (``settings``) and the one episode loop
(``episode``)."""

from haisor_bench.agents.base import Agent, agent_checkpoints, prepare
from haisor_bench.agents.episode import Episode, Step, run_episode
from haisor_bench.agents.registry import (
    AGENTS, ENTRY_POINT_GROUP, agent_name, available_agents, load_agent, register_agent,
)
from haisor_bench.agents.settings import (
    Setting, agent_settings, describe_settings, make_agent, parse_agent_args, resolve_settings,
)

__all__ = ["AGENTS", "ENTRY_POINT_GROUP", "Agent", "Episode", "Setting", "Step", "agent_checkpoints", "agent_name",
           "agent_settings", "available_agents", "describe_settings", "load_agent", "make_agent", "parse_agent_args",
           "prepare", "register_agent", "resolve_settings", "run_episode"]
