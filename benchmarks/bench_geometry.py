"""Speed of the geometry core.

For 100 furnished rooms: the time of ``compute_metrics(..., manip="none")`` against a plain
shapely implementation of the same definitions (``shapely_reference.py``), measured in the
same run, and their ratio (target ≥ 50×). Then the time of one environment step on a
12-object room: move one object, then read the collisions and free space (target < 1 ms).

    python -m benchmarks.bench_geometry [--rooms 100]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from benchmarks import shapely_reference as ref
from haisor_bench.assets import AssetLibrary, Retriever
from haisor_bench.geometry import SceneGeometry
from haisor_bench.metrics import compute_metrics
from haisor_bench.scene import CATEGORIES, Object, Room, Scene


def furnished_rooms(n: int, library: AssetLibrary, seed: int = 0, n_objects=(8, 14)) -> list[Scene]:
    """Rooms of 4–8 m a side, rectangular or L-shaped, with furniture retrieved from the
    library at random places and quarter-turn yaws (collisions and all)."""
    rng = np.random.default_rng(seed)
    retriever = Retriever(library)
    rooms = []
    for k in range(n):
        w, d = rng.uniform(4, 8, size=2)
        if k % 2:
            cw, cd = w * rng.uniform(0.3, 0.5), d * rng.uniform(0.3, 0.5)
            floor = ((0, 0), (w, 0), (w, d - cd), (w - cw, d - cd), (w - cw, d), (0, d))
        else:
            floor = ((0, 0), (w, 0), (w, d), (0, d))
        objects = []
        for i in range(int(rng.integers(*n_objects, endpoint=True))):
            category = CATEGORIES[int(rng.integers(len(CATEGORIES)))]
            asset = retriever.pick(category, (1, 1, 1), rng)
            size = library.model(asset).size
            objects.append(Object(f"{category}_{i}", category,
                                  (float(rng.uniform(0.5, w - 0.5)), 0.0, float(rng.uniform(0.5, d - 0.5))),
                                  float(rng.integers(4)) * math.pi / 2, size, asset))
        rooms.append(Scene(f"room-{k}", "livingroom", Room(tuple(map(tuple, floor))), tuple(objects)))
    return rooms


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rooms", type=int, default=100)
    args = parser.parse_args()
    library = AssetLibrary()
    rooms = furnished_rooms(args.rooms, library)
    compute_metrics(rooms[0], manip="none", library=library)  # compile and warm caches

    t0 = time.perf_counter()
    ours = [compute_metrics(s, manip="none", library=library) for s in rooms]
    t_ours = time.perf_counter() - t0
    t0 = time.perf_counter()
    theirs = [(ref.collisions(s, library), ref.free_space(s, library)) for s in rooms]
    t_ref = time.perf_counter() - t0

    same = sum((m["n_wall"], m["n_obj"]) == c for m, (c, _) in zip(ours, theirs))
    close = sum(abs(m["free_space"] - f[1]) <= 0.02 for m, (_, f) in zip(ours, theirs))
    parts = np.mean([sum(len(library.parts(o)) for o in s.objects) for s in rooms])
    print(f"rooms: {len(rooms)}  mean objects: {np.mean([len(s.objects) for s in rooms]):.1f}  "
          f"mean parts: {parts:.1f}")
    print(f"compute_metrics(manip='none'): {t_ours / len(rooms) * 1e3:8.2f} ms per room")
    print(f"shapely reference:            {t_ref / len(rooms) * 1e3:8.2f} ms per room")
    print(f"speed-up (reference / ours):  {t_ref / t_ours:8.1f}x   (target >= 50x)")
    print(f"agreement: collisions equal in {same}/{len(rooms)}, free space within 0.02 in {close}/{len(rooms)}")

    room = furnished_rooms(1, library, seed=1, n_objects=(12, 12))[0]
    geo = SceneGeometry.from_scene(room, library.parts)
    steps = 5000
    rng = np.random.default_rng(0)
    moves = rng.integers(0, len(room.objects), size=steps)
    t0 = time.perf_counter()
    for k, i in enumerate(moves):
        step = 0.1 if k % 2 == 0 else -0.1
        geo.move(int(i), step, 0.0)
        geo.n_obj, geo.n_wall, geo.iou(), geo.free_space
    t_step = (time.perf_counter() - t0) / steps
    print(f"environment step, 12 objects ({len(geo.layout.parts)} parts): {t_step * 1e3:.3f} ms "
          f"(target < 1 ms)")


if __name__ == "__main__":
    main()
