"""Colour top-down pictures of scenes: floor and walls, every part in its category's
colour, the path of every drawer and door coloured by how far it opens, and a legend."""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch, Polygon, Wedge  # noqa: E402

import numpy as np  # noqa: E402

from haisor_bench.geometry import Layout, handle_point, kinematic_trials, openable  # noqa: E402
from haisor_bench.scene.categories import CATEGORIES  # noqa: E402
from haisor_bench.scene.model import Scene  # noqa: E402
from haisor_bench.spatial import rotate_xz  # noqa: E402

_PALETTE = plt.get_cmap("tab20").colors
CATEGORY_COLORS = {c: _PALETTE[(i * 7) % 20] for i, c in enumerate(CATEGORIES)}
PATH_COLORS = {"free": "#2e9d4a", "partial": "#e8a317", "blocked": "#d62728"}


def _path_color(p: float | None) -> str:
    if p is None or p >= 0.95:
        return PATH_COLORS["free"]
    return PATH_COLORS["partial"] if p > 0 else PATH_COLORS["blocked"]


def draw_scene(ax, scene: Scene, parts_of, title: str | None = None, show_paths: bool = True) -> None:
    """Draw one scene on matplotlib axes (x to the right, z down, as seen from above)."""
    floor = scene.room.vertices
    ax.add_patch(Polygon(floor, closed=True, facecolor="#f4efe6", edgecolor="#3b3b3b", lw=3, zorder=0))
    layout = Layout(scene, parts_of)
    trials = {t.part_index: t.p for t in kinematic_trials(layout)} if show_paths else {}
    for k, part in enumerate(layout.parts):
        i = int(layout.part_owner[k])
        color = CATEGORY_COLORS[scene.objects[i].category]
        movable = part.joint is not None
        ax.add_patch(Polygon(layout.part_poly[k], closed=True, facecolor=color,
                             edgecolor="#202020" if not movable else "#505050",
                             lw=0.6 if not movable else 0.9, alpha=0.9,
                             hatch="////" if movable else None, zorder=2 + layout.part_y[k, 1] / 3))
        if show_paths and openable(part):
            _draw_path(ax, layout, k, trials.get(k))
    for i, obj in enumerate(scene.objects):
        x, _, z = obj.position
        ax.text(x, z, obj.id.replace("_", " "), fontsize=5.5, ha="center", va="center", zorder=10,
                color="#111111")
    lo, hi = floor.min(axis=0), floor.max(axis=0)
    pad = 0.3
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(hi[1] + pad, lo[1] - pad)  # z grows downward, as seen from above
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.tick_params(labelsize=7)
    if title:
        ax.set_title(title, fontsize=9)


def _draw_path(ax, layout: Layout, k: int, p: float | None) -> None:
    """A drawer's travel as the box it sweeps, a door's as the sector its far edge
    sweeps about the hinge."""
    part = layout.parts[k]
    joint = part.joint
    i = int(layout.part_owner[k])
    yaw, pos = layout.obj_yaw[i], layout.obj_pos[i]
    color = _path_color(p)

    def world(points_xz):
        return rotate_xz(np.asarray(points_xz), yaw) + pos[[0, 2]]

    if joint.type == "slider":
        c, e = np.asarray(part.center), np.asarray(part.extent)
        rot, t = joint.motion(joint.opened)
        shift = t[[0, 2]]
        local = np.array([[-e[0], -e[2]], [e[0], -e[2]], [e[0], e[2]], [-e[0], e[2]]]) / 2
        local = rotate_xz(local, part.yaw) + c[[0, 2]]
        swept = np.vstack([local, local + shift])
        hull = swept[_hull(swept)]
        ax.add_patch(Polygon(world(hull), closed=True, fill=False, ls="--", lw=1.0, edgecolor=color,
                             zorder=8))
    elif abs(joint.direction[1]) > 0.7:
        hinge = np.asarray(joint.origin)
        handle = handle_point(part)
        r = float(np.hypot(*(handle - hinge)[[0, 2]]))
        start = world([(handle - hinge)[[0, 2]] + hinge[[0, 2]]])[0] - world([hinge[[0, 2]]])[0]
        center = world([hinge[[0, 2]]])[0]
        a0 = math.degrees(math.atan2(start[1], start[0]))
        # In (x, z) coordinates a turn about +y by θ turns the direction angle by −θ·sign.
        sweep = -math.degrees(joint.opened - joint.closed) * math.copysign(1.0, joint.direction[1])
        theta1, theta2 = sorted((a0, a0 + sweep))
        ax.add_patch(Wedge(center, r, theta1, theta2, fill=False, ls="--", lw=1.0, edgecolor=color,
                           zorder=8))


def _hull(points: np.ndarray) -> list[int]:
    from scipy.spatial import ConvexHull

    return list(ConvexHull(points).vertices)


def _legend_handles(scenes) -> list:
    present = sorted({o.category for s in scenes for o in s.objects}, key=CATEGORIES.index)
    handles = [Patch(facecolor=CATEGORY_COLORS[c], edgecolor="#202020", label=c.replace("_", " "))
               for c in present]
    handles += [Patch(facecolor="white", edgecolor="#505050", hatch="////", label="movable part")]
    handles += [Line2D([], [], color=PATH_COLORS[k], ls="--", label=f"path: {k}")
                for k in ("free", "partial", "blocked")]
    return handles


def render_scenes(scenes: list[Scene], parts_of, out: str | Path, titles: list[str] | None = None,
                  show_paths: bool = True) -> Path:
    """Scenes side by side (e.g. before and after) in one PNG with a shared legend."""
    out = Path(out)
    n = len(scenes)
    width = 5.2 * n + 1.8
    fig, axes = plt.subplots(1, n, figsize=(width, 5.4), squeeze=False)
    for ax, scene, title in zip(axes[0], scenes, titles or [s.id for s in scenes]):
        draw_scene(ax, scene, parts_of, title, show_paths)
    fig.tight_layout(rect=(0, 0, 1 - 1.7 / width, 1))
    handles = _legend_handles(scenes)
    fig.legend(handles=handles, loc="center left", bbox_to_anchor=(1 - 1.7 / width, 0.5),
               fontsize=7, frameon=False)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out
