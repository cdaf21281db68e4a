"""Agents that plan a whole episode at reset, and the way from a target layout to the moves
of the action space: for optimisers that work on continuous positions (Sync2Gen-Opt's
L-BFGS, or any other), whose result has to be reached with the same legal 0.1 m moves and
step budget as every other agent's."""

from __future__ import annotations

import numpy as np


def moves_toward(env, targets: np.ndarray, budget: int | None = None) -> list[int]:
    """Legal moves that bring the objects of ``env`` (not changed) toward ``targets``.

    Each step moves, of the objects still more than half a step from their target (x, z),
    the one farthest from it along the axis where it is farthest, or along the other axis
    when that move is illegal (a new wall collision); an object that can do neither waits.
    It ends when every object is within half a step of its target, when no object can get
    closer, or after ``budget`` moves (default: the episode's steps still to take).

    Args:
        env: a ``SceneOptEnv`` in the state the moves start from.
        targets: (n_objects, 2) target (x, z) of every object, metres.
        budget: most moves returned.
    """
    twin = env.clone()
    targets = np.asarray(targets, dtype=float).reshape(twin.n_objects, 2)
    budget = twin.config.steps - twin.steps if budget is None else budget
    half = twin.config.step_size / 2
    moves: list[int] = []
    while len(moves) < budget:
        remaining = targets - twin.geometry.layout.obj_pos[:, [0, 2]]
        far = np.abs(remaining)
        order = np.argsort(-far.max(axis=1), kind="stable")
        mask = twin.action_mask()
        taken = None
        for i in order:
            if far[i].max() <= half:
                break
            for axis in np.argsort(-far[i], kind="stable"):
                if far[i, axis] <= half:
                    continue
                d = 2 * axis + (0 if remaining[i, axis] > 0 else 1)
                action = twin.encode(int(i), d)
                if mask[action]:
                    taken = action
                    break
            if taken is not None:
                break
        if taken is None:
            break
        twin.simulate(taken)
        moves.append(taken)
    return moves


class PlannedAgent:
    """An agent that plans its episode at ``reset`` and then plays the plan and stops.

    Subclasses define ``plan(env, rng) -> list[int]``, the legal actions to take from the
    episode's first state (at most its step budget)."""

    def reset(self, env, seed: int) -> None:
        self.actions = self.plan(env, np.random.default_rng(seed))
        self.played = 0

    def plan(self, env, rng: np.random.Generator) -> list[int]:
        raise NotImplementedError

    def act(self, env) -> int:
        if self.played < len(self.actions):
            self.played += 1
            return self.actions[self.played - 1]
        return env.stop_actions[0]


class TargetLayoutAgent(PlannedAgent):
    """An agent that computes a target layout at ``reset`` and walks to it (``moves_toward``).

    Subclasses define ``target_layout(env, rng) -> (n_objects, 2)``, the target (x, z) of
    every object."""

    def plan(self, env, rng: np.random.Generator) -> list[int]:
        return moves_toward(env, self.target_layout(env, rng))

    def target_layout(self, env, rng: np.random.Generator) -> np.ndarray:
        raise NotImplementedError
