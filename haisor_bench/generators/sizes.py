"""Furniture sizes (x width, y height, z depth, metres) from the ranges of retail
furniture; sampled uniformly within each range, rounded to the centimetre."""

from __future__ import annotations

import numpy as np

SIZE_RANGES: dict[str, tuple[tuple[float, float], tuple[float, float], tuple[float, float]]] = {
    "double_bed": ((1.50, 1.90), (0.90, 1.20), (2.00, 2.20)),
    "single_bed": ((0.90, 1.25), (0.80, 1.10), (1.95, 2.10)),
    "nightstand": ((0.40, 0.60), (0.45, 0.65), (0.36, 0.48)),
    "wardrobe": ((0.60, 2.00), (1.90, 2.20), (0.55, 0.65)),
    "dresser": ((0.80, 1.50), (0.75, 1.05), (0.45, 0.55)),
    "desk": ((1.00, 1.50), (0.72, 0.78), (0.55, 0.75)),
    "dressing_table": ((0.90, 1.25), (1.30, 1.65), (0.40, 0.50)),
    "chair": ((0.42, 0.50), (0.80, 0.95), (0.48, 0.55)),
    "armchair": ((0.70, 0.92), (0.80, 1.00), (0.75, 0.88)),
    "stool": ((0.32, 0.44), (0.42, 0.50), (0.32, 0.44)),
    "sofa": ((1.60, 2.50), (0.75, 0.90), (0.85, 1.00)),
    "coffee_table": ((0.80, 1.30), (0.35, 0.45), (0.50, 0.90)),
    "side_table": ((0.40, 0.58), (0.50, 0.65), (0.40, 0.58)),
    "dining_table": ((1.20, 1.90), (0.73, 0.77), (0.80, 1.00)),
    "tv_stand": ((1.20, 2.00), (0.40, 0.58), (0.38, 0.50)),
    "bookshelf": ((0.60, 1.20), (1.70, 2.05), (0.28, 0.38)),
    "cabinet": ((0.60, 1.20), (0.80, 1.15), (0.40, 0.50)),
    "shelf": ((0.60, 1.40), (0.60, 1.20), (0.30, 0.40)),
    "floor_lamp": ((0.30, 0.44), (1.50, 1.80), (0.30, 0.44)),
    "ottoman": ((0.50, 0.90), (0.40, 0.47), (0.40, 0.60)),
}
SQUARE_FOOTPRINT = {"floor_lamp", "stool", "side_table"}


def sample_size(category: str, rng: np.random.Generator) -> tuple[float, float, float]:
    ranges = SIZE_RANGES[category]
    w, h, d = (round(float(rng.uniform(lo, hi)), 2) for lo, hi in ranges)
    if category in SQUARE_FOOTPRINT:
        d = w
    return (w, h, d)
