"""The one training loop: every model the benchmark ships is trained by ``fit``.

A model's training is a ``Learner``: it builds its network and fills in a few hooks
(``start_epoch``, ``training_step``, ``validate``), and its class attributes say how long to
train and how. ``fit`` does the rest, the same way for every model:

1. seeding: ``torch.manual_seed(seed)`` and one NumPy stream before the network is built;
2. AdamW with the learner's learning rate and weight decay, and its per-step schedule;
3. resuming from the state file when there is one (refused if the settings differ);
4. epochs of ``steps_per_epoch`` steps (zero grad, backward, optional gradient clipping,
   optimiser and schedule step), a progress bar over all steps;
5. validation every ``val_every`` epochs and at the last one, in eval mode without
   gradients; the best validated weights (lowest ``monitor``) are kept;
6. early stopping after ``patience`` epochs without a better validation;
7. after every validation: the state file, the history CSV and the loss-curve PNG;
8. optionally, every few validations, a measurement of the validated network (a generator's
   rooms, say) beside its losses in the history: it reads the network and changes nothing,
   and its time is not counted as training time.

An interrupted run started again with the same settings resumes after its last
validation and ends with the same weights as an uninterrupted one.
"""

from __future__ import annotations

import csv
import dataclasses
import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn
from tqdm import tqdm

from haisor_bench.training.state import load_state, save_state
from haisor_bench.threads import torch_threads


class Learner:
    """What a model's training fills in. Subclasses set ``model`` in ``__init__`` (called
    after seeding) and override the hooks; the class attributes are the defaults."""

    model: nn.Module
    epochs: int = 1
    steps_per_epoch: int = 1
    learning_rate: float = 1e-3
    weight_decay: float = 0.0
    val_every: int = 1
    """Epochs between validations (the last epoch always validates)."""
    patience: int | None = None
    """Epochs without a better validation before stopping; None trains every epoch."""
    clip_grad_norm: float | None = None
    monitor: str = "val_loss"
    """The history column that picks the weights that are kept: its lowest value, or its
    highest with ``maximize``."""
    maximize: bool = False
    title: str = ""
    """The loss-curve plot's title."""

    def lr_factor(self, step: int) -> float:
        """The learning rate's factor at optimiser step ``step`` (LambdaLR)."""
        return 1.0

    def start_epoch(self, epoch: int, rng: np.random.Generator) -> None:
        """Before the epoch's first step (e.g. shuffle the data with ``rng``)."""

    def training_step(self, epoch: int, step: int, rng: np.random.Generator) -> tuple[torch.Tensor, dict[str, float]]:
        """The loss to minimise and the numbers to log (averaged into ``train_*`` columns)."""
        raise NotImplementedError

    def validate(self, epoch: int) -> dict[str, float]:
        """History columns of a validation (``val_*``; must include ``monitor``)."""
        raise NotImplementedError

    def selectable(self, epoch: int) -> bool:
        """Whether this epoch's weights may be kept as the best (e.g. not during a warm-up)."""
        return True

    def extra_state(self) -> dict[str, Any]:
        """State of the learner's own (a private random stream) saved with the run."""
        return {}

    def load_extra_state(self, state: dict[str, Any]) -> None:
        pass

    def end(self) -> None:
        """After the training, finished or interrupted: release what the hooks hold (workers)."""


@dataclass
class TrainFiles:
    """Where a training writes, beside its checkpoint ``stem.pt``: the state file, the
    history CSV and the loss-curve PNG."""

    checkpoint: Path

    @property
    def state(self) -> Path:
        return self.checkpoint.with_suffix(".train-state")

    @property
    def history(self) -> Path:
        return self.checkpoint.with_suffix(".csv")

    @property
    def curves(self) -> Path:
        return self.checkpoint.with_suffix(".png")


@dataclass
class FitResult:
    learner: Learner
    history: list[dict]
    best_epoch: int
    seconds: float

    @property
    def model(self) -> nn.Module:
        return self.learner.model

    @property
    def best(self) -> dict:
        """The history row of the kept weights."""
        return next(row for row in self.history if row["epoch"] == self.best_epoch)


@dataclass
class _Best:
    value: float = math.inf
    epoch: int = 0
    state: dict | None = field(default=None, repr=False)


