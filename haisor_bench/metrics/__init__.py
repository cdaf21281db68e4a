"""The benchmark's metrics of a scene (DESIGN.md): collisions, free space, movable
manipulation and rationality accuracy. Pure functions of a scene; the environment, the
search and the reports all call these."""

from __future__ import annotations

from typing import Any

import numpy as np

from haisor_bench.assets import AssetLibrary
from haisor_bench.geometry import Layout, PartTrial, SceneGeometry, kinematic_trials, openable
from haisor_bench.metrics.rationality import Rationality, RationalityRegressor, native_bfloat16
from haisor_bench.scene.model import Scene

__all__ = ["FREE_SPACE_SAMPLING", "MANIPULATION_LEVELS", "Rationality", "RationalityRegressor", "compute_metrics",
           "manipulation_trials", "native_bfloat16"]

MANIPULATION_LEVELS = ("physics", "kinematic", "none")
FREE_SPACE_SAMPLING = ("random", "center")


def manipulation_trials(layout: Layout, level: str, scene: Scene | None = None,
                        library: AssetLibrary | None = None) -> list[PartTrial]:
    """One trial per openable part at the given fidelity: "physics" (a SAPIEN world of
    ``scene``, whose objects must stand where ``layout`` has them), "kinematic" or "none"."""
    if level == "none":
        return []
    if level == "kinematic":
        return kinematic_trials(layout)
    if level == "physics":
        from haisor_bench.sim import physics_trials  # SAPIEN loads only when asked for

        return physics_trials(scene, library or AssetLibrary())
    raise ValueError(f"unknown manipulation level {level!r} (one of {MANIPULATION_LEVELS})")


def compute_metrics(scene: Scene, manip: str = "kinematic", free_space_sampling: str = "random",
                    seed: int = 0, library: AssetLibrary | None = None, accuracy: bool = True,
                    rationality: Rationality | None = None) -> dict[str, Any]:
    """All metrics of one scene.

    Args:
        manip: fidelity of movable manipulation: "physics" (SAPIEN), "kinematic" (the
            swept-volume proxy) or "none" (not measured: null).
        free_space_sampling: one random point per grid cell ("random", from ``seed``) or
            the cell centres ("center").
        seed: seed of the free-space sampling.
        library: the asset library the scene's assets come from (default: bundled).
        accuracy: score rationality (False: null).
        rationality: the regressors B that give the accuracy (default: the shipped ones;
            pass one instance to score many scenes without reloading).
    Returns:
        ``n_wall``, ``n_obj``, ``collision`` (3·n_wall + n_obj), ``free_space``,
        ``free_area`` (m²), ``movable_manipulation`` (mean p over openable parts; null
        when there are none or manip is "none"), ``n_movable``, ``parts`` (one entry per
        openable part) and ``accuracy`` (100 × regressor B's score).
    """
    if manip not in MANIPULATION_LEVELS:
        raise ValueError(f"unknown manipulation level {manip!r} (one of {MANIPULATION_LEVELS})")
    library = library or AssetLibrary()
    geo = SceneGeometry.from_scene(scene, library.parts, free_space_sampling, seed)
    layout = geo.layout
    parts: list[dict[str, Any]] = []
    for trial in manipulation_trials(layout, manip, scene, library):
        part = layout.parts[trial.part_index]
        parts.append({"object": layout.object_ids[trial.object_index], "part": part.link,
                      "joint": part.joint.type, "p": trial.p, "stand_ok": trial.stand_ok,
                      "reason": trial.reason})
    n_movable = sum(openable(p) for p in layout.parts)
    return {
        "n_wall": geo.n_wall,
        "n_obj": geo.n_obj,
        "collision": geo.collision,
        "free_space": geo.free_space,
        "free_area": geo.free_area,
        "movable_manipulation": float(np.mean([p["p"] for p in parts])) if parts else None,
        "n_movable": n_movable,
        "parts": parts,
        "accuracy": 100.0 * (rationality or Rationality("B"))(layout, scene.room_type) if accuracy else None,
    }
