"""What no training may learn from, in one place: the designer seeds the shipped models are
measured on (every quality figure of a manifest comes from them) and, for a source of stored
rooms, its test split (``training.data``)."""

from __future__ import annotations

from haisor_bench.errors import InputError

TRAIN_SEED = 0
"""The seed of the designer rooms the shipped models learn from."""
HELD_OUT_SEED = 1000
"""The designer seed whose rooms each training measures what it ships on (the manifest's
``metrics``) and ``gen-stats`` compares with by default."""
RATIONALITY_CHECK_SEED = 4242
"""The tests' second look at the shipped regressors: rooms neither trained on nor measured."""
GENERATOR_CHECK_SEED = 2024
"""The tests' second look at the shipped generators."""
HELD_OUT_SEEDS = (HELD_OUT_SEED, RATIONALITY_CHECK_SEED, GENERATOR_CHECK_SEED)
AGENT_ROOMS_SEED = 31337
"""The seed of the rooms learned agents train on (every source's): not the benchmark's
default seed 0, whose rooms `run` evaluates, nor a held-out seed."""


def refuse_held_out(seed: int, what: str = "training") -> None:
    """A training on a held-out seed would make its own measurement meaningless."""
    if seed in HELD_OUT_SEEDS:
        raise InputError(f"{what}: seed {seed} is held out for measuring the models "
                         f"({', '.join(map(str, HELD_OUT_SEEDS))}); choose another --seed")


def refuse_test_split(split: str, source: str, what: str = "training") -> None:
    """A stored source's test split is what its models are measured on and its tables are
    generated on: no training takes its rooms."""
    if split == "test":
        raise InputError(f"{what}: the test split of {source} is held out; no training takes its rooms")
