"""``--gen sync2gen``: a Sync2Gen-style generator (Yang et al. 2021, Sync2Gen-VAE),
trained on designer rooms.

A room is a fixed-length vector of slots, ``k_c`` per category c (the most objects of c any
training room has, at most ``max_slots``): each slot holds the existence flag and the
absolute attributes of one object (x, z, w, h, d, cos yaw, sin yaw), the objects of a
category filling its slots in order of x then z. A variational autoencoder, conditioned on
the floor plan, learns the distribution of these vectors; sampling decodes a latent drawn
from the prior N(0, I) and keeps the slots whose existence probability exceeds one half.

``SlotLayout`` (vectors ↔ rooms) and ``Sync2GenVAE`` (``encode``, ``decode``) stay public:
the Sync2Gen-Opt baseline optimises layouts under this prior.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from haisor_bench.assets import AssetLibrary, Retriever
from haisor_bench.errors import InputError
from haisor_bench.generators.base import GENERATORS, scene_rng
from haisor_bench.generators.designer import DesignerConfig, sample_floor
from haisor_bench.generators.learned import (
    FloorEncoder, RoomArrays, decode_boxes, floor_image, furnish, generator_checkpoint, load_generator,
    save_generator, transformed,
)
from haisor_bench.scene.categories import CATEGORIES
from haisor_bench.scene.model import Scene
from haisor_bench.training import load_state, save_state, torch_threads

SLOT_FEATURES = 8  # exists, x, z, w, h, d, cos yaw, sin yaw


class SlotLayout:
    """Which slots a room vector has: ``counts[c]`` for category c."""

    def __init__(self, counts: list[int]):
        self.counts = [int(k) for k in counts]
        self.categories = np.repeat(np.arange(len(CATEGORIES)), self.counts)  # category of every slot
        self.start = np.concatenate([[0], np.cumsum(self.counts)[:-1]]).astype(int)

    @classmethod
    def fit(cls, rooms: list[RoomArrays], max_slots: int) -> "SlotLayout":
        counts = np.zeros(len(CATEGORIES), dtype=int)
        for room in rooms:
            counts = np.maximum(counts, np.bincount(room.categories, minlength=len(CATEGORIES)))
        return cls(np.minimum(counts, max_slots).tolist())

    @property
    def n_slots(self) -> int:
        return int(sum(self.counts))

    def vectorize(self, room: RoomArrays) -> np.ndarray:
        """(n_slots, 8): objects beyond a category's slots are left out."""
        out = np.zeros((self.n_slots, SLOT_FEATURES), dtype=np.float32)
        for c, k in enumerate(self.counts):
            rows = room.boxes[room.categories == c]
            rows = rows[np.lexsort((rows[:, 1], rows[:, 0]))][:k]
            for j, row in enumerate(rows):
                yaw = math.pi * float(row[5])
                out[self.start[c] + j] = [1.0, *row[:5], math.cos(yaw), math.sin(yaw)]
        return out

    def devectorize(self, slots: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(categories, (n, 6) boxes) of the slots that exist (existence > 0.5)."""
        present = slots[:, 0] > 0.5
        rows = slots[present]
        yaw = np.arctan2(rows[:, 7], rows[:, 6]) / math.pi
        boxes = np.column_stack([np.clip(rows[:, 1:6], -1, 1), yaw]).astype(np.float32)
        return self.categories[present], boxes


@dataclass(frozen=True)
class Sync2GenConfig:
    latent: int = 64
    hidden: int = 512
    floor_features: int = 64
    max_slots: int = 8


class Sync2GenVAE(nn.Module):
    """Conditional VAE over slot vectors: the floor plan conditions encoder and decoder."""

    def __init__(self, layout: SlotLayout, cfg: Sync2GenConfig = Sync2GenConfig()):
        super().__init__()
        self.layout = layout
        self.cfg = cfg
        n = layout.n_slots * SLOT_FEATURES
        self.floor = FloorEncoder(cfg.floor_features)
        self.encoder = nn.Sequential(nn.Linear(n + cfg.floor_features, cfg.hidden), nn.ReLU(inplace=True),
                                     nn.Linear(cfg.hidden, cfg.hidden // 2), nn.ReLU(inplace=True),
                                     nn.Linear(cfg.hidden // 2, 2 * cfg.latent))
        self.decoder = nn.Sequential(nn.Linear(cfg.latent + cfg.floor_features, cfg.hidden // 2), nn.ReLU(inplace=True),
                                     nn.Linear(cfg.hidden // 2, cfg.hidden), nn.ReLU(inplace=True),
                                     nn.Linear(cfg.hidden, n))

    def encode(self, slots: torch.Tensor, floor: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(mean, log variance) of the posterior of (B, n_slots, 8) vectors."""
        h = self.encoder(torch.cat([slots.flatten(1), self.floor(floor)], dim=-1))
        return h.chunk(2, dim=-1)

    def decode(self, z: torch.Tensor, floor: torch.Tensor) -> torch.Tensor:
        """(B, n_slots, 8): existence logits, then attributes."""
        return self.decoder(torch.cat([z, self.floor(floor)], dim=-1)).view(len(z), self.layout.n_slots, SLOT_FEATURES)

    def loss(self, slots: torch.Tensor, floor: torch.Tensor,
             generator: torch.Generator | None = None) -> dict[str, torch.Tensor]:
        """Per-room means of the existence cross-entropy, the squared attribute error of
        the slots that exist, and the KL divergence of the posterior from N(0, I)."""
        mean, log_var = self.encode(slots, floor)
        z = mean + torch.randn(mean.shape, generator=generator) * torch.exp(0.5 * log_var)
        out = self.decode(z, floor)
        exists = slots[..., 0]
        existence = F.binary_cross_entropy_with_logits(out[..., 0], exists, reduction="sum") / len(slots)
        attributes = ((out[..., 1:] - slots[..., 1:]) ** 2).sum(-1).mul(exists).sum() / len(slots)
        kl = (-0.5 * (1 + log_var - mean ** 2 - log_var.exp())).sum() / len(slots)
        return {"existence": existence, "attributes": attributes, "kl": kl}


class Sync2GenGenerator:
    """``--gen sync2gen``: rooms decoded from the prior, on floors of the designer's
    distribution, furnished by retrieval."""

    name = "sync2gen"

    def __init__(self, library: AssetLibrary | None = None, checkpoints: Path | None = None, top_k: int = 10):
        self.library = library or AssetLibrary()
        self.retriever = Retriever(self.library, top_k=top_k)
        self.checkpoints = checkpoints
        self._networks: dict[str, Sync2GenVAE] = {}

    def network(self, room_type: str) -> Sync2GenVAE:
        if room_type not in self._networks:
            path = Path(self.checkpoints) if self.checkpoints and Path(self.checkpoints).suffix == ".pt" \
                else generator_checkpoint("sync2gen", room_type, self.checkpoints)
            data = load_generator(path, "sync2gen")
            if data["room_type"] != room_type:
                raise InputError(f"{path} generates {data['room_type']}s, not {room_type}s")
            net = Sync2GenVAE(SlotLayout(data["slot_counts"]), Sync2GenConfig(**data["config"]))
            net.load_state_dict(data["state_dict"])
            self._networks[room_type] = net.eval()
        return self._networks[room_type]

    def scene(self, room_type: str, seed: int, index: int) -> Scene:
        rng = scene_rng(self.name, room_type, seed, index)
        floor = sample_floor(room_type, rng, DesignerConfig())
        net = self.network(room_type)
        categories, boxes = sample_layout(net, room_type, floor, rng)
        objects = decode_boxes(room_type, floor, categories, boxes)
        return furnish(f"sync2gen-{room_type}-{seed}-{index:05d}", room_type, floor, objects, self.retriever, rng)


@torch.inference_mode()
def sample_layout(net: Sync2GenVAE, room_type: str, floor: np.ndarray, rng: np.random.Generator):
    """(categories, boxes) decoded from a latent drawn from the prior with ``rng``."""
    z = torch.from_numpy(rng.standard_normal((1, net.cfg.latent)).astype(np.float32))
    out = net.decode(z, torch.from_numpy(floor_image(floor, room_type))[None])[0].numpy().copy()
    out[:, 0] = 1.0 / (1.0 + np.exp(-out[:, 0]))
    return net.layout.devectorize(out)


@GENERATORS.register("sync2gen", "Sync2Gen-style VAE over fixed object slots trained on designer rooms "
                                 "(sync2gen:CHECKPOINT for another)")
def _sync2gen(argument: str | None, library: AssetLibrary) -> Sync2GenGenerator:
    return Sync2GenGenerator(library, Path(argument) if argument else None)


# -- training -------------------------------------------------------------------------
@dataclass(frozen=True)
class Sync2GenTrainConfig:
    epochs: int = 300
    batch_size: int = 128
    learning_rate: float = 1e-3
    weight_decay: float = 1e-4
    existence_weight: float = 10.0
    """the existence term outweighs the rest, so the latent encodes which objects a room has
    (at 1 the decoder falls back to the average room and rare categories never pass 0.5)."""
    attribute_weight: float = 10.0
    kl_weight: float = 1.0
    """the KL term's weight after warm-up (1: the evidence bound)."""
    kl_warmup: float = 0.3
    """share of the epochs over which the KL weight grows from 0 to ``kl_weight``."""
    val_every: int = 10
    seed: int = 0
    threads: int = 2


def _batch(layout: SlotLayout, rooms: list[RoomArrays], rng: np.random.Generator | None):
    if rng is not None:
        rooms = [transformed(r, int(rng.integers(4)), bool(rng.integers(2))) for r in rooms]
    slots = np.stack([layout.vectorize(r) for r in rooms])
    floors = np.stack([floor_image(r.floor, r.room_type) for r in rooms])
    return torch.from_numpy(slots), torch.from_numpy(floors)


def train_sync2gen(train: list[RoomArrays], val: list[RoomArrays], cfg: Sync2GenTrainConfig = Sync2GenTrainConfig(),
                   net_cfg: Sync2GenConfig = Sync2GenConfig(), state_path: Path | None = None, progress=None,
                   log=print) -> tuple[Sync2GenVAE, list[dict]]:
    with torch_threads(cfg.threads):
        return _train(train, val, cfg, net_cfg, state_path, progress, log)


def _train(train, val, cfg, net_cfg, state_path, progress, log):
    torch.manual_seed(cfg.seed)
    rng = np.random.default_rng(cfg.seed)
    noise = torch.Generator().manual_seed(cfg.seed)

    def objective(loss: dict[str, torch.Tensor], beta: float) -> torch.Tensor:
        return cfg.existence_weight * loss["existence"] + cfg.attribute_weight * loss["attributes"] + beta * loss["kl"]

    layout = SlotLayout.fit(train, net_cfg.max_slots)
    net = Sync2GenVAE(layout, net_cfg)
    optimizer = torch.optim.AdamW(net.parameters(), lr=cfg.learning_rate, weight_decay=cfg.weight_decay)
    steps_per_epoch = max(1, len(train) // cfg.batch_size)
    total = cfg.epochs * steps_per_epoch
    scheduler = torch.optim.lr_scheduler.LambdaLR(optimizer, lambda s: 0.5 * (1 + math.cos(math.pi * min(1.0, s / total))))
    val_batch = _batch(layout, val, None)
    history, best, start, elapsed = [], {"loss": math.inf, "epoch": 0, "state": None}, 0, 0.0
    settings = {"model": asdict(net_cfg), "training": asdict(cfg)}
    saved = load_state(state_path, net, optimizer, scheduler, rng, settings)
    if saved is not None:
        history, best, start, elapsed = saved["history"], saved["best"], saved["epoch"], saved["seconds"]
        noise.set_state(saved["noise"])
        log(f"resuming after epoch {start} from {state_path}")
    t0 = time.perf_counter() - elapsed
    epochs = range(start, cfg.epochs)
    if progress is not None:
        epochs = progress(epochs, "sync2gen epochs")
    sums = []
    for epoch in epochs:
        warm = min(1.0, (epoch + 1) / max(1.0, cfg.kl_warmup * cfg.epochs))
        beta = cfg.kl_weight * warm
        net.train()
        order = rng.permutation(len(train))
        for step in range(steps_per_epoch):
            slots, floors = _batch(layout, [train[i] for i in order[step * cfg.batch_size:(step + 1) * cfg.batch_size]],
                                   rng)
            loss = net.loss(slots, floors, noise)
            optimizer.zero_grad(set_to_none=True)
            objective(loss, beta).backward()
            nn.utils.clip_grad_norm_(net.parameters(), 5.0)
            optimizer.step()
            scheduler.step()
            sums.append([loss[k].item() for k in ("existence", "attributes", "kl")])
        if (epoch + 1) % cfg.val_every and epoch + 1 != cfg.epochs:
            continue
        net.eval()
        with torch.inference_mode():
            v = net.loss(*val_batch, torch.Generator().manual_seed(cfg.seed + 1))
        train_mean = np.mean(sums, axis=0)
        sums = []
        row = {"epoch": epoch + 1, "beta": beta, "train_existence": float(train_mean[0]),
               "train_attributes": float(train_mean[1]), "train_kl": float(train_mean[2]),
               "val_existence": v["existence"].item(), "val_attributes": v["attributes"].item(),
               "val_kl": v["kl"].item(), "seconds": round(time.perf_counter() - t0, 1)}
        # The objective at full KL weight decides which weights are kept (after warm-up).
        row["val_loss"] = objective(v, cfg.kl_weight).item()
        history.append(row)
        if best["state"] is None or (warm >= 1.0 and row["val_loss"] < best["loss"]):
            best = {"loss": row["val_loss"] if warm >= 1.0 else math.inf, "epoch": epoch + 1,
                    "state": {k: t.clone() for k, t in net.state_dict().items()}}
        if state_path is not None:
            save_state(state_path, net, optimizer, scheduler, rng, settings,
                       {"history": history, "best": best, "epoch": epoch + 1, "seconds": time.perf_counter() - t0,
                        "noise": noise.get_state()})
        log(f"epoch {epoch + 1}: train existence {train_mean[0]:.2f} attributes {train_mean[1]:.3f} "
            f"KL {train_mean[2]:.1f} (β {beta:.2f}); validation {row['val_existence']:.2f} / "
            f"{row['val_attributes']:.3f} / {row['val_kl']:.1f}")
    net.load_state_dict(best["state"])
    return net.eval(), history


def save_sync2gen(net: Sync2GenVAE, room_type: str, path: Path) -> None:
    save_generator(path, "sync2gen", room_type, asdict(net.cfg), net, {"slot_counts": net.layout.counts})

