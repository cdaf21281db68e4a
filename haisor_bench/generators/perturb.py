"""Perturbed rooms (paper §7.3): every object moved along the floor in a random direction
by the same distance d_rand · d_max, d_rand ~ U(0, 1). The rationality regressors learn
from such rooms (score 1 − d_rand), and ``--gen perturbed:SOURCE`` gives agents flawed
rooms to repair before any learned generator is at hand."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from haisor_bench.assets import AssetLibrary
from haisor_bench.generators.base import GENERATORS, scene_rng
from haisor_bench.scene.model import Scene

D_MAX = {"bedroom": 0.35, "livingroom": 1.00}  # metres (§7.3)


def perturb(scene: Scene, rng: np.random.Generator, d_rand: float | None = None) -> tuple[Scene, float]:
    """The scene with every object moved by ``d_rand · d_max`` in its own random direction;
    returns it with ``d_rand`` (drawn from U(0, 1) when not given)."""
    if d_rand is None:
        d_rand = float(rng.uniform(0.0, 1.0))
    distance = d_rand * D_MAX[scene.room_type]
    angles = rng.uniform(0.0, 2 * np.pi, size=len(scene.objects))
    objects = []
    for obj, angle in zip(scene.objects, angles):
        x, y, z = obj.position
        objects.append(replace(obj, position=(x + distance * float(np.cos(angle)), y,
                                              z + distance * float(np.sin(angle)))))
    return replace(scene, objects=tuple(objects)), d_rand


class PerturbedSource:
    """``perturbed:SOURCE``: the rooms of SOURCE, perturbed as in §7.3."""

    def __init__(self, base, base_name: str):
        self.base = base
        self.name = f"perturbed:{base_name}"

    def scene(self, room_type: str, seed: int, index: int) -> Scene:
        scene = self.base.scene(room_type, seed, index)
        moved, _ = perturb(scene, scene_rng(self.name, room_type, seed, index))
        return replace(moved, id=f"{scene.id}-perturbed")


@GENERATORS.register("perturbed", "another source's rooms with every object moved (§7.3), e.g. perturbed:designer")
def _perturbed(argument: str | None, library: AssetLibrary) -> PerturbedSource:
    from haisor_bench.generators import make_source

    base = argument or "designer"
    return PerturbedSource(make_source(base, library), base)
