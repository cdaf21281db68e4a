"""The random agent (paper §7.2 (1))."""

from __future__ import annotations

import numpy as np


class RandomAgent:
    """Picks uniformly among the legal actions, stop included (paper §7.2 (1))."""

    name = "random"

    def reset(self, env, seed: int) -> None:
        self.rng = np.random.default_rng(seed)

    def act(self, env) -> int:
        return int(self.rng.choice(np.flatnonzero(env.action_mask())))
