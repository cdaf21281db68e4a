"""Training the rationality regressors (paper §7.3).

Every sample is a source room perturbed on the fly: d_rand ~ U(0, 1), every object moved
d_rand · d_max in its own direction, target 1 − d_rand; a share of the samples are the
unperturbed rooms (target 1), the paper's positive examples. Rasters are turned and
mirrored at random (a room's realism does not depend on which way is up in the image).
The loss is the binary cross-entropy against the soft target; the epoch with the lowest
validation error is kept, and training stops when it has not improved for ``patience``
epochs. A state file saved after every epoch lets an interrupted run resume where it was.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import torch
from scipy.stats import spearmanr
from torch.nn import functional as F

from haisor_bench.geometry.layout import Layout
from haisor_bench.metrics.rationality import RegressorConfig
from haisor_bench.metrics.resnet import ResNet18
from haisor_bench.raster.channels import N_CHANNELS, rasterize_polygons
from haisor_bench.scene.perturb import perturbation_shifts
from haisor_bench.training import load_state, save_state, torch_threads


@dataclass(frozen=True)
class TrainConfig:
    epochs: int = 40
    """at most; early stopping usually ends sooner."""
    copies: int = 8
    """perturbed samples of every training room per epoch."""
    original_fraction: float = 0.1
    """share of samples that are the unperturbed room (target 1)."""
    batch_size: int = 64
    learning_rate: float = 2e-3
    weight_decay: float = 1e-4
    warmup_epochs: int = 1
    patience: int = 5
    """epochs without a better validation error before stopping."""
    val_copies: int = 4
    seed: int = 0
    bf16: bool = True
    """bfloat16 autocast for the forward pass (fast on CPUs with AVX-512 BF16 or AMX)."""
    threads: int = 2


@dataclass
class Sample:
    rasters: np.ndarray  # (B, 22, R, R) uint8
    targets: np.ndarray  # (B,) 1 − d_rand
    original: np.ndarray  # (B,) bool: unperturbed


class PerturbedRooms:
    """Perturbed copies of source rooms, rasterized on demand."""

    def __init__(self, layouts: list[Layout], room_type: str, resolution: int):
        if not layouts:
            raise ValueError("no rooms to perturb")
        self.layouts = layouts
        self.room_type = room_type
        self.resolution = resolution
        self._categories = [layout.obj_category[layout.part_owner] for layout in layouts]

    def raster(self, index: int, rng: np.random.Generator, d_rand: float | None) -> tuple[np.ndarray, float]:
        layout = self.layouts[index]
        shifts, d_rand = perturbation_shifts(len(layout.obj_pos), self.room_type, rng, d_rand)
        polys = layout.part_poly + shifts[layout.part_owner][:, None, :]
        raster = rasterize_polygons(layout.floor, polys, self._categories[index], self.room_type, self.resolution)
        return raster, d_rand

    def sample(self, indices: np.ndarray, rng: np.random.Generator, original_fraction: float,
               augment: bool) -> Sample:
        n = len(indices)
        rasters = np.empty((n, N_CHANNELS, self.resolution, self.resolution), dtype=np.uint8)
        targets = np.empty(n, dtype=np.float32)
        original = rng.random(n) < original_fraction
        for b, index in enumerate(indices):
            raster, d_rand = self.raster(int(index), rng, 0.0 if original[b] else None)
            if augment:
                raster = _dihedral(raster, int(rng.integers(8)))
            rasters[b] = raster
            targets[b] = 1.0 - d_rand
        return Sample(rasters, targets, original)

    def fixed(self, copies: int, seed: int) -> Sample:
        """A deterministic evaluation set: ``copies`` perturbations of every room (d_rand ~
        U(0, 1)) and the room itself."""
        rng = np.random.default_rng(seed)
        perturbed = self.sample(np.repeat(np.arange(len(self.layouts)), copies), rng, 0.0, augment=False)
        originals = self.sample(np.arange(len(self.layouts)), rng, 1.0, augment=False)
        return Sample(np.concatenate([perturbed.rasters, originals.rasters]),
                      np.concatenate([perturbed.targets, originals.targets]),
                      np.concatenate([perturbed.original, originals.original]))


def evaluate(scores: np.ndarray, sample: Sample) -> dict[str, float]:
    """Spearman and mean absolute error against 1 − d_rand on the perturbed rooms, and the
    mean score of the unperturbed ones."""
    moved = ~sample.original
    ranked = np.ptp(scores[moved]) > 0  # a model that scores every room alike ranks nothing
    return {"spearman": float(spearmanr(scores[moved], sample.targets[moved]).statistic) if ranked else float("nan"),
            "mae": float(np.mean(np.abs(scores[moved] - sample.targets[moved]))),
            "unperturbed_mean": float(np.mean(scores[sample.original])) if sample.original.any() else float("nan"),
            "n": int(len(scores))}


@dataclass
class TrainResult:
    model: ResNet18
    history: list[dict]
    best_epoch: int
    seconds: float


def train_regressor(train: PerturbedRooms, val: PerturbedRooms, config: RegressorConfig,
                    cfg: TrainConfig = TrainConfig(), state_path: Path | None = None,
                    progress=None, log=print) -> TrainResult:
    """Train one regressor; resumes from ``state_path`` when it exists and saves it after
    every epoch. ``progress(iterable, desc)`` wraps each epoch's batches (a progress bar)."""
    with torch_threads(cfg.threads):
        return _train(train, val, config, cfg, state_path, progress, log)


