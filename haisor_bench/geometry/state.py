"""The geometry of a scene kept up to date under moves: what every environment step and
every tree-search rollout reads."""

from __future__ import annotations

import copy
import math

import numpy as np

from haisor_bench.geometry import collision as col
from haisor_bench.geometry.body import ADULT, Body
from haisor_bench.geometry.freespace import (
    FreeSpaceSampling, Grid, components_holding, free_space_ratio, largest_components, make_grid, stamp_blocked,
    valid_cells,
)
from haisor_bench.geometry.layout import Layout
from haisor_bench.geometry.walls import wall_distances
from haisor_bench.spatial import rotate_xz

# Move directions of the action space, indexed d = 0..3: +x, −x, +z, −z (paper Eq. 3).
MOVE_DIRECTIONS = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
DIRECTION_NAMES = ("+x", "-x", "+z", "-z")


class SceneGeometry:
    """Collisions and free space of a layout, updated incrementally when one object moves.

    Args:
        layout: the scene's parts in the world frame (this object takes ownership).
        grid: the free-space sampling grid of the floor, for its body.
    """

    def __init__(self, layout: Layout, grid: Grid):
        self.layout = layout
        self.grid = grid
        n = len(layout.parts)
        rows = np.arange(n, dtype=np.int64)
        self.inter = np.zeros((n, n))
        self.outside = np.zeros(n)
        self._counts = np.zeros((grid.draws, 2) + grid.points.shape[1:3], dtype=np.int32)
        # where the body's turning disc is blocked, for a body that needs room to turn
        self._turn_counts = None if grid.turn is None else np.zeros_like(self._counts)
        self._update_rows(rows)
        self._stamped_poly = layout.part_poly.copy()  # the footprints ``counts`` holds
        self._stamp(rows, self._stamped_poly, +1)
        self._unstamped: set[int] = set()  # objects moved since: restamped when free space is read
        self._walls = wall_distances(layout)
        self._free_area: float | None = None  # cached until the next move

    @classmethod
    def from_scene(cls, scene, parts_of, sampling: FreeSpaceSampling = "random",
                   seed: int | None = None, body: Body = ADULT) -> SceneGeometry:
        """The scene's geometry; the free-space points drawn from ``seed``, by default the
        floor's (``freespace.floor_seed``), free space measured for ``body``."""
        layout = Layout(scene, parts_of)
        return cls(layout, make_grid(layout.floor, sampling, seed, body=body))

    def move(self, i: int, dx: float, dz: float) -> None:
        """Translate object ``i`` and refresh what its parts touch (the free-space grid
        when it is next read: a search's rollouts move many times between two reads)."""
        sl = self.layout.parts_of(i)
        rows = np.arange(sl.start, sl.stop, dtype=np.int64)
        self.layout.translate(i, dx, dz)
        self._update_rows(rows)
        self._unstamped.add(i)
        self._walls[i] = wall_distances(self.layout, [i])[0]
        self._free_area = None

    def copy(self) -> SceneGeometry:
        new = copy.copy(self)
        new.layout = self.layout.copy()
        new.inter = self.inter.copy()
        new.outside = self.outside.copy()
        new._counts = self._counts.copy()
        new._turn_counts = None if self._turn_counts is None else self._turn_counts.copy()
        new._stamped_poly = self._stamped_poly.copy()
        new._unstamped = set(self._unstamped)
        new._walls = self._walls.copy()
        return new

    def wall_distances(self) -> np.ndarray:
        """(N, 4) object–wall distances in +x, −x, +z, −z (§4.3)."""
        return self._walls

    # -- collisions -------------------------------------------------------------------
    @property
    def n_obj(self) -> int:
        return col.count_object_collisions(self.inter, self.layout.part_start)

    @property
    def n_wall(self) -> int:
        return int(np.count_nonzero(self.wall_colliding()))

    @property
    def collision(self) -> int:
        return col.WALL_WEIGHT * self.n_wall + self.n_obj

    def wall_colliding(self) -> np.ndarray:
        return col.wall_colliding(self.outside, self.layout.part_start)

    def colliding_pairs(self) -> list[tuple[int, int]]:
        return col.colliding_pairs(self.inter, self.layout.part_start)

    def object_overlaps(self) -> np.ndarray:
        """(N, N) total intersection volume of every object pair's parts (m³)."""
        return col.object_pair_reduce(self.inter, self.layout.part_start, np.add)

    def iou(self) -> float:
        """Mean summed part IoU (the collision reward is −80 times this, §5.2 (1))."""
        return col.iou_score(self.inter, self.layout.part_volume)

    def legal_moves(self, step: float) -> np.ndarray:
        """(N, 4) whether moving each object by ``step`` in each direction of
        ``MOVE_DIRECTIONS`` creates no new wall collision (§6.1, Wall Constraints). An
        object already through a wall may move anywhere."""
        lay = self.layout
        outside = col.moved_outside(lay.part_start, lay.part_poly, lay.floor, MOVE_DIRECTIONS * step)
        legal = outside <= col.WALL_TOLERANCE
        legal[self.wall_colliding()] = True
        return legal

    def legal_turns(self) -> np.ndarray:
        """(N,) whether turning each object by +π/2 about its position creates no new wall
        collision (the ``rotate`` extension, §7.5); an object through a wall may turn."""
        lay = self.layout
        pivot = lay.obj_pos[lay.part_owner][:, None, :][:, :, [0, 2]]
        turned = np.ascontiguousarray(rotate_xz(lay.part_poly - pivot, math.pi / 2) + pivot)
        outside = np.zeros(len(turned))
        col.outside_areas(np.arange(len(turned), dtype=np.int64), turned, lay.floor, outside)
        legal = np.maximum.reduceat(outside, lay.part_start[:-1]) <= col.WALL_TOLERANCE
        legal[self.wall_colliding()] = True
        return legal

    # -- free space ---------------------------------------------------------------------
    def valid_cells(self) -> np.ndarray:
        """(draws, cells, cells): where the body can stand (``freespace.valid_cells``), and
        for a body that needs room to turn, only in the regions where it can turn."""
        valid = self.standing_cells()
        turning = self.turning_cells()
        return valid if turning is None else components_holding(valid, turning)

    def standing_cells(self) -> np.ndarray:
        """(draws, cells, cells): where the body's footprint fits, turning room or not."""
        return valid_cells(self.grid, self.counts)

    def turning_cells(self) -> np.ndarray | None:
        """(draws, cells, cells): where the body's turning disc fits (None: it turns on the spot)."""
        if self._turn_counts is None:
            return None
        self._restamp()
        return self.grid.turn & (self._turn_counts[:, 0] == 0)

    @property
    def free_area(self) -> float:
        """``A_free`` in m², the mean over the grid's draws."""
        if self._free_area is None:
            cells = largest_components(self.valid_cells()).mean()
            self._free_area = float(cells) * self.grid.cell_area
        return self._free_area

    @property
    def free_space(self) -> float:
        lay = self.layout
        return free_space_ratio(self.free_area, lay.floor_area, lay.object_footprint_area())

    def _update_rows(self, rows: np.ndarray) -> None:
        lay = self.layout
        col.pair_volumes(rows, lay.part_poly, lay.part_y, lay.part_center, lay.part_radius,
                         lay.part_owner, self.inter)
        col.outside_areas(rows, lay.part_poly, lay.floor, self.outside)

    @property
    def counts(self) -> np.ndarray:
        """(draws, 2, gx, gz) per grid point, how many parts block a person there standing
        square on and turned (``freespace.stamp_blocked``)."""
        self._restamp()
        return self._counts

    def _restamp(self) -> None:
        """Move the footprints of the objects moved since the last read in ``counts``."""
        for i in sorted(self._unstamped):
            sl = self.layout.parts_of(i)
            rows = np.arange(sl.start, sl.stop, dtype=np.int64)
            self._stamp(rows, self._stamped_poly, -1)
            self._stamped_poly[sl] = self.layout.part_poly[sl]
            self._stamp(rows, self._stamped_poly, +1)
        self._unstamped.clear()

    def _stamp(self, rows: np.ndarray, polygons: np.ndarray, sign: int) -> None:
        g, body = self.grid, self.grid.body
        stamp_blocked(self._counts, g.points, g.x0, g.z0, g.dx, g.dz, body.width / 2, body.depth / 2, rows,
                      polygons, self.layout.part_y, body.height, sign)
        if self._turn_counts is not None:
            r = body.turning_diameter / 2
            stamp_blocked(self._turn_counts, g.points, g.x0, g.z0, g.dx, g.dz, r, r, rows, polygons,
                          self.layout.part_y, body.height, sign)
