"""Training recipes: what ``python -m haisor_bench train MODEL`` runs.

A recipe is a ``Trainer`` registered under the model's name, beside the model it trains:
its data split, its training (a ``Learner`` for ``fit``), the held-out measurement of what
it ships and the checkpoint's manifest entry. The command line gives it a ``TrainContext``:
where to write, the asset library, ``scenes`` to make scene-source rooms, in parallel
on the command's executor, and ``data``, the rooms of ``--data`` and their splits.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from importlib.metadata import entry_points
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

from haisor_bench import __version__
from haisor_bench.errors import InputError
from haisor_bench.manifest import file_sha256, record
from haisor_bench.registry import Registry
from haisor_bench.training.data import TrainingData
from haisor_bench.training.loop import FitResult

if TYPE_CHECKING:
    from haisor_bench.assets import AssetLibrary
    from haisor_bench.scene.model import Scene


def _log(line: str) -> None:
    print(line, file=sys.stderr)


@dataclass
class TrainContext:
    """What the command line gives a recipe."""

    out: Path
    """The checkpoint folder (its manifest.json records every checkpoint written there)."""
    library: AssetLibrary
    scenes: Callable[[str, str, int, Sequence[int], str], list[Scene]]
    """``scenes(source, room, seed, indices, description)``: rooms of a scene source."""
    command: str
    """The command line, as the manifest records it."""
    data: TrainingData
    """The rooms the training takes (``--data``), split, and the record of them."""
    executor: Any = None
    """The command's executor (``haisor_bench.bench.executors``), for recipes that collect
    data in parallel."""
    progress: bool = True
    log: Callable[[str], None] = field(default=_log)

    def record(self, checkpoint: Path, seed: int, data: dict, config: dict, result: FitResult,
               metrics: dict) -> Path:
        """The checkpoint's manifest entry: command, seed, data, config, training length,
        held-out metrics and hash."""
        entry = {
            "command": self.command, "seed": seed, "data": data, "config": config,
            "best_epoch": result.best_epoch, "epochs_run": result.history[-1]["epoch"],
            "train_seconds": round(result.seconds, 1), "metrics": _rounded(metrics),
            "sha256": file_sha256(checkpoint), "bytes": checkpoint.stat().st_size, "haisor_bench": __version__,
        }
        return record(checkpoint.name, entry, self.out)


class Trainer:
    """One model's recipe. ``add_arguments`` declares its options (the command line adds
    ``--data`` and its lists, ``--seed``, ``--out``, ``--workers``, ``--backend`` and
    ``--assets``); ``run`` trains, measures, saves and records, and returns the checkpoint's
    path."""

    description: ClassVar[str] = ""
    examples: ClassVar[tuple[str, ...]] = ()
    """Command lines after ``python -m haisor_bench``, shown by ``train NAME --help``."""

    def add_arguments(self, parser) -> None:
        pass

    def run(self, args, ctx: TrainContext) -> Path:
        raise NotImplementedError


def _check_trainer(cls) -> None:
    if not (isinstance(cls, type) and issubclass(cls, Trainer)):
        raise TypeError(f"{cls!r} is not a Trainer subclass")


TRAINERS: Registry[type[Trainer]] = Registry("model to train", check=_check_trainer)
ENTRY_POINT_GROUP = "haisor_bench.trainers"
"""Packages declare trainers here, as agents in ``haisor_bench.agents``; the built-in ones
are this distribution's, so that a command imports only the recipe it runs."""


def register_trainer(name: str):
    """Class decorator: ``@register_trainer("atiss")`` makes ``train atiss``."""
    def decorate(cls):
        TRAINERS.add(name, cls, cls.description)
        return cls
    return decorate


def _rounded(value):
    if isinstance(value, float):
        return round(value, 4)
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in value.items()}
    return value


def available_trainers() -> dict[str, str]:
    """Every trainer that can be named, with its description (registered or declared)."""
    out = {name: TRAINERS.description(name) for name in TRAINERS}
    for name, ep in _entry_points().items():
        out.setdefault(name, getattr(_load(name, ep), "description", ""))
    return dict(sorted(out.items()))


def load_trainer(name: str) -> type[Trainer]:
    """The trainer named ``name``: registered in this process, or declared by a package."""
    if name in TRAINERS:
        return TRAINERS.get(name)
    eps = _entry_points()
    if name not in eps:
        known = Registry("model to train")
        for other in set(TRAINERS) | set(eps):
            known.add(other, object)
        known.get(name)  # raises the "did you mean" error
    return _load(name, eps[name])


def _entry_points() -> dict:
    return {ep.name: ep for ep in entry_points(group=ENTRY_POINT_GROUP)}


def _load(name: str, ep) -> type[Trainer]:
    cls = ep.load()
    try:
        _check_trainer(cls)
    except TypeError as exc:
        raise InputError(f"trainer {name!r} ({ep.value}): {exc}") from None
    return cls
