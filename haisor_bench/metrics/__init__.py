"""The benchmark's metrics of a scene (DESIGN.md): collisions, free space, movable
manipulation and rationality accuracy. Pure functions of a scene; the environment, the
search and the reports all call these. Each metric is an entry of ``METRICS``."""

from __future__ import annotations

from typing import Any, Literal, get_args

import numpy as np

from haisor_bench.assets import AssetLibrary
from haisor_bench.errors import InputError
from haisor_bench.geometry import (
    ADULT, FREE_SPACE_SAMPLING, Body, FreeSpaceSampling, Layout, PartTrial, SceneGeometry, measured_manipulation,
    kinematic_trials, openable,
)
from haisor_bench.geometry.freespace import free_space_ratio
from haisor_bench.geometry.openings import reached_objects
from haisor_bench.metrics.rationality import Rationality, RationalityRegressor
from haisor_bench.metrics.registry import (
    METRIC_SUITES, METRICS, Metric, MetricInputs, all_metrics, metric_suite, register_metric, second_tables,
    table_metrics,
)
from haisor_bench.scene.model import Scene
from haisor_bench.sim.config import PhysicsConfig, TrialConfig

__all__ = ["FREE_SPACE_SAMPLING", "MANIPULATION_LEVELS", "METRICS", "METRIC_SUITES", "Fidelity", "FreeSpaceSampling",
           "Metric", "MetricInputs", "Rationality", "RationalityRegressor", "all_metrics", "compute_metrics",
           "manipulation_trials", "metric_suite", "register_metric", "second_tables", "table_metrics"]

Fidelity = Literal["physics", "kinematic", "none"]
"""How movable manipulation is measured: the SAPIEN humanoid (the reference), the fast
swept-volume proxy, or not at all."""
MANIPULATION_LEVELS: tuple[str, ...] = get_args(Fidelity)


def _manipulation(x: MetricInputs) -> float | None:
    return float(np.mean([t.p for t in x.trials])) if x.trials else None


def _blocked(kind: str, swing: bool = False):
    """The count of ``kind`` openings blocked in front (or, ``swing``, in their swing);
    null when the scene has none of that kind."""
    def count(x: MetricInputs) -> int | None:
        states = [s for s in x.openings if s.kind == kind]
        if not states:
            return None
        return sum(bool(s.swing_blocked) if swing else s.blocked for s in states)
    return count


def _any_blocked(kind: str):
    """1 when one of the scene's ``kind`` openings is blocked in front, 0 when none is; null
    when it has none (the mean over scenes is the share of rooms with a blocked one)."""
    count = _blocked(kind)

    def blocked(x: MetricInputs) -> float | None:
        n = count(x)
        return None if n is None else float(n > 0)
    return blocked


def _entrance_free_space(x: MetricInputs) -> float | None:
    if x.entrance is None:
        return None
    lay = x.geometry.layout
    cells = float(x.entrance.sum()) / len(x.entrance)  # the mean over the grid's draws
    return free_space_ratio(cells * x.geometry.grid.cell_area, lay.floor_area,
                            lay.object_footprint_area())


def _entrance_reach(x: MetricInputs) -> float | None:
    if x.entrance is None:
        return None
    reached, owners = reached_objects(x.geometry.layout, x.geometry.grid, x.entrance)
    return reached / owners if owners else None


def _accuracy(x: MetricInputs) -> float | None:
    if x.rationality is None:
        return None
    return 100.0 * x.rationality(x.geometry.layout, x.scene.room_type)


# The paper's Table 1 columns (§7.3), in its order, and the counts that explain them.
register_metric(Metric("accuracy", "Accuracy", _accuracy, "higher", digits=1, unit="%", column=True))
register_metric(Metric("collision", "Collision", lambda x: x.geometry.collision, "lower", column=True))
register_metric(Metric("n_wall", "Wall collisions", lambda x: x.geometry.n_wall, digits=0))
register_metric(Metric("n_obj", "Object collisions", lambda x: x.geometry.n_obj, digits=0))
register_metric(Metric("free_space", "Free Space", lambda x: x.geometry.free_space, "higher", column=True))
register_metric(Metric("free_area", "Free area", lambda x: x.geometry.free_area, unit="m²"))
register_metric(Metric("movable_manipulation", "Movable Manipulation", _manipulation, "higher", column=True))
register_metric(Metric("n_movable", "Movable parts",
                       lambda x: sum(openable(p) for p in x.geometry.layout.parts), digits=0))
# Doors and windows (``geometry.openings``), null for scenes without them.
register_metric(Metric("doors_blocked", "Blocked doors", _blocked("door"), "lower", table="openings"))
register_metric(Metric("door_blocked_room", "Rooms with a blocked door", _any_blocked("door"), "lower",
                       table="openings"))
register_metric(Metric("windows_blocked", "Blocked windows", _blocked("window"), "lower", table="openings"))
register_metric(Metric("door_swing_blocked", "Blocked door swings", _blocked("door", swing=True), "lower",
                       table="openings"))
