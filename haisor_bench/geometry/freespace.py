"""Free space for human activity (paper §5.1, Fig. 5; DESIGN.md).

The floor's bounding box is cut into 30 × 30 cells with one point each (uniform random,
or the cell centre). A cell is valid when its point is inside the floor and the body's
footprint ellipse centred there (``geometry.body``; the paper's adult: 0.75 × 0.55 m), at
yaw 0 or at yaw π/2, lies inside the floor and overlaps no part whose bottom is below the
body's height (1.80 m). The largest 8-connected component of valid cells is ``A_free``;
``free_space = A_free / (A_floor − Σ_i A_i)``. A body that needs room to turn (a
wheelchair) counts only the components where its turning disc fits at some cell.

Random sampling draws the points ``FREE_SPACE_DRAWS`` times and averages ``A_free`` over
the draws: one draw's value moves with the points by as much as the effects the tables
compare. The draws' seed comes from the floor polygon, so a scene has one value in every
command and at every step of an episode, and two rooms on one floor plan share their points.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np
from numba import njit
from scipy import ndimage

from haisor_bench.errors import InputError
from haisor_bench.geometry.body import ADULT, Body
from haisor_bench.geometry.kernels import ellipse_hits_convex, ellipse_inside_polygon

FreeSpaceSampling = Literal["random", "center"]
FREE_SPACE_SAMPLING: tuple[str, ...] = get_args(FreeSpaceSampling)
GRID_CELLS = 30  # 30 × 30 = 900 cells (§5.1)
FREE_SPACE_DRAWS = 8  # random samplings averaged (one draw's standard deviation over √8: docs/metrics.md, Free space)
EIGHT_CONNECTED = np.ones((3, 3), dtype=int)  # ndimage.label's structure for 8-connectivity
DRAW_BY_DRAW = np.stack([np.zeros((3, 3), int), EIGHT_CONNECTED, np.zeros((3, 3), int)])  # 8-connected within a draw


@dataclass(frozen=True)
class Grid:
    """The sampling grid of a floor: ``draws`` sets of one point per cell."""

    x0: float
    z0: float
    dx: float
    dz: float
    points: np.ndarray  # (draws, cells, cells, 2): the sample point of cell (i along x, j along z)
    stand: np.ndarray  # (draws, 2, cells, cells): the ellipse at yaw 0 / π/2 fits inside the floor
    body: Body = ADULT
    turn: np.ndarray | None = None  # (draws, cells, cells): the body's turning disc fits inside the floor

    @property
    def cell_area(self) -> float:
        return self.dx * self.dz

    @property
    def draws(self) -> int:
        return self.points.shape[0]


def floor_seed(floor: np.ndarray) -> int:
    """The seed of a floor's sample points: from its vertices to the millimetre."""
    vertices = np.round(np.asarray(floor, dtype=float), 3) + 0.0  # + 0.0: −0.0 and 0.0 alike
    return int.from_bytes(hashlib.sha256(vertices.astype("<f8").tobytes()).digest()[:8], "little")


def make_grid(floor: np.ndarray, sampling: FreeSpaceSampling = "random", seed: int | None = None,
              cells: int = GRID_CELLS, draws: int = FREE_SPACE_DRAWS, body: Body = ADULT) -> Grid:
    """Grid over the floor's bounding box for ``body``. Random sampling draws ``draws``
    uniform points per cell from ``np.random.default_rng(seed).random((draws, cells, cells,
    2))``, the seed by default the floor's (``floor_seed``); the cell centres are one draw."""
    lo, hi = floor.min(axis=0), floor.max(axis=0)
    dx, dz = (hi - lo) / cells
    if sampling == "center":
        offsets = np.full((1, cells, cells, 2), 0.5)
    elif sampling == "random":
        offsets = np.random.default_rng(floor_seed(floor) if seed is None else seed).random((draws, cells, cells, 2))
    else:
        raise InputError(f"unknown free-space sampling {sampling!r} (random or center)")
    i, j = np.meshgrid(np.arange(cells), np.arange(cells), indexing="ij")
    points = np.stack([lo[0] + (i + offsets[..., 0]) * dx, lo[1] + (j + offsets[..., 1]) * dz], axis=-1)
    points, floor = np.ascontiguousarray(points), np.ascontiguousarray(floor, dtype=float)
    stand = _stand_mask(points, floor, body.width / 2, body.depth / 2)
    turn = None
    if body.turning_diameter is not None:
        turn = _stand_mask(points, floor, body.turning_diameter / 2, body.turning_diameter / 2)[:, 0]
    return Grid(float(lo[0]), float(lo[1]), float(dx), float(dz), points, stand, body, turn)


