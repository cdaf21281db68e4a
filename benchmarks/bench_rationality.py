"""Speed of batched rationality scoring, as tree search uses it.

Scores layouts of designer rooms (rasterize at 64², then ResNet-18 in batches) with the
shipped regressor's inference paths (batch norm folded into the convolutions,
channels-last memory; float32 for metrics, bfloat16 for search) and, as the reference
measured in the same run, with the same network as trained (batch norm separate, default
memory layout, float32). Prints scenes per second of each, the ratios, and how far the
scores differ (target: 1,000 scenes/s on 2 cores).

    python -m benchmarks.bench_rationality [--scenes 2048] [--threads 2]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch

from haisor_bench.assets import AssetLibrary
from haisor_bench.generators import DesignerGenerator
from haisor_bench.geometry import Layout
from haisor_bench.metrics.rationality import BATCH, Rationality, RationalityRegressor, native_bfloat16
from haisor_bench.metrics.resnet import ResNet18
from haisor_bench.raster import N_CHANNELS, rasterize_layout


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=int, default=2048)
    parser.add_argument("--rooms", type=int, default=32, help="distinct designer rooms the scenes cycle through")
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    library = AssetLibrary()
    designer = DesignerGenerator(library)
    regressor = Rationality("B").regressor("bedroom")
    rooms = [Layout(designer.scene("bedroom", 7, i), library.parts) for i in range(args.rooms)]
    layouts = [rooms[k % len(rooms)] for k in range(args.scenes)]
    res = regressor.config.resolution

    # The network as it was trained: batch norm unfolded, NCHW.
    reference = ResNet18(N_CHANNELS, regressor.config.width).eval()
    path = Rationality("B").paths(["bedroom"])["bedroom"]
    state = torch.load(path, map_location="cpu", weights_only=True)["state_dict"]
    reference.load_state_dict({k: v.float() for k, v in state.items()})

    @torch.inference_mode()
    def reference_scores(batch_layouts):
        out = []
        for start in range(0, len(batch_layouts), BATCH):
            rasters = np.stack([rasterize_layout(lay, "bedroom", res) for lay in batch_layouts[start:start + BATCH]])
            out.append(torch.sigmoid(reference(torch.from_numpy(rasters).float() / 255)).numpy())
        return np.concatenate(out)

    fast = RationalityRegressor(regressor.model, regressor.config, "bedroom", "B", bfloat16=True)
    timings, scores = {}, {}
    for name, score in (("reference", reference_scores), ("float32", regressor.score_layouts),
                        ("bfloat16", fast.score_layouts)):
        score(layouts[:BATCH])  # warm-up
        t0 = time.perf_counter()
        scores[name] = score(layouts)
        timings[name] = time.perf_counter() - t0
    t0 = time.perf_counter()
    for layout in layouts[:BATCH]:
        rasterize_layout(layout, "bedroom", res)
    t_raster = (time.perf_counter() - t0) / BATCH * len(layouts)

    print(f"scenes: {args.scenes} bedroom layouts at {res}², batches of {BATCH}, {args.threads} threads, "
          f"native bfloat16: {native_bfloat16()}")
    print(f"as trained (reference):         {args.scenes / timings['reference']:6.0f} scenes/s")
    for name, use in (("float32", "metrics"), ("bfloat16", "search")):
        print(f"shipped {name:8s} ({use:7s}):    {args.scenes / timings[name]:6.0f} scenes/s   "
              f"ratio {timings['reference'] / timings[name]:.2f}x, largest score difference "
              f"{np.abs(scores[name] - scores['reference']).max():.1e}   (target >= 1000 scenes/s)")
    print(f"rasterizing is {t_raster / timings['bfloat16']:.0%} of the bfloat16 path's time")

if __name__ == "__main__":
    main()
