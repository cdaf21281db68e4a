"""The study tests' rooms and their three scripted raters.

``RATERS`` is a three-rater, two-set example whose report is computed by hand in
``EXPECTED``: the test of the report writes it as answer files, the test of the page enters
it in the browser. They are scripted raters, not people.
"""

import json
import math

import pytest

from haisor_bench.bench import RunSpec, Task, run_benchmark
from haisor_bench.env import EnvConfig
from haisor_bench.study.answers import ANSWERS_FORMAT

TASK = Task(name="study", generator="perturbed:designer", rooms=("bedroom",), scenes=2,
            env=EnvConfig(steps=15, manip="kinematic"))
AGENTS = ("random", "heuristic")
METHODS = ("input", *AGENTS)

# RATERS[participant][k][criterion][method]: the place (1 the best) the participant gave the
# method in the study's k-th set.
RATERS = {
    "rater-1": [{"rationality": {"input": 1, "random": 3, "heuristic": 2},
                 "affordance": {"input": 3, "random": 2, "heuristic": 1}},
                {"rationality": {"input": 2, "random": 3, "heuristic": 1},
                 "affordance": {"input": 3, "random": 1, "heuristic": 2}}],
    "rater-2": [{"rationality": {"input": 1, "random": 2, "heuristic": 3},
                 "affordance": {"input": 3, "random": 2, "heuristic": 1}},
                {"rationality": {"input": 1, "random": 3, "heuristic": 2},
                 "affordance": {"input": 3, "random": 1, "heuristic": 2}}],
    "rater-3": [{"rationality": {"input": 2, "random": 3, "heuristic": 1},
                 "affordance": {"input": 3, "random": 2, "heuristic": 1}},
                {"rationality": {"input": 1, "random": 3, "heuristic": 2},
                 "affordance": {"input": 3, "random": 1, "heuristic": 2}}],
}

# By hand, with m = 3 results and n = 6 trials per criterion; scores are 3 − rank.
EXPECTED = {
    "rationality": {
        # input's scores 2, 1, 2, 2, 1, 2 (rater by rater, set by set); random's 0, 0, 1, 0, 0, 0; heuristic's
        # 1, 2, 0, 1, 2, 1.
        "scores": {"input": 10 / 6, "random": 1 / 6, "heuristic": 7 / 6},
        # set 1: rank sums (4, 8, 6) about 6, S = 8, W = 12·8 / (3²·(3³ − 3)) = 4/9; set 2: (4, 9, 5), S = 14,
        # W = 7/9; their mean 11/18.
        "kendalls_w": 11 / 18,
        # rank sums over the six trials (8, 17, 11): χ² = 12 / (6·3·4) · (64 + 289 + 121) − 3·6·4 = 7, and with
        # 2 degrees of freedom p = e^(−7/2).
        "friedman": (7.0, math.exp(-3.5)),
        # against heuristic, trial by trial: input − heuristic = 1, −1, 2, 1, −1, 1 (mean 0.5; mid-ranks 3, 3, 6,
        # 3, 3, 3, W⁻ = 6, and 17 of the 64 sign patterns give W⁺ ≤ 6: p = 2·17/64); random − heuristic = −1, −2,
        # 1, −1, −2, −1 (mean −1; mid-ranks 2.5 and 5.5, W⁺ = 2.5, reached by 5 of 64 patterns: p = 2·5/64).
        "versus": {"input": (0.5, 34 / 64), "random": (-1.0, 10 / 64)},
    },
    "affordance": {
        "scores": {"input": 0.0, "random": 1.5, "heuristic": 1.5},
        "kendalls_w": 1.0,  # the three raters agree on both sets
        # rank sums (18, 9, 9): χ² = 12 / 72 · 486 − 72 = 9, p = e^(−9/2).
        "friedman": (9.0, math.exp(-4.5)),
        # input − heuristic = −2, −1, … all negative: only 1 of 64 patterns, p = 2/64; random − heuristic = −1, 1,
        # −1, 1, −1, 1: W⁺ = W⁻, p = 1.
        "versus": {"input": (-1.5, 2 / 64), "random": (0.0, 1.0)},
    },
}


def displayed_ranks(rater: str, k: int, order: list[str]) -> dict[str, list[int]]:
    """The rater's places for the k-th set, by criterion, in the order the page shows its
    results (``order``: the key's methods of that set)."""
    return {criterion: [given[method] for method in order] for criterion, given in RATERS[rater][k].items()}


def answers_file(path, study: str, participant: str, sets: list[dict], rater: str = "scripted"):
    """An answers file as the page exports it."""
    path.write_text(json.dumps({"format": ANSWERS_FORMAT, "study": study, "participant": participant,
                                "rater": rater, "sets": sets}))
    return path


@pytest.fixture(scope="session")
def study_runs(tmp_path_factory):
    """Runs of the random and the heuristic agent on two perturbed designer bedrooms."""
    folder = tmp_path_factory.mktemp("study-runs")
    return [run_benchmark(RunSpec(TASK, agent, folder / agent), show_progress=False) for agent in AGENTS]