@njit(cache=True)
def _stand_mask(points, floor, a, b):
    draws, n = points.shape[0], points.shape[1]
    out = np.zeros((draws, 2, n, n), dtype=np.bool_)
    nf = floor.shape[0]
    for d in range(draws):
        for i in range(n):
            for j in range(n):
                px, pz = points[d, i, j, 0], points[d, i, j, 1]
                out[d, 0, i, j] = ellipse_inside_polygon(px, pz, a, b, 1.0, 0.0, floor, nf)
                out[d, 1, i, j] = ellipse_inside_polygon(px, pz, a, b, 0.0, 1.0, floor, nf)
    return out


@njit(cache=True)
def stamp_blocked(counts, points, x0, z0, dx, dz, a, b, rows, poly, part_y, max_bottom, sign):
    """Add ``sign`` to ``counts[d, k, i, j]`` for every cell of every draw d whose ellipse
    (k = 0: long axis along x, k = 1: along z) overlaps one of the parts in ``rows`` lower
    than ``max_bottom``."""
    draws, n = counts.shape[0], counts.shape[2]
    for r in range(rows.shape[0]):
        p = rows[r]
        if part_y[p, 0] >= max_bottom:
            continue
        xlo, xhi = poly[p, :, 0].min(), poly[p, :, 0].max()
        zlo, zhi = poly[p, :, 1].min(), poly[p, :, 1].max()
        i0 = max(0, int(np.floor((xlo - a - x0) / dx)))
        i1 = min(n - 1, int(np.floor((xhi + a - x0) / dx)))
        j0 = max(0, int(np.floor((zlo - a - z0) / dz)))
        j1 = min(n - 1, int(np.floor((zhi + a - z0) / dz)))
        for d in range(draws):
            for i in range(i0, i1 + 1):
                for j in range(j0, j1 + 1):
                    px, pz = points[d, i, j, 0], points[d, i, j, 1]
                    # An ellipse whose bounding box misses the part's cannot touch it.
                    if xlo - a < px < xhi + a and zlo - b < pz < zhi + b \
                            and ellipse_hits_convex(px, pz, a, b, 1.0, 0.0, poly[p], 4):
                        counts[d, 0, i, j] += sign
                    if xlo - b < px < xhi + b and zlo - a < pz < zhi + a \
                            and ellipse_hits_convex(px, pz, a, b, 0.0, 1.0, poly[p], 4):
                        counts[d, 1, i, j] += sign


def valid_cells(grid: Grid, counts: np.ndarray) -> np.ndarray:
    """(draws, cells, cells) whether a person can stand at each cell's point."""
    return (grid.stand[:, 0] & (counts[:, 0] == 0)) | (grid.stand[:, 1] & (counts[:, 1] == 0))


def largest_components(valid: np.ndarray) -> np.ndarray:
    """(draws,) cell count of the largest 8-connected component of each draw's cells in
    ``valid`` (draws, cells, cells), labelled in one call (no connection across draws)."""
    labels, n = ndimage.label(valid, structure=DRAW_BY_DRAW)
    best = np.zeros(len(valid), dtype=np.int64)
    if n:
        owner = np.zeros(n + 1, dtype=np.int64)
        owner[labels] = np.arange(len(valid))[:, None, None]
        np.maximum.at(best, owner[1:], np.bincount(labels.ravel(), minlength=n + 1)[1:])
    return best


def components_holding(valid: np.ndarray, anchors: np.ndarray) -> np.ndarray:
    """The cells of ``valid`` (draws, cells, cells) whose 8-connected component holds a cell
    of ``anchors``: where a body that needs room to turn can go and turn round."""
    labels, n = ndimage.label(valid, structure=DRAW_BY_DRAW)
    kept = np.zeros(n + 1, dtype=bool)
    kept[labels[anchors & valid]] = True
    kept[0] = False
    return kept[labels]


def free_space_ratio(free_area: float, floor_area: float, footprint_area: float) -> float:
    """``A_free / (A_floor − Σ A_i)``; 0 when the objects' footprints cover the floor."""
    available = floor_area - footprint_area
    return free_area / available if available > 1e-9 else 0.0
