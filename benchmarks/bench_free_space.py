"""Free space's noise and cost: one random draw of the grid's points against the
``FREE_SPACE_DRAWS`` draws the metric averages.

On ``--rooms`` rooms of each source and room type (seed 9091), prints the standard
deviation of a room's free space over sampling seeds (16 seeds of one draw, 8 seeds of the
averaged draws; the mean over the rooms and its 90th percentile; target: < 0.005 averaged),
and what the averaged draws cost an agent's episodes (target: at most 1.2× the episode
time with one draw). Episodes with one draw and with eight take different moves (the reward
reads free space), so timing them apart compares different work: the script runs the
episodes once with the averaged draws and times every free-space computation in them twice,
as it is and on the grid's first draw alone, and reports the episode time over the episode
time less the difference.

    python -m benchmarks.bench_free_space [--rooms 100] [--sources designer atiss] [--agent haisor]
"""

from __future__ import annotations

import argparse
import dataclasses
import time
import types

import numpy as np
import torch

from haisor_bench.agents import load_agent
from haisor_bench.agents.episode import run_episode
from haisor_bench.assets import AssetLibrary
from haisor_bench.env import SceneOptEnv
from haisor_bench.generators import make_source
from haisor_bench.geometry import freespace
from haisor_bench.geometry.layout import Layout
from haisor_bench.geometry.state import SceneGeometry

SEED = 9091


def free_space(layout: Layout, seed: int, draws: int) -> float:
    return SceneGeometry(layout.copy(), freespace.make_grid(layout.floor, "random", seed, draws=draws)).free_space


def noise(scenes, library: AssetLibrary) -> dict[str, float]:
    layouts = [Layout(scene, library.parts) for scene in scenes]
    one = np.array([[free_space(lay, seed, 1) for seed in range(16)] for lay in layouts])
    averaged = np.array([[free_space(lay, 1000 + seed, freespace.FREE_SPACE_DRAWS) for seed in range(8)]
                         for lay in layouts])
    sd_one, sd_averaged = one.std(axis=1, ddof=1), averaged.std(axis=1, ddof=1)
    return {"one": sd_one.mean(), "one_p90": np.percentile(sd_one, 90),
            "averaged": sd_averaged.mean(), "averaged_p90": np.percentile(sd_averaged, 90)}


def first_draw(grid: freespace.Grid) -> freespace.Grid:
    return dataclasses.replace(grid, points=grid.points[:1], stand=grid.stand[:1])


class SameWorkTimer:
    """Times ``SceneGeometry``'s stamping and component labelling as they run and, on the
    same states, with the grid's first draw only (the one-draw cost of the same work)."""

    def __init__(self):
        self.averaged = self.one = self.shadow = 0.0

    def __enter__(self):
        self.stamp, self.free_area = SceneGeometry._stamp, SceneGeometry.free_area
        timer = self

        def stamp(geometry, rows, polygons, sign):
            t0 = time.perf_counter()
            timer.stamp(geometry, rows, polygons, sign)
            t1 = time.perf_counter()
            # The same stamping on a stand-in holding the first draw's points and counts only.
            one_draw = types.SimpleNamespace(grid=first_draw(geometry.grid), _counts=geometry._counts[:1].copy(),
                                             layout=geometry.layout)
            t2 = time.perf_counter()
            timer.stamp(one_draw, rows, polygons, sign)
            t3 = time.perf_counter()
            timer.averaged += t1 - t0
            timer.one += t3 - t2
            timer.shadow += t3 - t1

        def free_area(geometry):
            if geometry._free_area is None:
                g, counts = geometry.grid, geometry.counts
                first = first_draw(g)
                t0 = time.perf_counter()
                freespace.largest_components(freespace.valid_cells(g, counts))
                t1 = time.perf_counter()
                freespace.largest_components(freespace.valid_cells(first, counts[:1]))
                t2 = time.perf_counter()
                timer.averaged += t1 - t0
                timer.one += t2 - t1
                timer.shadow += t2 - t0
            return timer.free_area.fget(geometry)

        SceneGeometry._stamp, SceneGeometry.free_area = stamp, property(free_area)
        return self

    def __exit__(self, *exc):
        SceneGeometry._stamp, SceneGeometry.free_area = self.stamp, self.free_area


def episode_cost(scenes, library: AssetLibrary, agent) -> tuple[float, float]:
    """(seconds of the episodes with the averaged draws, seconds they would take with one
    draw doing the same work)."""
    with SameWorkTimer() as timer:
        t0 = time.perf_counter()
        for scene in scenes:
            run_episode(SceneOptEnv(scene=scene, library=library), agent, 0)
        total = time.perf_counter() - t0 - timer.shadow
    return total, total - (timer.averaged - timer.one)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rooms", type=int, default=100)
    parser.add_argument("--sources", nargs="+", default=["designer", "atiss"])
    parser.add_argument("--agent", default="haisor")
    parser.add_argument("--episodes", type=int, default=6)
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    library = AssetLibrary()
    draws = freespace.FREE_SPACE_DRAWS
    print(f"standard deviation of a room's free space over sampling seeds ({args.rooms} rooms, seed {SEED})")
    for name in args.sources:
        source = make_source(name, library)
        for room in ("bedroom", "livingroom"):
            sd = noise([source.scene(room, SEED, i) for i in range(args.rooms)], library)
            print(f"  {name:9s} {room:10s} one draw {sd['one']:.4f} (p90 {sd['one_p90']:.4f}); "
                  f"{draws} draws {sd['averaged']:.4f} (p90 {sd['averaged_p90']:.4f}; target < 0.005)")
    source = make_source(args.sources[-1], library)
    scenes = [source.scene("bedroom", SEED, i) for i in range(args.episodes)]
    agent = load_agent(args.agent)()
    episode_cost(scenes[:1], library, agent)  # loads the networks and compiles the kernels
    averaged, one = episode_cost(scenes, library, agent)
    print(f"{args.agent} on {args.episodes} {args.sources[-1]} bedrooms with {draws} draws: {averaged:.1f} s; "
          f"the same work with one draw (reference) {one:.1f} s ({averaged / one:.3f}x; target ≤ 1.2x)")


if __name__ == "__main__":
    main()
