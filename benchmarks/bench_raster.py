"""Speed of the 22-channel rasterizer.

Rasterizes perturbed copies of designer rooms at 64² with ``rasterize_shifted`` (the
batched path training data uses) and, as the reference measured in the same run, with a
plain point-in-polygon rasterizer (matplotlib's ``Path.contains_points`` on the pixel
centres). Prints scenes per second of each and the ratio (target: 2,000 scenes/s on one core).

    python -m benchmarks.bench_raster [--rooms 20] [--copies 100]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from matplotlib.path import Path

from haisor_bench.assets import AssetLibrary
from haisor_bench.generators import DesignerGenerator
from haisor_bench.geometry import Layout
from haisor_bench.raster import N_CHANNELS, pixel_transform, rasterize_shifted


def reference_raster(layout: Layout, room_type: str, shift: np.ndarray, resolution: int) -> np.ndarray:
    center, scale = pixel_transform(layout.floor, room_type, resolution)
    ij = np.stack(np.meshgrid(np.arange(resolution), np.arange(resolution), indexing="xy"), -1)
    world = (ij.reshape(-1, 2) - (resolution / 2 - 0.5)) / scale + center
    out = np.zeros((N_CHANNELS, resolution * resolution), dtype=np.uint8)
    out[0][Path(layout.floor).contains_points(world)] = 255
    polys = layout.part_poly + shift[layout.part_owner][:, None, :]
    for poly, c in zip(polys, layout.obj_category[layout.part_owner]):
        inside = Path(poly).contains_points(world)
        out[1][inside] = 255
        out[2 + c][inside] = 255
    return out.reshape(N_CHANNELS, resolution, resolution)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rooms", type=int, default=20)
    parser.add_argument("--copies", type=int, default=100)
    parser.add_argument("--resolution", type=int, default=64)
    args = parser.parse_args()
    library = AssetLibrary()
    designer = DesignerGenerator(library)
    rng = np.random.default_rng(0)
    cases = []
    for i in range(args.rooms):
        room = ("bedroom", "livingroom")[i % 2]
        layout = Layout(designer.scene(room, 0, i), library.parts)
        cases.append((layout, room, rng.normal(0, 0.2, size=(args.copies, layout.n_objects, 2))))
    rasterize_shifted(cases[0][0], cases[0][1], cases[0][2][:2], args.resolution)

    t0 = time.perf_counter()
    for layout, room, shifts in cases:
        rasterize_shifted(layout, room, shifts, args.resolution)
    ours = args.rooms * args.copies / (time.perf_counter() - t0)

    n_ref = max(1, args.copies // 20)
    t0 = time.perf_counter()
    for layout, room, shifts in cases:
        for shift in shifts[:n_ref]:
            reference_raster(layout, room, shift, args.resolution)
    reference = args.rooms * n_ref / (time.perf_counter() - t0)

    same = np.mean([
        (rasterize_shifted(l, r, s[:1], args.resolution)[0] == reference_raster(l, r, s[0], args.resolution)).mean()
        for l, r, s in cases])
    print(f"rooms: {args.rooms} × {args.copies} perturbed copies at {args.resolution}²")
    print(f"rasterize_shifted (OpenCV):       {ours:9.0f} scenes/s   (target >= 2,000 on one core)")
    print(f"point-in-polygon reference:       {reference:9.0f} scenes/s")
    print(f"speed-up (ours / reference):      {ours / reference:9.1f}x")
    print(f"pixels equal to the reference:    {100 * same:9.2f} %")


if __name__ == "__main__":
    main()
