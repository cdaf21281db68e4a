"""The scene-optimisation task: a Gymnasium environment with the paper's rewards."""

from haisor_bench.env.config import EnvConfig, RewardConfig
from haisor_bench.env.continuous import SceneOptContinuousEnv
from haisor_bench.env.scene_opt import N_DIRECTIONS, SceneOptEnv, final_rewards

__all__ = ["N_DIRECTIONS", "EnvConfig", "RewardConfig", "SceneOptContinuousEnv", "SceneOptEnv", "final_rewards"]
