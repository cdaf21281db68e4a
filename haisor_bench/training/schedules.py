"""Learning-rate schedules: a step's factor of the base rate (``Learner.lr_factor``)."""

from __future__ import annotations

import math


def warmup_then_cosine(step: int, warmup: int, total: int) -> float:
    """Linear warm-up over ``warmup`` steps, then a cosine decay over the remaining ones."""
    if step < warmup:
        return (step + 1) / warmup
    return 0.5 * (1 + math.cos(math.pi * min(1.0, (step - warmup) / max(1, total - warmup))))


def cosine_with_ramp(step: int, total: int, ramp: int = 0) -> float:
    """A cosine decay over all ``total`` steps, scaled by a linear ramp over the first
    ``ramp`` steps (none when 0)."""
    cosine = 0.5 * (1 + math.cos(math.pi * min(1.0, step / total)))
    return min(1.0, (step + 1) / ramp) * cosine if ramp else cosine