register_metric(Metric("entrance_free_space", "Entrance free space", _entrance_free_space, "higher",
                       table="openings"))
register_metric(Metric("entrance_reach", "Entrance reach", _entrance_reach, "higher", table="openings"))


import haisor_bench.metrics.others  # noqa: E402, F401 - registers the other benchmarks' suites


def manipulation_trials(layout: Layout, level: Fidelity, scene: Scene | None = None,
                        library: AssetLibrary | None = None, physics: PhysicsConfig = PhysicsConfig(),
                        trial: TrialConfig = TrialConfig(), body: Body = ADULT) -> list[PartTrial]:
    """One trial per openable part at the given fidelity: "physics" (a SAPIEN world of
    ``scene``, whose objects must stand where ``layout`` has them), "kinematic" or "none",
    for ``body``: another body than the adult is measured kinematically
    (``geometry.measured_manipulation``)."""
    level = measured_manipulation(body, level) if level in MANIPULATION_LEVELS else level
    if level == "none":
        return []
    if level == "kinematic":
        return kinematic_trials(layout, body=body)
    if level == "physics":
        from haisor_bench.sim import physics_trials  # SAPIEN loads only when asked for

        return physics_trials(scene, library or AssetLibrary.bundled(), physics, trial)
    raise InputError(f"unknown manipulation level {level!r} (one of {', '.join(MANIPULATION_LEVELS)})")


def compute_metrics(scene: Scene, manip: Fidelity = "kinematic", free_space_sampling: FreeSpaceSampling = "random",
                    library: AssetLibrary | None = None, accuracy: bool = True,
                    rationality: Rationality | None = None, physics: PhysicsConfig = PhysicsConfig(),
                    trial: TrialConfig = TrialConfig(), suite: str | tuple[str, ...] = "haisor",
                    body: Body = ADULT) -> dict[str, Any]:
    """Every metric of one scene of a metric suite or of several.

    Args:
        manip: fidelity of movable manipulation: "kinematic" (the swept-volume proxy, the
            default of this function, which search calls thousands of times), "physics"
            (SAPIEN, the reference the commands default to) or "none" (null).
        free_space_sampling: random points in every grid cell (``FREE_SPACE_DRAWS`` draws
            from the floor's seed, averaged: ``geometry.freespace``) or the cell centres
            ("center").
        library: the asset library the scene's assets come from (default: bundled).
        accuracy: score rationality (False: null).
        rationality: the regressors B that give the accuracy (default: the shipped ones,
            loaded once per process).
        physics, trial: the physical trial's settings (``manip="physics"``).
        suite: "haisor" (this suite's metrics, below), "physcene" or "sceneeval" (those
            benchmarks' scene metrics, ``metrics.others``), or a tuple of them.
        body: whose free space and reach (``geometry.body``: the paper's adult by default);
            another body's "physics" manipulation is the kinematic trial with its footprint
            and reach (the humanoid is an adult).
    Returns:
        One value per metric of ``METRICS`` (``n_wall``, ``n_obj``, ``collision`` =
        3·n_wall + n_obj, ``free_space``, ``free_area`` in m², ``movable_manipulation``,
        the mean p over openable parts or null, ``n_movable``, ``accuracy`` = 100 × regressor
        B's score, and for scenes with doors or windows ``doors_blocked``,
        ``windows_blocked``, ``door_swing_blocked``, ``entrance_free_space`` and
        ``entrance_reach``, null otherwise), ``parts``: one entry per openable part, and
        ``openings``: one entry per door or window (blocked, occluded fraction, swing).
        The other suites give their metrics only.
    """
    suites = (suite,) if isinstance(suite, str) else tuple(suite)
    registries = [metric_suite(name) for name in suites]
    if manip not in MANIPULATION_LEVELS:
        raise InputError(f"unknown manipulation level {manip!r} (one of {', '.join(MANIPULATION_LEVELS)})")
    library = library or AssetLibrary.bundled()
    geo = SceneGeometry.from_scene(scene, library.parts, free_space_sampling, body=body)
    layout = geo.layout
    ours = "haisor" in suites
    trials = manipulation_trials(layout, manip, scene, library, physics, trial, body) if ours else []
    inputs = MetricInputs(scene, geo, trials, (rationality or Rationality("B")) if accuracy and ours else None)
    out: dict[str, Any] = {m.name: m.compute(inputs) for registry in registries for m in registry.entries()}
    if not ours:
        return out
    out["parts"] = [{"object": layout.object_ids[t.object_index], "part": layout.parts[t.part_index].link,
                     "joint": layout.parts[t.part_index].joint.type, "p": t.p, "stand_ok": t.stand_ok,
                     "reason": t.reason} for t in trials]
    out["openings"] = [{"id": s.id, "kind": s.kind, "blocked": s.blocked, "occluded": s.occluded,
                        "swing_blocked": s.swing_blocked} for s in inputs.openings]
    return out
