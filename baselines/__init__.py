"""Baseline agents, written against the public agent API as any plug-in would be, and
registered through the ``haisor_bench.agents`` entry points of this distribution."""
