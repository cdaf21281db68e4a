"""What the training loops share: a state file after every epoch, so that an interrupted
run resumes where it was and ends with the same weights as an uninterrupted one, and a
fixed thread count (results depend on it)."""

from __future__ import annotations

import contextlib
from pathlib import Path

import numpy as np
import torch


def save_state(path: Path, model, optimizer, scheduler, rng: np.random.Generator, settings: dict,
               progress: dict) -> None:
    """Everything a resumed run needs: weights, optimiser and schedule, random streams,
    the settings (a resume with other settings is refused) and ``progress`` (epoch,
    history, best weights, …). Written atomically."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    torch.save({"model": model.state_dict(), "optimizer": optimizer.state_dict(), "scheduler": scheduler.state_dict(),
                "numpy_rng": rng.bit_generator.state, "torch_rng": torch.get_rng_state(), "settings": settings,
                "progress": progress}, tmp)
    tmp.replace(path)


def load_state(path: Path | None, model, optimizer, scheduler, rng: np.random.Generator,
               settings: dict) -> dict | None:
    """Restore a state file into the given objects and return its ``progress``; None when
    there is none."""
    if path is None or not Path(path).is_file():
        return None
    saved = torch.load(path, map_location="cpu", weights_only=False)
    if saved["settings"] != settings:
        raise ValueError(f"{path}: saved by a run with other settings; delete it to start afresh")
    model.load_state_dict(saved["model"])
    optimizer.load_state_dict(saved["optimizer"])
    scheduler.load_state_dict(saved["scheduler"])
    rng.bit_generator.state = saved["numpy_rng"]
    torch.set_rng_state(saved["torch_rng"])
    return saved["progress"]


@contextlib.contextmanager
def torch_threads(n: int):
    previous = torch.get_num_threads()
    torch.set_num_threads(n)
    try:
        yield
    finally:
        torch.set_num_threads(previous)
