"""Speed of the geometry core.

For 100 designer rooms (50 bedrooms, 50 living rooms): the time of ``compute_metrics(..., manip="none")`` against a plain
shapely implementation of the same definitions (``shapely_reference.py``), measured in the
same run, and their ratio (target ≥ 50×). Then the time of one environment step on a
12-object designer living room: move one object, then read the collisions and free space (target < 1 ms).

    python -m benchmarks.bench_geometry [--rooms 100]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from benchmarks import shapely_reference as ref
from haisor_bench.assets import AssetLibrary
from haisor_bench.generators import DesignerGenerator
from haisor_bench.geometry import SceneGeometry
from haisor_bench.metrics import compute_metrics
from haisor_bench.scene import Scene


def designer_rooms(n: int, library: AssetLibrary) -> list[Scene]:
    """Half bedrooms, half living rooms, from the designer."""
    designer = DesignerGenerator(library)
    return [designer.scene(("bedroom", "livingroom")[k % 2], 0, k // 2) for k in range(n)]


def twelve_object_room(library: AssetLibrary) -> Scene:
    designer = DesignerGenerator(library)
    for k in range(200):
        scene = designer.scene("livingroom", 0, k)
        if len(scene.objects) >= 12:
            return Scene(scene.id, scene.room_type, scene.room, scene.objects[:12])
    raise RuntimeError("no designer living room with 12 objects")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rooms", type=int, default=100)
    args = parser.parse_args()
    library = AssetLibrary()
    rooms = designer_rooms(args.rooms, library)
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

    room = twelve_object_room(library)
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
