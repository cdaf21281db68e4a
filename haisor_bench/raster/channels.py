"""The 22-channel top-down raster (paper §7.3): a floor channel, a layout channel (inside
any furniture part) and one channel per category, 255 inside and 0 outside.

The room's bounding-box centre is the image centre and every room type has a fixed metric
window (half-extent 3.1 m for bedrooms and 6.2 m for living rooms, as ATISS renders
3D-FRONT), so pixels mean the same distance in every image of a type. x runs along the
columns and z along the rows (top-down view, z downward). Polygons are filled with OpenCV
at 1/16-pixel precision from the parts' footprints.
"""

from __future__ import annotations

import cv2
import numpy as np

from haisor_bench.assets import AssetLibrary
from haisor_bench.geometry.layout import Layout
from haisor_bench.scene.categories import CATEGORIES
from haisor_bench.scene.model import Scene

N_CHANNELS = 2 + len(CATEGORIES)
FLOOR, LAYOUT = 0, 1
WINDOW_HALF_EXTENT = {"bedroom": 3.1, "livingroom": 6.2}  # metres
_SHIFT = 4  # fixed-point bits of cv2.fillPoly


def pixel_transform(floor: np.ndarray, room_type: str, resolution: int) -> tuple[np.ndarray, float]:
    """(centre (x, z), pixels per metre) of the image of a room."""
    lo, hi = floor.min(axis=0), floor.max(axis=0)
    return (lo + hi) / 2, resolution / (2 * WINDOW_HALF_EXTENT[room_type])


def rasterize(scene: Scene, resolution: int = 64, parts_of=None) -> np.ndarray:
    """(2 + C, R, R) uint8 raster of a scene; ``parts_of`` gives an object's parts
    (default: the bundled library's, ``AssetLibrary.parts``)."""
    return rasterize_layout(Layout(scene, parts_of or AssetLibrary.bundled().parts), scene.room_type, resolution)


def rasterize_layout(layout: Layout, room_type: str, resolution: int = 64) -> np.ndarray:
    return rasterize_polygons(layout.floor, layout.part_poly,
                              layout.obj_category[layout.part_owner], room_type, resolution)


def rasterize_polygons(floor: np.ndarray, part_poly: np.ndarray, part_category: np.ndarray,
                       room_type: str, resolution: int = 64, out: np.ndarray | None = None) -> np.ndarray:
    """The raster from world-frame footprints: ``floor`` (V, 2), ``part_poly`` (P, 4, 2) and
    the category index of each part (P,). Writes into ``out`` when given."""
    center, scale = pixel_transform(floor, room_type, resolution)
    if out is None:
        out = np.zeros((N_CHANNELS, resolution, resolution), dtype=np.uint8)
    else:
        out[:] = 0
    offset = resolution / 2 - 0.5  # pixel centres at integer coordinates
    fixed = 1 << _SHIFT

    def to_pixels(points):
        return np.round(((points - center) * scale + offset) * fixed).astype(np.int32)

    cv2.fillPoly(out[FLOOR], [to_pixels(floor)], 255, lineType=cv2.LINE_8, shift=_SHIFT)
    # One call per part: fillPoly given several polygons fills by parity, so overlapping
    # parts would cancel out.
    for poly, c in zip(to_pixels(part_poly), part_category):
        cv2.fillConvexPoly(out[LAYOUT], poly, 255, lineType=cv2.LINE_8, shift=_SHIFT)
        cv2.fillConvexPoly(out[2 + int(c)], poly, 255, lineType=cv2.LINE_8, shift=_SHIFT)
    return out


def rasterize_shifted(layout: Layout, room_type: str, shifts: np.ndarray,
                      resolution: int = 64) -> np.ndarray:
    """(B, 2 + C, R, R) rasters of B copies of a layout whose objects are moved by
    ``shifts`` (B, N, 2) metres in (x, z): the batch a perturbation dataset needs."""
    batch = np.zeros((len(shifts), N_CHANNELS, resolution, resolution), dtype=np.uint8)
    categories = layout.obj_category[layout.part_owner]
    for b, shift in enumerate(shifts):
        polys = layout.part_poly + shift[layout.part_owner][:, None, :]
        rasterize_polygons(layout.floor, polys, categories, room_type, resolution, out=batch[b])
    return batch
