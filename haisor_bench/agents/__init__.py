"""The agent plug-in API: what an agent is (``base``), where agents are found
(``registry``), how their settings are typed (``settings``), the one episode loop
(``episode``), and agents that plan their episode or walk to a target layout (``target``)."""

from haisor_bench.agents.base import Agent, agent_checkpoints, agent_note, make_env, prepare
from haisor_bench.agents.episode import Episode, Step, run_episode
from haisor_bench.agents.registry import (
    AGENTS, ENTRY_POINT_GROUP, agent_name, available_agents, load_agent, register_agent,
)
from haisor_bench.agents.settings import (
    Setting, agent_settings, describe_settings, make_agent, parse_agent_args, resolve_settings,
)
from haisor_bench.agents.target import PlannedAgent, TargetLayoutAgent, moves_toward

__all__ = ["AGENTS", "ENTRY_POINT_GROUP", "Agent", "Episode", "PlannedAgent", "Setting", "Step", "TargetLayoutAgent",
           "agent_checkpoints", "agent_name", "agent_note", "agent_settings", "available_agents", "describe_settings",
           "load_agent", "make_agent", "make_env", "moves_toward", "parse_agent_args", "prepare", "register_agent",
           "resolve_settings", "run_episode"]
