"""``--gen atiss``: an ATISS-style generator (Paschalidou et al. 2021), trained on designer
rooms.

An autoregressive transformer over the *unordered set* of the objects placed so far,
conditioned on the floor plan (a small CNN over the floor image gives the first token). A
learned query token reads the set; from its output the next object's category is
predicted (or the end token), then, each conditioned on what came before, its x and z,
its width, height and depth, and its orientation, every continuous attribute a mixture of
discretised logistics. Training shows the network a random subset of a room's objects, in random
order, and asks for one of the others (or the end when none is left), as ATISS does.

Sampling starts from the empty room and adds objects until the end token; the boxes are
then furnished by retrieval (top-10 by Chamfer distance, one picked at random: paper §7.1).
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
    ATTRIBUTES, FLOOR_RES, FloorEncoder, FourierFeatures, MixtureOfLogistics, RoomArrays, decode_boxes, floor_image, furnish,
    generator_checkpoint, load_generator, save_generator, transformed,
)
from haisor_bench.scene.categories import CATEGORIES
from haisor_bench.scene.model import Scene
from haisor_bench.training import load_state, save_state, torch_threads

N_CATEGORIES = len(CATEGORIES)
END = N_CATEGORIES  # the category index that ends a room


@dataclass(frozen=True)
class AtissConfig:
    d_model: int = 128
    layers: int = 4
    heads: int = 8
    feedforward: int = 256
    dropout: float = 0.1
    mixtures: int = 10
    embedding: int = 64
    """width of the category embedding; every attribute gets 2 × 32 Fourier features."""
    max_objects: int = 24


class AtissNetwork(nn.Module):
    def __init__(self, cfg: AtissConfig = AtissConfig()):
        super().__init__()
        self.cfg = cfg
        d = cfg.d_model
        self.floor = FloorEncoder(d)
        self.category = nn.Embedding(N_CATEGORIES, cfg.embedding)
        self.fourier = FourierFeatures()
        f = self.fourier.dim
        self.object = nn.Linear(cfg.embedding + ATTRIBUTES * f, d)
        self.query = nn.Parameter(torch.randn(d) * 0.02)
        layer = nn.TransformerEncoderLayer(d, cfg.heads, cfg.feedforward, cfg.dropout, batch_first=True,
                                           norm_first=True)
        self.encoder = nn.TransformerEncoder(layer, cfg.layers, enable_nested_tensor=False)
        self.norm = nn.LayerNorm(d)
        self.mol = MixtureOfLogistics(cfg.mixtures)
        m = self.mol.n_params
        e = cfg.embedding
        self.head_category = nn.Linear(d, N_CATEGORIES + 1)
        # One head per attribute, x, z, w, h, d, yaw in turn, each given the ones before.
        self.heads = nn.ModuleList(_mlp(d + e + k * f, m) for k in range(ATTRIBUTES))

    def context(self, floor: torch.Tensor, categories: torch.Tensor, boxes: torch.Tensor,
                mask: torch.Tensor) -> torch.Tensor:
        """The query's output (B, d) for rooms with objects ``categories`` (B, n), ``boxes``
        (B, n, 6), ``mask`` (B, n) true where an object is present."""
        b, n = categories.shape
        tokens = [self.floor(floor).unsqueeze(1)]
        if n:
            features = torch.cat([self.category(categories),
                                  self.fourier(boxes).flatten(2)], dim=-1)
            tokens.append(self.object(features))
        tokens.append(self.query.expand(b, 1, -1))
        keep = torch.cat([torch.ones(b, 1, dtype=torch.bool), mask, torch.ones(b, 1, dtype=torch.bool)], dim=1)
        out = self.encoder(torch.cat(tokens, dim=1), src_key_padding_mask=~keep)
        return self.norm(out[:, -1])

    def attribute_params(self, k: int, context: torch.Tensor, category: torch.Tensor,
                         previous: torch.Tensor) -> torch.Tensor:
        """Mixture parameters (B, 3K) of attribute ``k`` given the query's output, the
        category and the attributes before it, ``previous`` (B, ≥ k)."""
        inputs = [context, self.category(category)]
        if k:
            inputs.append(self.fourier(previous[:, :k]).flatten(1))
        return self.heads[k](torch.cat(inputs, dim=-1))

    def loss(self, floor, categories, boxes, mask, next_category, next_box) -> dict[str, torch.Tensor]:
        """Mean negative log-likelihood of the next object (category, and its attributes
        when it is not the end)."""
        context = self.context(floor, categories, boxes, mask)
        nll_category = F.cross_entropy(self.head_category(context), next_category)
        real = next_category != END
        if not real.any():
            zero = nll_category * 0
            return {"category": nll_category, "attributes": zero, "total": nll_category}
        ctx, cat, box = context[real], next_category[real], next_box[real]
        nll = -sum(self.mol.log_prob(self.attribute_params(k, ctx, cat, box), box[:, k]) for k in range(ATTRIBUTES))
        attributes = nll.mean() / ATTRIBUTES
        return {"category": nll_category, "attributes": attributes, "total": nll_category + attributes}


def _mlp(n_in: int, n_out: int, hidden: int = 128) -> nn.Sequential:
    return nn.Sequential(nn.Linear(n_in, hidden), nn.ReLU(inplace=True), nn.Linear(hidden, hidden),
                         nn.ReLU(inplace=True), nn.Linear(hidden, n_out))


# -- sampling -------------------------------------------------------------------------
class AtissGenerator:
    """``--gen atiss``: rooms sampled from the trained network, on floors of the designer's
    distribution, furnished by retrieval."""

    name = "atiss"

    def __init__(self, library: AssetLibrary | None = None, checkpoints: Path | None = None,
                 temperature: float = 1.0, top_k: int = 10):
        self.library = library or AssetLibrary()
        self.retriever = Retriever(self.library, top_k=top_k)
        self.checkpoints = checkpoints
        self.temperature = temperature
        self._networks: dict[str, AtissNetwork] = {}

    def network(self, room_type: str) -> AtissNetwork:
        if room_type not in self._networks:
            path = Path(self.checkpoints) if self.checkpoints and Path(self.checkpoints).suffix == ".pt" \
                else generator_checkpoint("atiss", room_type, self.checkpoints)
            data = load_generator(path, "atiss")
            if data["room_type"] != room_type:
                raise InputError(f"{path} generates {data['room_type']}s, not {room_type}s")
            net = AtissNetwork(AtissConfig(**data["config"]))
            net.load_state_dict(data["state_dict"])
            self._networks[room_type] = net.eval()
        return self._networks[room_type]

    def scene(self, room_type: str, seed: int, index: int) -> Scene:
        rng = scene_rng(self.name, room_type, seed, index)
        floor = sample_floor(room_type, rng, DesignerConfig())
        categories, boxes = sample_room(self.network(room_type), room_type, floor, rng, self.temperature)
        objects = decode_boxes(room_type, floor, categories, boxes)
        return furnish(f"atiss-{room_type}-{seed}-{index:05d}", room_type, floor, objects, self.retriever, rng)


@torch.inference_mode()
def sample_room(net: AtissNetwork, room_type: str, floor: np.ndarray, rng: np.random.Generator,
                temperature: float = 1.0) -> tuple[list[int], np.ndarray]:
    """Objects (category indices, (n, 6) normalised boxes) for a floor, drawn with ``rng``."""
    mask_image = torch.from_numpy(floor_image(floor, room_type))[None]
    categories: list[int] = []
    boxes = np.zeros((0, ATTRIBUTES), dtype=np.float32)
    for _ in range(net.cfg.max_objects):
        cats = torch.tensor([categories], dtype=torch.long).reshape(1, -1)
        context = net.context(mask_image, cats, torch.from_numpy(boxes)[None],
                              torch.ones(1, len(categories), dtype=torch.bool))
        logits = net.head_category(context)[0].double().numpy() / temperature
        p = np.exp(logits - logits.max())
        category = int(rng.choice(N_CATEGORIES + 1, p=p / p.sum()))
        if category == END:
            break
        row = np.zeros((1, ATTRIBUTES), dtype=np.float32)
        c = torch.tensor([category])
        for k in range(ATTRIBUTES):  # x, z, w, h, d, yaw: each given those drawn before it
            params = net.attribute_params(k, context, c, torch.from_numpy(row))
            row[0, k] = net.mol.sample(params, rng, temperature)[0]
        categories.append(category)
        boxes = np.concatenate([boxes, row])
    return categories, boxes


@GENERATORS.register("atiss", "ATISS-style autoregressive transformer trained on designer rooms (atiss:CHECKPOINT "
                              "for another)")
def _atiss(argument: str | None, library: AssetLibrary) -> AtissGenerator:
    return AtissGenerator(library, Path(argument) if argument else None)


# -- training -------------------------------------------------------------------------
@dataclass(frozen=True)
class AtissTrainConfig:
    epochs: int = 400
    batch_size: int = 128
    learning_rate: float = 3e-4
    weight_decay: float = 1e-2
    val_fraction: float = 0.05
    val_every: int = 10
    """epochs between validations (the best validated weights are kept)."""
    seed: int = 0
    threads: int = 2


def make_batch(rooms: list[RoomArrays], rng: np.random.Generator, augment: bool):
    """One training example per room: a random subset of its objects as the context and
    one of the rest (or the end token) as the target."""
    b = len(rooms)
    counts = np.array([len(r.categories) for r in rooms])
    given_counts = np.array([int(rng.integers(n + 1)) for n in counts])
    n_max = int(given_counts.max())  # pad to the longest context, not the largest room
    floors = np.zeros((b, FLOOR_RES, FLOOR_RES), dtype=np.float32)
    categories = np.zeros((b, n_max), dtype=np.int64)
    boxes = np.zeros((b, n_max, ATTRIBUTES), dtype=np.float32)
    mask = np.zeros((b, n_max), dtype=bool)
    next_category = np.full(b, END, dtype=np.int64)
    next_box = np.zeros((b, ATTRIBUTES), dtype=np.float32)
    for i, (room, k) in enumerate(zip(rooms, given_counts)):
        if augment:
            room = transformed(room, int(rng.integers(4)), bool(rng.integers(2)))
        floors[i] = floor_image(room.floor, room.room_type)
        n = len(room.categories)
        order = rng.permutation(n)
        given = order[:k]
        categories[i, :k] = room.categories[given]
        boxes[i, :k] = room.boxes[given]
        mask[i, :k] = True
        if k < n:
            next_category[i] = room.categories[order[k]]
            next_box[i] = room.boxes[order[k]]
    return tuple(torch.from_numpy(a) for a in (floors, categories, boxes, mask, next_category, next_box))


def train_atiss(train: list[RoomArrays], val: list[RoomArrays], cfg: AtissTrainConfig = AtissTrainConfig(),
                net_cfg: AtissConfig = AtissConfig(), state_path: Path | None = None, progress=None,
                log=print) -> tuple[AtissNetwork, list[dict]]:
    """Train the network; resumes from ``state_path`` (saved at every validation)."""
    with torch_threads(cfg.threads):
        return _train(train, val, cfg, net_cfg, state_path, progress, log)


def _train(train, val, cfg, net_cfg, state_path, progress, log):
    torch.manual_seed(cfg.seed)
    rng = np.random.default_rng(cfg.seed)
    net = AtissNetwork(net_cfg)
    optimizer = torch.optim.AdamW(net.parameters(), lr=cfg.learning_rate, weight_decay=cfg.weight_decay)
    steps_per_epoch = max(1, len(train) // cfg.batch_size)
    total = cfg.epochs * steps_per_epoch
    scheduler = torch.optim.lr_scheduler.LambdaLR(
        optimizer, lambda step: min(1.0, (step + 1) / 500) * 0.5 * (1 + math.cos(math.pi * min(1.0, step / total))))
    val_batches = [make_batch(val[i:i + 256], np.random.default_rng(cfg.seed + 1 + i), augment=False)
                   for i in range(0, len(val), 256)]
    history, best, start, elapsed = [], {"loss": math.inf, "epoch": 0, "state": None}, 0, 0.0
    settings = {"model": asdict(net_cfg), "training": asdict(cfg)}
    saved = load_state(state_path, net, optimizer, scheduler, rng, settings)
    if saved is not None:
        history, best, start, elapsed = saved["history"], saved["best"], saved["epoch"], saved["seconds"]
        log(f"resuming after epoch {start} from {state_path}")
    t0 = time.perf_counter() - elapsed
    epochs = range(start, cfg.epochs)
    if progress is not None:
        epochs = progress(epochs, "atiss epochs")
    losses = []
    for epoch in epochs:
        net.train()
        order = rng.permutation(len(train))
        for step in range(steps_per_epoch):
            batch = make_batch([train[i] for i in order[step * cfg.batch_size:(step + 1) * cfg.batch_size]], rng,
                               augment=True)
            loss = net.loss(*batch)
            optimizer.zero_grad(set_to_none=True)
            loss["total"].backward()
            nn.utils.clip_grad_norm_(net.parameters(), 1.0)
            optimizer.step()
            scheduler.step()
            losses.append([loss["category"].item(), loss["attributes"].item()])
        if (epoch + 1) % cfg.val_every and epoch + 1 != cfg.epochs:
            continue
        net.eval()
        with torch.inference_mode():
            parts = [net.loss(*batch) for batch in val_batches]
        weights = [len(batch[0]) for batch in val_batches]
        val_cat = float(np.average([p["category"].item() for p in parts], weights=weights))
        val_attr = float(np.average([p["attributes"].item() for p in parts], weights=weights))
        train_cat, train_attr = np.mean(losses, axis=0)
        losses = []
        row = {"epoch": epoch + 1, "train_category": float(train_cat), "train_attributes": float(train_attr),
               "val_category": val_cat, "val_attributes": val_attr, "val_loss": val_cat + val_attr,
               "seconds": round(time.perf_counter() - t0, 1)}
        history.append(row)
        if row["val_loss"] < best["loss"]:
            best = {"loss": row["val_loss"], "epoch": epoch + 1,
                    "state": {k: v.clone() for k, v in net.state_dict().items()}}
        if state_path is not None:
            save_state(state_path, net, optimizer, scheduler, rng, settings,
                       {"history": history, "best": best, "epoch": epoch + 1, "seconds": time.perf_counter() - t0})
        log(f"epoch {epoch + 1}: train NLL category {train_cat:.3f} attributes {train_attr:.3f}; "
            f"validation {val_cat:.3f} / {val_attr:.3f}")
    net.load_state_dict(best["state"])
    return net.eval(), history


def save_atiss(net: AtissNetwork, room_type: str, path: Path) -> None:
    save_generator(path, "atiss", room_type, asdict(net.cfg), net, {})

