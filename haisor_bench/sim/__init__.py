"""Physics: scenes as SAPIEN worlds, the humanoid, and manipulation trials."""

from __future__ import annotations

from haisor_bench.assets import AssetLibrary
from haisor_bench.errors import InputError
from haisor_bench.geometry import Layout, PartTrial, openable
from haisor_bench.scene.model import Scene
from haisor_bench.sim.humanoid import Humanoid, HumanoidConfig
from haisor_bench.sim.trial import TrialConfig, TrialResult, run_trial
from haisor_bench.sim.world import PhysicsConfig, SimWorld, build_world


def physics_trials(scene: Scene, library: AssetLibrary, physics: PhysicsConfig = PhysicsConfig(),
                   trial: TrialConfig = TrialConfig()) -> list[PartTrial]:
    """The physical trial of every openable part of a scene, in one SAPIEN world."""
    layout = Layout(scene, library.parts)
    parts = [k for k, part in enumerate(layout.parts) if openable(part)]
    if not parts:
        return []
    world = build_world(scene, library, physics)
    humanoid = Humanoid(world.scene)
    out = []
    for k in parts:
        result = run_trial(world, humanoid, layout, k, trial)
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
    world = build_world(scene, library, physics)
    return run_trial(world, Humanoid(world.scene), layout, k, trial), k


__all__ = ["Humanoid", "HumanoidConfig", "PhysicsConfig", "SimWorld", "TrialConfig", "TrialResult",
           "build_world", "physics_trials", "run_trial", "trial_of"]
