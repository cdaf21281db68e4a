"""How a scene source's rooms compare with a reference source's (the designer's): the
statistics the learned generators are held to."""

from __future__ import annotations

from collections import Counter

import numpy as np

from haisor_bench.assets import AssetLibrary
from haisor_bench.metrics import compute_metrics
from haisor_bench.scene.categories import CATEGORIES
from haisor_bench.scene.model import Scene

BEDS = ("double_bed", "single_bed")


def category_frequencies(scenes: list[Scene]) -> np.ndarray:
    counts = Counter(o.category for s in scenes for o in s.objects)
    freq = np.array([counts.get(c, 0) for c in CATEGORIES], dtype=float)
    return freq / max(1.0, freq.sum())


def kl_divergence(reference: np.ndarray, other: np.ndarray, eps: float = 1e-3) -> float:
    """KL(reference ‖ other) of two category distributions, both smoothed by ``eps`` so a
    category one source never produces costs a finite amount."""
    p = (reference + eps) / (reference + eps).sum()
    q = (other + eps) / (other + eps).sum()
    return float(np.sum(p * np.log(p / q)))


def layout_key(scene: Scene) -> tuple:
    """What makes two rooms the same arrangement: their objects' categories and positions
    relative to the floor's centre, to the decimetre."""
    floor = np.asarray(scene.room.vertices)
    center = (floor.min(axis=0) + floor.max(axis=0)) / 2
    return tuple(sorted((o.category, round((o.position[0] - center[0]) * 10), round((o.position[2] - center[1]) * 10))
                        for o in scene.objects))


def source_stats(scenes: list[Scene], library: AssetLibrary) -> dict:
    """Per-source numbers: objects per room, distinct rooms, furnished share, bedrooms
    with a bed, and the mean benchmark metrics (kinematic manipulation)."""
    metrics = [compute_metrics(s, manip="kinematic", library=library, accuracy=False) for s in scenes]
    objects = [o for s in scenes for o in s.objects]
    manip = [m["movable_manipulation"] for m in metrics if m["movable_manipulation"] is not None]
    bedrooms = [s for s in scenes if s.room_type == "bedroom"]
    return {
        "rooms": len(scenes),
        "objects_per_room": float(np.mean([len(s.objects) for s in scenes])) if scenes else 0.0,
        "distinct_rooms": len({layout_key(s) for s in scenes}),
        "distinct_category_sets": len({tuple(sorted(o.category for o in s.objects)) for s in scenes}),
        "furnished_share": float(np.mean([o.asset is not None for o in objects])) if objects else 0.0,
        "bedrooms_with_bed": float(np.mean([any(o.category in BEDS for o in s.objects) for s in bedrooms]))
        if bedrooms else None,
        "collision": float(np.mean([m["collision"] for m in metrics])),
        "rooms_with_collision": float(np.mean([m["collision"] > 0 for m in metrics])),
        "free_space": float(np.mean([m["free_space"] for m in metrics])),
        "movable_manipulation": float(np.mean(manip)) if manip else None,
    }


def compare(generated: list[Scene], reference: list[Scene], library: AssetLibrary) -> dict:
    """Statistics of both sources and the KL divergence of their category frequencies."""
    return {"kl_category": kl_divergence(category_frequencies(reference), category_frequencies(generated)),
            "generated": source_stats(generated, library), "reference": source_stats(reference, library)}
