"""Training: the one loop every model is trained by (``loop``), its state files
(``state``), schedules, the recipes' registry and context (``recipe``) and the held-out
seeds (``heldout``). Each model's recipe sits beside the model."""

from haisor_bench.training.heldout import HELD_OUT_SEED, TRAIN_SEED, refuse_held_out
from haisor_bench.training.loop import FitResult, Learner, TrainFiles, fit, fit_configs, plot_curves, write_history
from haisor_bench.training.recipe import (
    ENTRY_POINT_GROUP, TRAINERS, TrainContext, Trainer, available_trainers, load_trainer, register_trainer,
)
from haisor_bench.training.schedules import cosine_with_ramp, warmup_then_cosine
from haisor_bench.training.state import load_state, save_state

__all__ = ["ENTRY_POINT_GROUP", "HELD_OUT_SEED", "TRAINERS", "TRAIN_SEED", "FitResult", "Learner", "TrainContext",
           "TrainFiles", "Trainer", "available_trainers", "cosine_with_ramp", "fit", "fit_configs", "load_state", "load_trainer", "plot_curves", "refuse_held_out", "register_trainer",
           "save_state", "warmup_then_cosine", "write_history"]
