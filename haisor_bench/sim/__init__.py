"""Physics: scenes as SAPIEN worlds, the humanoid, and manipulation trials."""

from __future__ import annotations

from haisor_bench.assets import AssetLibrary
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


__all__ = ["Humanoid", "HumanoidConfig", "PhysicsConfig", "SimWorld", "TrialConfig", "TrialResult",
           "build_world", "physics_trials", "run_trial"]
