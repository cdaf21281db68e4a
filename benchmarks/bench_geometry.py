"""Speed of the geometry core, and of the metrics around it.

For 100 designer rooms (50 bedrooms, 50 living rooms):

1. geometry: ``compute_metrics(..., manip="none", accuracy=False)`` (collisions, free
   space) on the rooms without their doors and windows, against a plain shapely
   implementation of the same definitions (``shapely_reference.py``), measured in the same
   run, and their ratio (target ≥ 50×); then the six door and window metrics on their own
   (the rooms with and without them, fastest of five interleaved passes);
2. the accuracy alone: regressor B scoring the same rooms one by one;
3. ``compute_metrics`` with its default arguments (kinematic manipulation and accuracy),
   as a loop over scenes calls it, and its parts.

Then the time of one environment step on a 12-object designer living room: move one
object, then read the collisions and free space (target < 1 ms).

    python -m benchmarks.bench_geometry [--rooms 100]
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import numpy as np

from benchmarks import shapely_reference as ref
from haisor_bench.assets import AssetLibrary
from haisor_bench.generators import DesignerGenerator
from haisor_bench.geometry import Layout, SceneGeometry, kinematic_trials
from haisor_bench.metrics import Rationality, compute_metrics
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


def timed(fn, rooms: list[Scene]) -> float:
    t0 = time.perf_counter()
    for scene in rooms:
        fn(scene)
    return time.perf_counter() - t0


def fastest_of(runs: list[tuple], rounds: int = 5) -> list[float]:
    """Each (function, rooms) run's fastest pass, the passes interleaved: a difference of
    two timings is only as good as the noise both share."""
    best = [np.inf] * len(runs)
    for _ in range(rounds):
        for k, (fn, rooms) in enumerate(runs):
            best[k] = min(best[k], timed(fn, rooms))
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rooms", type=int, default=100)
    args = parser.parse_args()
    library = AssetLibrary.bundled()
    rooms = designer_rooms(args.rooms, library)
    for scene in rooms:  # load every model and the regressors, compile the kernels
        compute_metrics(scene, library=library)

    # The reference knows collisions and free space only: time ours on the rooms without
    # their doors and windows, and the opening metrics on their own below.
    bare = [replace(s, openings=()) for s in rooms]

    def geometry(scene: Scene) -> dict:
        return compute_metrics(scene, manip="none", accuracy=False, library=library)

    t_ours = timed(geometry, bare)
    t0 = time.perf_counter()
    theirs = [(ref.collisions(s, library), ref.free_space(s, library)) for s in rooms]
    t_ref = time.perf_counter() - t0
    ours = [compute_metrics(s, manip="none", accuracy=False, library=library) for s in rooms]

    same = sum((m["n_wall"], m["n_obj"]) == c for m, (c, _) in zip(ours, theirs))
    close = sum(abs(m["free_space"] - f[1]) <= 0.02 for m, (_, f) in zip(ours, theirs))
    parts = np.mean([sum(len(library.parts(o)) for o in s.objects) for s in rooms])
    n = len(rooms)
    print(f"rooms: {n}  mean objects: {np.mean([len(s.objects) for s in rooms]):.1f}  mean parts: {parts:.1f}")
    print("geometry (collisions and free space):")
    print(f"  compute_metrics(manip='none', accuracy=False): {t_ours / n * 1e3:8.2f} ms per room")
    print(f"  shapely reference:                             {t_ref / n * 1e3:8.2f} ms per room")
    print(f"  speed-up (reference / ours):                   {t_ref / t_ours:8.1f}x   (target >= 50x)")
    print(f"  agreement: collisions equal in {same}/{n}, free space within 0.02 in {close}/{n}")

    accuracy = Rationality("B")
    t_acc = timed(lambda s: accuracy(Layout(s, library.parts), s.room_type), rooms)
    t_kin = timed(lambda s: kinematic_trials(Layout(s, library.parts)), rooms)
    t_default = timed(compute_metrics, rooms)
    print("the other metrics, per room:")
    t_bare, t_with_openings = fastest_of([(geometry, bare), (geometry, rooms)])
    print(f"  doors and windows (their six metrics):         {(t_with_openings - t_bare) / n * 1e3:8.2f} ms")
    print(f"  accuracy (regressor B, one room at a time):    {t_acc / n * 1e3:8.2f} ms")
    print(f"  kinematic manipulation proxy:                  {t_kin / n * 1e3:8.2f} ms")
    print(f"  compute_metrics(scene), default arguments:     {t_default / n * 1e3:8.2f} ms "
          f"({n} calls: {t_default:.2f} s)")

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
