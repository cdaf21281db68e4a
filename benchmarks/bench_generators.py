"""Speed of the learned generators.

Generates rooms with ``atiss`` and ``sync2gen`` (sampling, then furnishing by retrieval) and,
as the reference measured in the same run, with the designer. Prints seconds per 40 rooms
of each and the ratio to the designer (target: 40 rooms in under a minute on 2 cores).

    python -m benchmarks.bench_generators [--rooms 40] [--room bedroom]
"""

from __future__ import annotations

import argparse
import time

from haisor_bench.assets import AssetLibrary
from haisor_bench.generators import make_source


def seconds(source, room: str, n: int, seed: int) -> float:
    source.scene(room, seed + 1, 0)  # loads the checkpoint, warms the retrieval cache up
    t0 = time.perf_counter()
    for i in range(n):
        source.scene(room, seed, i)
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rooms", type=int, default=40)
    parser.add_argument("--room", default="bedroom", choices=("bedroom", "livingroom"))
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    library = AssetLibrary()
    reference = seconds(make_source("designer", library), args.room, args.rooms, args.seed)
    print(f"{args.rooms} {args.room}s each")
    print(f"  designer (reference)  {reference:6.1f} s")
    for name in ("atiss", "sync2gen"):
        t = seconds(make_source(name, library), args.room, args.rooms, args.seed)
        print(f"  {name:20s}  {t:6.1f} s   ({t / reference:.2f}x the designer; target < 60 s)")


if __name__ == "__main__":
    main()
