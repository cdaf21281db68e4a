"""Rationality regressors (paper §5.2 (5), §7.3): ResNet-18 on the 22-channel top-down
raster, scoring how realistic a layout is in [0, 1].

Two regressors per room type, trained on disjoint halves of the designer rooms: A gives
the reward ``R_ra = 100 · p_real`` (Eq. 5), B the benchmark's Accuracy (× 100), so an agent
is never scored by the model it optimised against. Checkpoints live in
``assets/checkpoints/rationality-ROOM-HALF.pt``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from functools import lru_cache
from pathlib import Path
from typing import Literal, get_args

import numpy as np
import torch

from haisor_bench.errors import InputError
from haisor_bench.exact import sigmoid
from haisor_bench.geometry.layout import Layout
from haisor_bench.manifest import checkpoints_dir, read_checkpoint, write_checkpoint
from haisor_bench.metrics.resnet import ExactResNet18, ResNet18, fold_batchnorm
from haisor_bench.raster.channels import N_CHANNELS, rasterize_layout
from haisor_bench.scene.categories import ROOM_TYPES

CHECKPOINT_FORMAT = "haisor-rationality/1"
Half = Literal["A", "B"]
HALVES: tuple[str, ...] = get_args(Half)
BATCH = 128  # rasters per forward pass


@dataclass(frozen=True)
class RegressorConfig:
    resolution: int = 64
    """pixels of the raster's side."""
    width: int = 32
    """channels of ResNet-18's first stage (64 in the original; 32 is enough at 64²)."""


def checkpoint_path(room_type: str, half: str, folder: Path | None = None) -> Path:
    return (folder or checkpoints_dir()) / f"rationality-{room_type}-{half}.pt"


def train_command(room_type: str, half: str) -> str:
    return f"python -m haisor_bench train rationality --room {room_type} --half {half}"


class RationalityRegressor:
    """One trained regressor: rasters or layouts in, scores in [0, 1] out, in batches.

    Scores are the same bits on every processor, at every thread count and batch size
    (``ExactResNet18`` and ``haisor_bench.exact.sigmoid``): the agents choose moves by
    regressor A's scores, so a published row repeats on any machine. They differ from the
    float32 network's by about 5·10⁻⁵.
    """

    def __init__(self, model: ResNet18, config: RegressorConfig, room_type: str, half: str):
        self.config = config
        self.room_type = room_type
        self.half = half
        self.model = fold_batchnorm(model)
        self.exact = ExactResNet18(self.model)

    @classmethod
    def load(cls, path: Path) -> "RationalityRegressor":
        """A checkpoint written by ``save_checkpoint``; a missing or unreadable file is bad
        input naming the path and the command that makes it."""
        room, half = _names_from(Path(path))
        remedy = f" (make it with: {train_command(room, half)})" if room else ""

        def build(data: dict) -> RationalityRegressor:
            config = RegressorConfig(**data["config"])
            model = ResNet18(N_CHANNELS, config.width)
            model.load_state_dict({k: v.float() for k, v in data["state_dict"].items()})
            return cls(model, config, data["room_type"], data["half"])

        expect = {"room_type": room, "half": half} if room else None
        return read_checkpoint(path, CHECKPOINT_FORMAT, "rationality checkpoint", remedy, build, expect)

    @torch.inference_mode()
    def score_rasters(self, rasters: np.ndarray) -> np.ndarray:
        """(B, 22, R, R) uint8 rasters → (B,) float32 scores."""
        out = [sigmoid(self.exact(torch.from_numpy(np.ascontiguousarray(rasters[start:start + BATCH]))).numpy())
               for start in range(0, len(rasters), BATCH)]
        return np.concatenate(out).astype(np.float32) if out else np.zeros(0, dtype=np.float32)

    def score_layouts(self, layouts: list[Layout]) -> np.ndarray:
        res = self.config.resolution
        rasters = np.stack([rasterize_layout(layout, self.room_type, res) for layout in layouts]) if layouts \
            else np.zeros((0, N_CHANNELS, res, res), dtype=np.uint8)
        return self.score_rasters(rasters)

    def __call__(self, layout: Layout, room_type: str) -> float:
        if room_type != self.room_type:
            raise InputError(f"a {self.room_type} regressor cannot score a {room_type}")
        return float(self.score_layouts([layout])[0])


class Rationality:
    """The regressors of one half for every room type, loaded when first needed: the
    environment's ``(layout, room_type) → p_real`` (half A) or the Accuracy (half B)."""

    def __init__(self, half: Half, folder: Path | None = None):
        if half not in HALVES:
            raise InputError(f"half must be A or B, not {half!r}")
        self.half = half
        self.folder = folder
        self._regressors: dict[str, RationalityRegressor] = {}

    def regressor(self, room_type: str) -> RationalityRegressor:
        if room_type not in ROOM_TYPES:
            raise InputError(f"unknown room type {room_type!r} (one of {', '.join(ROOM_TYPES)})")
        if room_type not in self._regressors:
            self._regressors[room_type] = load_regressor(checkpoint_path(room_type, self.half, self.folder))
        return self._regressors[room_type]

    def paths(self, room_types=ROOM_TYPES) -> dict[str, Path]:
        return {room: checkpoint_path(room, self.half, self.folder) for room in room_types}

    def __call__(self, layout: Layout, room_type: str) -> float:
        return self.regressor(room_type)(layout, room_type)


def load_regressor(path: Path) -> RationalityRegressor:
    """``RationalityRegressor.load``, once per process for a file as it is on disk: a loop
    over scenes that builds a new ``Rationality`` each time does not reload the weights."""
    path = Path(path).resolve()
    if not path.is_file():
        return RationalityRegressor.load(path)  # raises the error that names the remedy
    stat = path.stat()
    return _load_once(str(path), stat.st_mtime_ns, stat.st_size)


@lru_cache(maxsize=16)
def _load_once(path: str, mtime_ns: int, size: int) -> RationalityRegressor:
    return RationalityRegressor.load(Path(path))


def save_checkpoint(model: ResNet18, config: RegressorConfig, room_type: str, half: str, path: Path) -> None:
    """Weights in half precision (half the bytes; scores move by under 0.002, far less than
    the regressor's error), written atomically."""
    state = {k: (v.half() if v.is_floating_point() else v) for k, v in model.state_dict().items()}
    write_checkpoint(path, {"format": CHECKPOINT_FORMAT, "room_type": room_type, "half": half, "config": asdict(config),
                            "state_dict": state})


def _names_from(path: Path) -> tuple[str | None, str | None]:
    parts = path.stem.split("-")
    if len(parts) == 3 and parts[0] == "rationality" and parts[1] in ROOM_TYPES and parts[2] in HALVES:
        return parts[1], parts[2]
    return None, None
