"""Faults injected into a run for the soak test, as an agent plug-in
(``tests.soak.faults:FaultyHeuristic``): every worker process imports the agent's module, so
importing this one is what puts the faults into the workers (and only there: the test
process never imports it). Which scene has which fault: ``plan.py``.
"""

from __future__ import annotations

import math
from collections import Counter

from baselines.heuristic import HeuristicAgent
from haisor_bench import metrics
from haisor_bench.geometry.manipulation import PartTrial
from tests.soak.plan import fault_of, index_of


class FaultyHeuristic(HeuristicAgent):
    """The heuristic, except on the scenes whose fault is "agent"."""

    name = "faulty-heuristic"

    def reset(self, env, seed: int) -> None:
        if fault_of(index_of(env.scene.id)) == "agent":
            raise RuntimeError(f"injected agent fault in {env.scene.id}")
        super().reset(env, seed)


_evaluations: Counter = Counter()
_trials = metrics.manipulation_trials


def _nan_on_the_result(layout, level, scene=None, *args, **kwargs):
    """The real trials; NaN in every one when a "nan" scene is evaluated a second time (the
    agent's result: the first evaluation is the input's)."""
    trials = _trials(layout, level, scene, *args, **kwargs)
    if scene is None or not scene.id.startswith("soak-") or fault_of(index_of(scene.id)) != "nan":
        return trials
    _evaluations[scene.id] += 1
    if _evaluations[scene.id] < 2:
        return trials
    return [PartTrial(t.object_index, t.part_index, t.stand_ok, math.nan) for t in trials] or \
        [PartTrial(0, 0, True, math.nan)]


metrics.manipulation_trials = _nan_on_the_result
