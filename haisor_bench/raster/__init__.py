"""Top-down images of scenes: the 22-channel rasters the rationality regressors read, and
colour pictures for people."""

from haisor_bench.raster.channels import (
    FLOOR, LAYOUT, N_CHANNELS, WINDOW_HALF_EXTENT, pixel_transform, rasterize, rasterize_layout,
    rasterize_polygons, rasterize_shifted,
)
from haisor_bench.raster.render import plain_png, render_scenes, render_trace, scene_extent, scenes_png

__all__ = [
    "FLOOR", "LAYOUT", "N_CHANNELS", "WINDOW_HALF_EXTENT", "pixel_transform", "rasterize",
    "rasterize_layout", "rasterize_polygons", "rasterize_shifted", "plain_png", "render_scenes", "render_trace",
    "scene_extent", "scenes_png",
]