def _train(train, val, config, cfg, state_path, progress, log) -> TrainResult:
    torch.manual_seed(cfg.seed)
    rng = np.random.default_rng(cfg.seed)
    model = ResNet18(N_CHANNELS, config.width).to(memory_format=torch.channels_last)
    optimizer = torch.optim.AdamW(model.parameters(), lr=cfg.learning_rate, weight_decay=cfg.weight_decay)
    steps_per_epoch = max(1, len(train.layouts) * cfg.copies // cfg.batch_size)
    schedule = _warmup_cosine(cfg.warmup_epochs * steps_per_epoch, cfg.epochs * steps_per_epoch)
    scheduler = torch.optim.lr_scheduler.LambdaLR(optimizer, schedule)
    val_set = val.fixed(cfg.val_copies, cfg.seed + 1)
    settings = {"model": asdict(config), "training": asdict(cfg)}
    saved = load_state(state_path, model, optimizer, scheduler, rng, settings)
    history: list[dict] = []
    best = {"mae": math.inf, "epoch": -1, "state": None}
    start_epoch, elapsed = 0, 0.0
    if saved is not None:
        history, best, start_epoch, elapsed = saved["history"], saved["best"], saved["epoch"], saved["seconds"]
        log(f"resuming after epoch {start_epoch} from {state_path}")
    t0 = time.perf_counter() - elapsed
    for epoch in range(start_epoch, cfg.epochs):
        if epoch - best["epoch"] > cfg.patience and best["epoch"] >= 0:
            break
        model.train()
        order = rng.permutation(np.repeat(np.arange(len(train.layouts)), cfg.copies))
        batches = range(steps_per_epoch)
        if progress is not None:
            batches = progress(batches, f"epoch {epoch + 1}/{cfg.epochs}")
        losses = []
        for step in batches:
            batch = train.sample(order[step * cfg.batch_size:(step + 1) * cfg.batch_size], rng,
                                 cfg.original_fraction, augment=True)
            x = _tensor(batch.rasters)
            with torch.autocast("cpu", dtype=torch.bfloat16, enabled=cfg.bf16):
                logits = model(x)
            loss = F.binary_cross_entropy_with_logits(logits.float(), torch.from_numpy(batch.targets))
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            optimizer.step()
            scheduler.step()
            losses.append(loss.item())
        scores = _scores(model, val_set.rasters, cfg.bf16)
        row = {"epoch": epoch + 1, "train_loss": float(np.mean(losses)),
               "val_loss": float(F.binary_cross_entropy(torch.from_numpy(scores).clamp(1e-6, 1 - 1e-6),
                                                        torch.from_numpy(val_set.targets))),
               **{f"val_{k}": v for k, v in evaluate(scores, val_set).items() if k != "n"},
               "seconds": round(time.perf_counter() - t0, 1)}
        history.append(row)
        if row["val_mae"] < best["mae"]:
            best = {"mae": row["val_mae"], "epoch": epoch + 1,
                    "state": {k: v.clone() for k, v in model.state_dict().items()}}
        if state_path is not None:
            save_state(state_path, model, optimizer, scheduler, rng, settings,
                       {"history": history, "best": best, "epoch": epoch + 1, "seconds": time.perf_counter() - t0})
        log(f"epoch {row['epoch']}: train loss {row['train_loss']:.4f}, val loss {row['val_loss']:.4f}, "
            f"val MAE {row['val_mae']:.3f}, val Spearman {row['val_spearman']:.3f}, "
            f"unperturbed {row['val_unperturbed_mean']:.2f}")
    model.load_state_dict(best["state"])
    model.eval()
    return TrainResult(model, history, best["epoch"], time.perf_counter() - t0)


def plot_history(history: list[dict], best_epoch: int, title: str, out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    epochs = [row["epoch"] for row in history]
    fig, (loss_ax, err_ax) = plt.subplots(1, 2, figsize=(9, 3.4))
    loss_ax.plot(epochs, [row["train_loss"] for row in history], label="train")
    loss_ax.plot(epochs, [row["val_loss"] for row in history], label="validation")
    loss_ax.set_xlabel("epoch")
    loss_ax.set_ylabel("binary cross-entropy")
    loss_ax.legend(frameon=False)
    err_ax.plot(epochs, [row["val_mae"] for row in history], color="#d62728", label="validation MAE")
    err_ax.set_xlabel("epoch")
    err_ax.set_ylabel("MAE")
    twin = err_ax.twinx()
    twin.plot(epochs, [row["val_spearman"] for row in history], color="#2e9d4a", label="validation Spearman")
    twin.set_ylabel("Spearman")
    for ax in (loss_ax, err_ax):
        ax.axvline(best_epoch, color="#7f7f7f", ls=":", lw=1)
    fig.legend(*[sum(x, []) for x in zip(err_ax.get_legend_handles_labels(), twin.get_legend_handles_labels())],
               loc="upper right", frameon=False, fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def _tensor(rasters: np.ndarray) -> torch.Tensor:
    return torch.from_numpy(rasters).float().div_(255.0).contiguous(memory_format=torch.channels_last)


@torch.inference_mode()
def _scores(model: ResNet18, rasters: np.ndarray, bf16: bool) -> np.ndarray:
    model.eval()
    out = []
    for start in range(0, len(rasters), 256):
        with torch.autocast("cpu", dtype=torch.bfloat16, enabled=bf16):
            logits = model(_tensor(rasters[start:start + 256]))
        out.append(torch.sigmoid(logits.float()).numpy())
    model.train()
    return np.concatenate(out)


def _warmup_cosine(warmup: int, total: int):
    def factor(step: int) -> float:
        if step < warmup:
            return (step + 1) / warmup
        return 0.5 * (1 + math.cos(math.pi * min(1.0, (step - warmup) / max(1, total - warmup))))
    return factor


def _dihedral(raster: np.ndarray, k: int) -> np.ndarray:
    """One of the square's eight symmetries (the window is centred on the room)."""
    out = np.rot90(raster, k % 4, axes=(1, 2))
    return out[:, :, ::-1] if k >= 4 else out

