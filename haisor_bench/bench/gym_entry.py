"""``gym.make("haisor_bench/SceneOpt-v0", ...)``: the task environment over a scene source."""

from __future__ import annotations

from haisor_bench.assets import AssetLibrary
from haisor_bench.env import EnvConfig, RewardConfig, SceneOptEnv
from haisor_bench.generators import make_source
from haisor_bench.scene.model import Scene


def make_scene_opt(room: str = "bedroom", gen: str = "designer", manip: str = "kinematic",
                   scene: Scene | None = None, assets: str | None = None, seed: int = 0,
                   max_steps: int = 80, scene_pool: int = 1000,
                   reward: RewardConfig | None = None) -> SceneOptEnv:
    """An environment whose resets draw scenes ``0 … scene_pool − 1`` of source ``gen``
    (seeded with ``seed``) for room type ``room``, or always start from ``scene``."""
    library = AssetLibrary(assets)
    source = None if scene is not None else make_source(gen, library)
    return SceneOptEnv(scene=scene, source=source, room=room, library=library,
                       config=EnvConfig(max_steps=max_steps, manipulation=manip),
                       reward=reward or RewardConfig(), source_seed=seed, scene_pool=scene_pool)