def fit(make_learner: Callable[[], Learner], *, seed: int, settings: dict, threads: int = 2,
        files: TrainFiles | None = None, state_path: Path | None = None, progress: bool = True,
        log: Callable[[str], None] = print, measure: Callable[[nn.Module], dict[str, float]] | None = None,
        measure_every: int = 1) -> FitResult:
    """Train the learner ``make_learner()`` builds (after seeding) and return it with the
    best validated weights loaded.

    Args:
        seed: seeds torch and the NumPy stream the hooks get.
        settings: everything the result depends on; a state file of other settings is
            refused.
        threads: torch threads (results depend on the count).
        files: write the state file, history CSV and loss-curve PNG beside this checkpoint.
        state_path: the state file alone (for callers that keep no curves).
        progress: a progress bar on stderr.
        log: receives one line per validation, and "resuming after epoch N …".
        measure: numbers of the network in eval mode, added to the history row of every
            ``measure_every``-th validation and of the last; deterministic, so that a resumed
            run's history equals an uninterrupted one's.
    """
    state_path = files.state if files is not None else state_path
    with torch_threads(threads):
        torch.manual_seed(seed)
        rng = np.random.default_rng(seed)
        learner = make_learner()
        model = learner.model
        optimizer = torch.optim.AdamW(model.parameters(), lr=learner.learning_rate, weight_decay=learner.weight_decay)
        scheduler = torch.optim.lr_scheduler.LambdaLR(optimizer, learner.lr_factor)
        history: list[dict] = []
        best, start, elapsed = _Best(), 0, 0.0
        saved = load_state(state_path, model, optimizer, scheduler, rng, settings)
        if saved is not None:
            done, extra = saved
            history, start, elapsed = done["history"], done["epoch"], done["seconds"]
            best = _Best(**done["best"])
            learner.load_extra_state(extra)
            log(f"resuming after epoch {start} from {state_path}")
        t0 = time.perf_counter() - elapsed
        bar = tqdm(total=(learner.epochs - start) * learner.steps_per_epoch, unit="step", file=sys.stderr,
                   desc=learner.title or "training", disable=not progress, dynamic_ncols=True)
        try:
            logs: list[dict[str, float]] = []  # the training numbers since the last validation
            for epoch in range(start, learner.epochs):
                if learner.patience is not None and best.state is not None and epoch - best.epoch > learner.patience:
                    break
                model.train()
                learner.start_epoch(epoch, rng)
                for step in range(learner.steps_per_epoch):
                    loss, numbers = learner.training_step(epoch, step, rng)
                    optimizer.zero_grad(set_to_none=True)
                    loss.backward()
                    if learner.clip_grad_norm is not None:
                        nn.utils.clip_grad_norm_(model.parameters(), learner.clip_grad_norm)
                    optimizer.step()
                    scheduler.step()
                    logs.append(numbers)
                    bar.update(1)
                if (epoch + 1) % learner.val_every and epoch + 1 != learner.epochs:
                    continue
                model.eval()
                with torch.inference_mode():
                    validation = learner.validate(epoch)
                seconds = round(time.perf_counter() - t0, 1)
                if measure is not None and (len(history) % measure_every == measure_every - 1
                                            or epoch + 1 == learner.epochs):
                    started = time.perf_counter()
                    with torch.inference_mode():
                        validation.update(measure(model))
                    t0 += time.perf_counter() - started  # training time leaves the measurement out
                row = {"epoch": epoch + 1, **{f"train_{k}": float(np.mean([n[k] for n in logs])) for k in logs[0]},
                       **validation, "seconds": seconds}
                logs = []
                history.append(row)
                score = -row[learner.monitor] if learner.maximize else row[learner.monitor]
                if best.state is None or (learner.selectable(epoch) and score < best.value):
                    best = _Best(score if learner.selectable(epoch) else math.inf, epoch + 1,
                                 {k: v.clone() for k, v in model.state_dict().items()})
                if state_path is not None:
                    save_state(state_path, model, optimizer, scheduler, rng, settings,
                               {"history": history, "best": vars(best), "epoch": epoch + 1,
                                "seconds": time.perf_counter() - t0}, learner.extra_state())
                if files is not None:
                    write_history(history, files.history)
                    plot_curves(history, best.epoch, learner.title, files.curves)
                bar.set_postfix_str(f"epoch {epoch + 1}, best {best.epoch}")
                log(f"epoch {epoch + 1}: " + ", ".join(f"{k.replace('_', ' ')} {_fmt(v)}" for k, v in row.items()
                                                       if k not in ("epoch", "seconds")))
        finally:
            bar.close()  # ends the bar's line before any error message
            learner.end()
        model.load_state_dict(best.state)
        model.eval()
        return FitResult(learner, history, best.epoch, time.perf_counter() - t0)


def fit_configs(make_learner: Callable[[], Learner], model_config, train_config, **kwargs) -> FitResult:
    """``fit`` for a learner made from a model config and a training config (dataclasses
    with ``seed`` and ``threads`` in the latter): both are the run's settings."""
    settings = {"model": dataclasses.asdict(model_config), "training": dataclasses.asdict(train_config)}
    return fit(make_learner, seed=train_config.seed, threads=train_config.threads, settings=settings, **kwargs)


def write_history(history: list[dict], path: Path) -> Path:
    """The history as CSV (one row per validation), written atomically."""
    path.parent.mkdir(parents=True, exist_ok=True)
    columns = list(dict.fromkeys(k for row in history for k in row))
    tmp = path.with_suffix(".csv.tmp")
    with open(tmp, "w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, columns)
        writer.writeheader()
        writer.writerows(history)
    tmp.replace(path)
    return path


def plot_curves(history: list[dict], best_epoch: int, title: str, path: Path) -> Path:
    """Training and validation losses by epoch in the first panel, then one panel for each
    other number of the history (each on its own scale), the kept epoch marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = [k for k in dict.fromkeys(k for row in history for k in row) if k not in ("epoch", "seconds")]
    losses = [k for k in keys if k.startswith("train_") or k == "val_loss" or f"train_{k[4:]}" in keys]
    panels = [losses] + [[k] for k in keys if k not in losses]
    cols = min(4, len(panels))
    rows = -(-len(panels) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols if cols > 1 else 5, 2.7 * rows), squeeze=False)
    for ax, group in zip(axes.flat, panels):
        for key in group:  # a measurement's numbers are in some rows only
            points = [(row["epoch"], row[key]) for row in history if key in row]
            ax.plot(*zip(*points), label=key.replace("_", " "), ls="--" if key.startswith("val_") and key in losses
                    else "-", marker="." if len(points) < 30 else "")
        ax.axvline(best_epoch, color="#7f7f7f", ls=":", lw=1)
        ax.set_xlabel("epoch")
        if group is losses:
            ax.set_ylabel("loss")
            ax.legend(frameon=False, fontsize=7)
        else:
            ax.set_title(group[0].replace("_", " "), fontsize=9)
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    fig.suptitle(f"{title}: kept epoch {best_epoch}" if title else f"kept epoch {best_epoch}", fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _fmt(value: Any) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)
