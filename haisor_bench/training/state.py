"""A training's state file: everything a resumed run needs to end with the same weights as
an uninterrupted one, written atomically after every validation."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np
import torch

from haisor_bench.errors import InputError


def save_state(path: Path, model, optimizer, scheduler, rng: np.random.Generator, settings: dict,
               progress: dict, extra: dict[str, Any]) -> None:
    """Weights, optimiser and schedule, random streams, the settings (a resume with other
    settings is refused), ``progress`` (epoch, history, best weights, …) and the model's
    ``extra`` state (its own random streams)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    torch.save({"model": model.state_dict(), "optimizer": optimizer.state_dict(), "scheduler": scheduler.state_dict(),
                "numpy_rng": rng.bit_generator.state, "torch_rng": torch.get_rng_state(), "settings": settings,
                "progress": progress, "extra": extra}, tmp)
    tmp.replace(path)


def load_state(path: Path | None, model, optimizer, scheduler, rng: np.random.Generator,
               settings: dict) -> tuple[dict, dict] | None:
    """Restore a state file into the given objects and return its ``(progress, extra)``;
    None when there is none."""
    if path is None or not Path(path).is_file():
        return None
    try:
        saved = torch.load(path, map_location="cpu", weights_only=True)  # never runs the file's code
        same = saved["settings"] == settings
    except Exception as exc:  # noqa: BLE001 - a truncated, foreign or hostile file
        found = re.search(r"Unsupported global: GLOBAL (\S+)", str(exc))
        what = (f"its pickle would call {found.group(1)}; a state file holds tensors and plain values only"
                if found else type(exc).__name__)
        raise InputError(f"{path}: not a readable training state ({what}); delete it to start afresh") from None
    if not same:
        raise InputError(f"{path}: saved by a run with other settings; delete it to start afresh")
    model.load_state_dict(saved["model"])
    optimizer.load_state_dict(saved["optimizer"])
    scheduler.load_state_dict(saved["scheduler"])
    rng.bit_generator.state = saved["numpy_rng"]
    torch.set_rng_state(saved["torch_rng"])
    return saved["progress"], saved.get("extra", {})


