"""Free space's noise and cost: one random draw of the grid's points against the
``FREE_SPACE_DRAWS`` draws the metric averages.

On ``--rooms`` rooms of each source and room type (seed 9091), prints the standard
deviation of a room's free space over sampling seeds (16 seeds of one draw, 8 seeds of the
averaged draws; the mean over the rooms and its 90th percentile; target: < 0.005 averaged),
and the time of ``--episodes`` episodes of an agent with one draw and with the averaged
draws, the free-space reward included, alternated twice (target: the averaged draws cost
at most 1.2× the episode time of one).

    python -m benchmarks.bench_free_space [--rooms 100] [--sources designer atiss] [--agent haisor]
"""

from __future__ import annotations

import argparse
import time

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


def episode_seconds(scenes, library: AssetLibrary, agent, draws: int) -> float:
    """Episodes on ``scenes`` with grids of ``draws`` draws (``make_grid``'s default)."""
    defaults = freespace.make_grid.__defaults__
    freespace.make_grid.__defaults__ = (*defaults[:-1], draws)
    try:
        t0 = time.perf_counter()
        for scene in scenes:
            run_episode(SceneOptEnv(scene=scene, library=library), agent, 0)
        return time.perf_counter() - t0
    finally:
        freespace.make_grid.__defaults__ = defaults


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
    episode_seconds(scenes[:1], library, agent, 1)  # loads the networks and compiles the kernels
    times = {1: 0.0, draws: 0.0}
    for _ in range(2):  # alternated, so that a slow spell of the machine falls on both
        for k in times:
            times[k] += episode_seconds(scenes, library, agent, k)
    print(f"{args.agent} on {args.episodes} {args.sources[-1]} bedrooms, twice: one draw (reference) "
          f"{times[1]:.1f} s; {draws} draws {times[draws]:.1f} s ({times[draws] / times[1]:.2f}x; target ≤ 1.2x)")


if __name__ == "__main__":
    main()
