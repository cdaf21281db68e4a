"""Physics: scenes as SAPIEN worlds, the humanoid, and manipulation trials.

SAPIEN loads when a trial first runs, not with this package: the configs are read by
every task file and command.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from haisor_bench.assets import AssetLibrary
from haisor_bench.errors import HaisorError, InputError
from haisor_bench.geometry import Layout, PartTrial, openable
from haisor_bench.scene.model import Scene
from haisor_bench.sim.config import PhysicsConfig, TrialConfig

if TYPE_CHECKING:
    from haisor_bench.sim.trial import TrialResult


def physics_trials(scene: Scene, library: AssetLibrary, physics: PhysicsConfig = PhysicsConfig(),
                   trial: TrialConfig = TrialConfig()) -> list[PartTrial]:
    """The physical trial of every openable part of a scene, in one SAPIEN world."""
    layout = Layout(scene, library.parts)
    parts = [k for k, part in enumerate(layout.parts) if openable(part)]
    if not parts:
        return []
    try:
        run = _trial_runner(scene, library, layout, physics, trial)
    except HaisorError:
        raise
    except Exception as exc:  # noqa: BLE001 - a world that cannot be built fails its parts, not the caller
        reason = f"simulation failed: the scene's world could not be built: {type(exc).__name__}: {exc}"
        return [PartTrial(int(layout.part_owner[k]), k, False, 0.0, reason) for k in parts]
    out = []
    for k in parts:
        result = run(k)
        out.append(PartTrial(int(layout.part_owner[k]), k, result.stand_ok, result.p, result.reason))
    return out


def trial_of(scene: Scene, library: AssetLibrary, object_id: str, link: str,
             physics: PhysicsConfig = PhysicsConfig(), trial: TrialConfig = TrialConfig()
             ) -> tuple[TrialResult, int]:
    """The physical trial of one part (object id, link name) alone in its room, with its
    trace; returns it and the part's row in the scene's layout."""
    layout = Layout(scene, library.parts)
    ids = layout.object_ids
    parts = {f"{ids[int(layout.part_owner[k])]}/{part.link}": k for k, part in enumerate(layout.parts)
             if openable(part)}
    k = parts.get(f"{object_id}/{link}")
    if k is None:
        known = ", ".join(parts) or "none"
        raise InputError(f"{scene.id}: no movable part {object_id}/{link} (movable parts: {known})")
    return _trial_runner(scene, library, layout, physics, trial)(k), k


def _trial_runner(scene: Scene, library: AssetLibrary, layout: Layout, physics: PhysicsConfig,
                  trial: TrialConfig):
    """``run(k)``: the trial of part row ``k``, in one SAPIEN world of the scene with the
    humanoid in it (SAPIEN loads here)."""
    from haisor_bench.sim.humanoid import Humanoid
    from haisor_bench.sim.trial import run_trial
    from haisor_bench.sim.world import build_world

    world = build_world(scene, library, physics)
    humanoid = Humanoid(world.scene)
    return lambda k: run_trial(world, humanoid, layout, k, trial)


__all__ = ["PhysicsConfig", "TrialConfig", "physics_trials", "trial_of"]
