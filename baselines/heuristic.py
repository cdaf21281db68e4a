"""The heuristic agent: rules 1–3 of paper §6.2."""

from __future__ import annotations

from typing import Literal

import numpy as np

from haisor_bench.geometry import VOLUME_TOLERANCE, prism_overlap
from haisor_bench.spatial import rotate_xz

FRONT_CLEARANCE = 0.3  # Rule 3: m kept free in front of objects with movable parts


class HeuristicAgent:
    """Rules 1–3 of paper §6.2: separate collisions, leave walls, clear drawer fronts.

    Pulls objects out of walls toward the room's centre, pushes one of each colliding pair
    away from the other, and keeps 0.3 m free in front of objects with movable parts;
    stops when nothing applies.

    Args:
        choice: which pair and which of its objects move. "random": a random pair, a random
            one of its two objects first (the paper's heuristic). "deepest": the pair that
            overlaps most (rule 3's intrusions after every collision), its smaller object
            first, so the action is a function of the state: the demonstrator for
            imitation (Eq. 12), whose loss cannot fall below the margin c on states where
            the demonstrated action is drawn at random among several.
    """

    name = "heuristic"

    def __init__(self, choice: Literal["random", "deepest"] = "random"):
        self.choice = choice

    def reset(self, env, seed: int) -> None:
        self.rng = np.random.default_rng(seed)

    def act(self, env) -> int:
        geo = env.geometry
        layout = geo.layout
        mask = env.action_mask()
        pos = layout.obj_pos[:, [0, 2]]
        # Rule 2: an object through a wall moves toward the room's centre.
        center = layout.floor.mean(axis=0)
        for i in np.flatnonzero(geo.wall_colliding()):
            action = self._move(env, mask, int(i), center - pos[i])
            if action is not None:
                return action
        # Rule 1, with rule 3's clearance counted as part of the object: one of a
        # colliding pair (picked as ``choice`` says) moves away from the other along the
        # dominant axis of the vector between them.
        for i, j in self._ordered(geo, list(geo.colliding_pairs()), self._clearance_intrusions(layout)):
            for mover, other in ((i, j), (j, i)):
                action = self._move(env, mask, mover, pos[mover] - pos[other])
                if action is not None:
                    return action
        return env.stop_actions[0]

    def _ordered(self, geo, collisions: list[tuple[int, int]], intrusions: list[tuple[int, int]]):
        """The pairs in the order they are tried, each with its first mover first (random
        mode draws each pair's order only when the pair is reached)."""
        if self.choice == "random":
            pairs = collisions + intrusions
            for k in self.rng.permutation(len(pairs)):
                i, j = pairs[k]
                yield (i, j) if self.rng.random() < 0.5 else (j, i)
            return
        overlap = geo.object_overlaps()
        volume = np.prod(geo.layout.obj_size, axis=1)
        for pairs in (collisions, intrusions):
            for i, j in sorted(pairs, key=lambda p: (-overlap[p], p)):
                yield (j, i) if volume[j] < volume[i] else (i, j)

    def _move(self, env, mask, i: int, direction: np.ndarray) -> int | None:
        """The legal move of object ``i`` along the dominant axis of ``direction``, else
        along the other axis."""
        dx, dz = direction
        if dx == 0 and dz == 0:
            dx, dz = self.rng.normal(size=2)
        x_move = 0 if dx > 0 else 1
        z_move = 2 if dz > 0 else 3
        for d in ((x_move, z_move) if abs(dx) >= abs(dz) else (z_move, x_move)):
            action = env.encode(i, d)
            if mask[action]:
                return action
        return None

    @staticmethod
    def _clearance_intrusions(layout) -> list[tuple[int, int]]:
        """(i, j): a part of object j stands in the 0.3 m in front of object i, an object
        with movable parts (the box as wide and tall as i)."""
        out = []
        owners = layout.part_owner
        for i in range(layout.n_objects):
            if not layout.part_movable[owners == i].any():
                continue
            w, h, d = layout.obj_size[i]
            local = np.array([[-w / 2, d / 2], [w / 2, d / 2], [w / 2, d / 2 + FRONT_CLEARANCE],
                              [-w / 2, d / 2 + FRONT_CLEARANCE]])
            front = rotate_xz(local, layout.obj_yaw[i]) + layout.obj_pos[i, [0, 2]]
            y = (layout.obj_pos[i, 1], layout.obj_pos[i, 1] + h)
            hit = {int(owners[k]) for k in range(len(owners)) if owners[k] != i
                   and prism_overlap(front, y, layout.part_poly[k], tuple(layout.part_y[k])) > VOLUME_TOLERANCE}
            out.extend((i, j) for j in sorted(hit))
        return out
