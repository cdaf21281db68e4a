"""Speed of batched rationality scoring, as tree search uses it.

Scores layouts of designer rooms (rasterize at 64², then ResNet-18 in batches) with the
shipped regressor's inference (batch norm folded, fixed-point sums that are the same bits on
every processor: ``ExactResNet18``) and, as references measured in the same run, with the
same network as trained (batch norm separate, float32) and folded in float32 with
channels-last memory (the fastest inference, whose last bits depend on the processor's
kernels). Prints scenes per second of each, the ratios, and how far the scores differ
(target: 1,000 scenes/s on 2 cores).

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
from haisor_bench.metrics.rationality import BATCH, Rationality
from haisor_bench.metrics.resnet import ResNet18, fold_batchnorm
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

    folded = fold_batchnorm(ResNet18(N_CHANNELS, regressor.config.width))
    folded.load_state_dict(regressor.model.state_dict())
    folded = folded.to(memory_format=torch.channels_last)

    def float_scores(network, memory_format):
        @torch.inference_mode()
        def score(batch_layouts):
            out = []
            for start in range(0, len(batch_layouts), BATCH):
                rasters = np.stack([rasterize_layout(lay, "bedroom", res)
                                    for lay in batch_layouts[start:start + BATCH]])
                x = (torch.from_numpy(rasters).float() / 255).contiguous(memory_format=memory_format)
                out.append(torch.sigmoid(network(x)).numpy())
            return np.concatenate(out)
        return score

    timings, scores = {}, {}
    for name, score in (("reference", float_scores(reference, torch.contiguous_format)),
                        ("float32", float_scores(folded, torch.channels_last)),
                        ("exact", regressor.score_layouts)):
        score(layouts[:BATCH])  # warm-up
        t0 = time.perf_counter()
        scores[name] = score(layouts)
        timings[name] = time.perf_counter() - t0
    t0 = time.perf_counter()
    for layout in layouts[:BATCH]:
        rasterize_layout(layout, "bedroom", res)
    t_raster = (time.perf_counter() - t0) / BATCH * len(layouts)

    print(f"scenes: {args.scenes} bedroom layouts at {res}², batches of {BATCH}, {args.threads} threads")
    print(f"as trained (reference):            {args.scenes / timings['reference']:6.0f} scenes/s")
    for name, what in (("float32", "folded float32"), ("exact", "shipped, exact")):
        print(f"{what:16s}:                 {args.scenes / timings[name]:6.0f} scenes/s   "
              f"ratio {timings['reference'] / timings[name]:.2f}x, largest score difference "
              f"{np.abs(scores[name] - scores['reference']).max():.1e}   (target >= 1000 scenes/s)")
    print(f"exact against folded float32: {timings['float32'] / timings['exact']:.2f}x")
    print(f"rasterizing is {t_raster / timings['exact']:.0%} of the shipped path's time")

if __name__ == "__main__":
    main()
