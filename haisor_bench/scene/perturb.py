"""Perturbed rooms (paper §7.3): every object moved along the floor in its own random
direction by the same distance d_rand · d_max, d_rand ~ U(0, 1). The rationality
regressors learn from such rooms (score 1 − d_rand); ``--gen perturbed:SOURCE`` gives
agents flawed rooms to repair."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from haisor_bench.exact import sin_cos
from haisor_bench.scene.model import Scene

D_MAX = {"bedroom": 0.35, "livingroom": 1.00}  # metres (§7.3)


def perturbation_shifts(n_objects: int, room_type: str, rng: np.random.Generator,
                        d_rand: float | None = None) -> tuple[np.ndarray, float]:
    """(n_objects, 2) moves in (x, z) and ``d_rand`` (drawn from U(0, 1) when not given)."""
    if d_rand is None:
        d_rand = float(rng.uniform(0.0, 1.0))
    angles = rng.uniform(0.0, 2 * np.pi, size=n_objects)
    distance = d_rand * D_MAX[room_type]
    sin, cos = sin_cos(angles)
    return distance * np.column_stack([cos, sin]), d_rand


def perturb(scene: Scene, rng: np.random.Generator, d_rand: float | None = None) -> tuple[Scene, float]:
    """The scene with every object moved by ``d_rand · d_max`` in its own random direction;
    returns it with ``d_rand``."""
    shifts, d_rand = perturbation_shifts(len(scene.objects), scene.room_type, rng, d_rand)
    objects = tuple(replace(obj, position=(obj.position[0] + float(dx), obj.position[1], obj.position[2] + float(dz)))
                    for obj, (dx, dz) in zip(scene.objects, shifts))
    return replace(scene, objects=objects), d_rand
