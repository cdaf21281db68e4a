"""Colour top-down pictures of scenes: floor and walls, every part in its category's
colour, the path of every drawer and door coloured by how far it opens, the room's doors
(their swing and clearance box) and windows (breaks in the wall), blocked ones in red, and
a legend."""

from __future__ import annotations

import io
import math
from pathlib import Path
from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Ellipse, Patch, Polygon, Wedge  # noqa: E402

import numpy as np  # noqa: E402

from haisor_bench.geometry import Layout, handle_point, kinematic_trials, openable  # noqa: E402
from haisor_bench.geometry.body import ADULT  # noqa: E402
from haisor_bench.geometry.manipulation import part_motion_world, part_world_frame  # noqa: E402
from haisor_bench.geometry.openings import clearance_prism, opening_states  # noqa: E402
from haisor_bench.scene.categories import CATEGORIES  # noqa: E402
from haisor_bench.scene.model import Scene  # noqa: E402
from haisor_bench.spatial import quat_to_matrix, rotate_xz  # noqa: E402

_PALETTE = plt.get_cmap("tab20").colors
CATEGORY_COLORS = {c: _PALETTE[(i * 7) % 20] for i, c in enumerate(CATEGORIES)}
PATH_COLORS = {"free": "#2e9d4a", "partial": "#e8a317", "blocked": "#d62728"}
OPENING_COLORS = {"door": "#6b4f2a", "window": "#4a90c8", "blocked": "#d62728"}


def _path_color(p: float | None) -> str:
    if p is None or p >= 0.95:
        return PATH_COLORS["free"]
    return PATH_COLORS["partial"] if p > 0 else PATH_COLORS["blocked"]


def draw_scene(ax, scene: Scene, parts_of, title: str | None = None, show_paths: bool = True,
               frame: bool = True, neutral: bool = False) -> None:
    """Draw one scene on matplotlib axes (x to the right, z down, as seen from above);
    ``frame=False`` leaves the axes' limits and labels to the caller (a house's rooms).
    ``neutral`` shows nothing measured (no paths, no blocked openings in red) and names the
    objects by category alone: the style a study's participants judge."""
    floor = scene.room.vertices
    ax.add_patch(Polygon(floor, closed=True, facecolor="#f4efe6", edgecolor="#3b3b3b", lw=3, zorder=0))
    layout = Layout(scene, parts_of)
    show_paths = show_paths and not neutral
    _draw_openings(ax, scene, layout, show_blocked=not neutral)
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
        name = obj.category if neutral else obj.id
        ax.text(x, z, name.replace("_", " "), fontsize=7 if neutral else 5.5, ha="center", va="center", zorder=10,
                color="#111111", clip_on=True)
    if frame:
        _frame(ax, floor.min(axis=0), floor.max(axis=0), title)


def _frame(ax, lo, hi, title: str | None) -> None:
    pad = 0.3
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(hi[1] + pad, lo[1] - pad)  # z grows downward, as seen from above
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.tick_params(labelsize=7)
    if title:
        ax.set_title(title, fontsize=9)


def _draw_openings(ax, scene: Scene, layout: Layout, show_blocked: bool = True) -> None:
    """Windows as breaks in the wall; doors as a break, the leaf opened square to the wall
    with the arc it swings through, and the clearance box in front. Blocked in red
    (``show_blocked``)."""
    states = (opening_states(layout, scene.room, scene.openings) if show_blocked
              else [_UNMEASURED] * len(scene.openings))
    for opening, state in zip(scene.openings, states):
        start, end, inward = opening.span(scene.room)
        ax.plot(*np.array([start, end]).T, color="white", lw=4.5, solid_capstyle="butt", zorder=1)
        color = OPENING_COLORS["blocked"] if state.blocked else OPENING_COLORS[opening.kind]
        if opening.kind == "window":
            for side in (-0.03, 0.03):
                ax.plot(*(np.array([start, end]) + side * inward).T, color=color, lw=1.0, zorder=1)
            continue
        footprint, _ = clearance_prism(opening, scene.room)
        ax.add_patch(Polygon(footprint, closed=True, fill=False, ls=":", lw=0.9, edgecolor=color, zorder=1.5))
        if opening.swing == "none":
            continue
        hinge, free = (start, end) if opening.hinge == "start" else (end, start)
        normal = inward if opening.swing == "in" else -inward
        leaf_end = hinge + opening.width * normal
        swing_color = OPENING_COLORS["blocked"] if state.swing_blocked else OPENING_COLORS["door"]
        ax.plot(*np.array([hinge, leaf_end]).T, color=swing_color, lw=1.6, zorder=9)
        a0 = math.degrees(math.atan2(*(free - hinge)[::-1]))
        a1 = math.degrees(math.atan2(*normal[::-1]))
        if (a1 - a0) % 360 > 180:
            a0, a1 = a1, a0
        ax.add_patch(Wedge(hinge, opening.width, a0, a1, fill=False, ls="-", lw=0.7, edgecolor=swing_color,
                           zorder=9))


_UNMEASURED = SimpleNamespace(blocked=False, swing_blocked=False)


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
    if any(s.openings for s in scenes):
        handles += [Line2D([], [], color=OPENING_COLORS["door"], lw=1.6, label="door, its swing"),
                    Line2D([], [], color=OPENING_COLORS["door"], ls=":", label="door clearance"),
                    Line2D([], [], color=OPENING_COLORS["window"], label="window"),
                    Line2D([], [], color=OPENING_COLORS["blocked"], label="blocked opening")]
    return handles


def render_scenes(scenes: list[Scene], parts_of, out: str | Path, titles: list[str] | None = None,
                  show_paths: bool = True) -> Path:
    """Scenes side by side (e.g. before and after) in one PNG with a shared legend."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(scenes_png(scenes, parts_of, titles, show_paths))
    return out


def scenes_png(scenes: list[Scene], parts_of, titles: list[str] | None = None, show_paths: bool = True) -> bytes:
    """The PNG bytes of :func:`render_scenes` (for a worker that hands its pictures back)."""
    n = len(scenes)
    width = 5.2 * n + 1.8
    fig, axes = plt.subplots(1, n, figsize=(width, 5.4), squeeze=False)
    for ax, scene, title in zip(axes[0], scenes, titles or [s.id for s in scenes]):
        draw_scene(ax, scene, parts_of, title, show_paths)
    fig.tight_layout(rect=(0, 0, 1 - 1.7 / width, 1))
    handles = _legend_handles(scenes)
    fig.legend(handles=handles, loc="center left", bbox_to_anchor=(1 - 1.7 / width, 0.5),
               fontsize=7, frameon=False)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=130)
    plt.close(fig)
    return buffer.getvalue()


def scene_extent(scene: Scene, parts_of) -> tuple[np.ndarray, np.ndarray]:
    """The (x, z) corners of the rectangle around the floor and every part, also those
    across a wall."""
    points = np.vstack([scene.room.vertices, *Layout(scene, parts_of).part_poly])
    return points.min(axis=0), points.max(axis=0)


def plain_png(scene: Scene, parts_of, lo, hi, pixels_per_metre: float) -> bytes:
    """The PNG bytes of one scene in the neutral style (``draw_scene(neutral=True)``), no
    axes or title, showing the rectangle ``lo``–``hi`` (x, z metres) at a fixed scale,
    so that pictures of several scenes framed alike can be compared; a 1 m bar sits at the
    lower left."""
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    dpi = 100
    width, depth = (hi - lo) * pixels_per_metre / dpi
    fig = plt.figure(figsize=(width, depth), dpi=dpi)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_axis_off()
    draw_scene(ax, scene, parts_of, frame=False, neutral=True)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(hi[1], lo[1])  # z grows downward, as seen from above
    x, z = lo[0] + 0.1, hi[1] - 0.1
    ax.plot([x, x + 1.0], [z, z], color="#202020", lw=2, solid_capstyle="butt", zorder=20)
    ax.text(x + 0.5, z - 0.04, "1 m", fontsize=7, ha="center", va="bottom", zorder=20)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    plt.close(fig)
    return buffer.getvalue()


TRACE_COLORS = {"stand": "#7f7f7f", "stance": "#1f77b4", "base": "#1f77b4", "hand": "#9467bd",
                "part": "#2e9d4a", "part_full": "#b0b0b0"}


def render_trace(scene: Scene, parts_of, part_index: int, trace: dict, p: float, reason: str,
                 out: str | Path) -> Path:
    """One manipulation trial from above: the room, the footprint where the humanoid
    stood and where it grasped, its base's and hand's paths while pulling, and the
    handle's path (full travel grey, the travel achieved in green) with the part drawn
    where it ended."""
    out = Path(out)
    layout = Layout(scene, parts_of)
    part = layout.parts[part_index]
    obj = scene.objects[int(layout.part_owner[part_index])]
    fig, ax = plt.subplots(figsize=(6.4, 6.4))
    draw_scene(ax, scene, parts_of, f"{obj.id} / {part.link} ({part.joint.type}): p = {p:.2f}, {reason}",
               show_paths=False)
    obj_rot, obj_pos, handle, _ = part_world_frame(layout, part_index)
    joint = part.joint
    sign = 1.0 if joint.opened >= joint.closed else -1.0

    def handle_at(travel):
        rot, t = part_motion_world(joint, joint.closed + sign * travel, obj_rot, obj_pos)
        return (rot @ handle + t)[[0, 2]]

    full = np.array([handle_at(t) for t in np.linspace(0.0, joint.travel, 40)])
    ax.plot(full[:, 0], full[:, 1], color=TRACE_COLORS["part_full"], lw=2.5, zorder=11)
    done = p * joint.travel
    if done > 0:
        achieved = np.array([handle_at(t) for t in np.linspace(0.0, done, 40)])
        ax.plot(achieved[:, 0], achieved[:, 1], color=TRACE_COLORS["part"], lw=2.5, zorder=12)
        center, extent, quat = part.box_at(joint.closed + sign * done)
        signs = np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).reshape(3, -1).T
        corners = center + (signs * extent / 2) @ quat_to_matrix(quat).T
        moved = (corners @ obj_rot.T + obj_pos)[:, [0, 2]]
        ax.add_patch(Polygon(moved[_hull(moved)], closed=True, fill=False, edgecolor=TRACE_COLORS["part"],
                             lw=1.2, zorder=12))
    ax.plot(*handle[[0, 2]], "o", color=TRACE_COLORS["part"], ms=4, zorder=13)
    for key in ("stand", "stance"):
        if key in trace:
            _footprint(ax, trace[key], TRACE_COLORS[key], ls=":" if key == "stand" else "-")
    base = np.asarray(trace.get("base", []), dtype=float).reshape(-1, 3)
    hand = np.asarray(trace.get("hand", []), dtype=float).reshape(-1, 2)
    if len(base):
        ax.plot(base[:, 0], base[:, 1], color=TRACE_COLORS["base"], lw=1.5, zorder=13)
        _footprint(ax, base[-1], TRACE_COLORS["base"], ls="--")
    if len(hand):
        ax.plot(hand[:, 0], hand[:, 1], color=TRACE_COLORS["hand"], lw=1.5, zorder=14)
    handles = [Line2D([], [], color=TRACE_COLORS["stand"], ls=":", label="footprint at the standing point"),
               Line2D([], [], color=TRACE_COLORS["stance"], label="footprint at the grasp (start, end dashed)"),
               Line2D([], [], color=TRACE_COLORS["base"], lw=1.5, label="base path"),
               Line2D([], [], color=TRACE_COLORS["hand"], lw=1.5, label="hand path"),
               Line2D([], [], color=TRACE_COLORS["part_full"], lw=2.5, label="handle path, full travel"),
               Line2D([], [], color=TRACE_COLORS["part"], lw=2.5, label="handle path, achieved")]
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=7,
              frameon=False)
    # Close in on the trial: what it touched and 1 m around, within the room's drawing.
    seen = [full, np.asarray(layout.part_poly[part_index]), base[:, :2], hand,
            *[np.asarray(trace[key][:2])[None] for key in ("stand", "stance") if key in trace]]
    seen = np.vstack([a for a in seen if len(a)])
    (x0, x1), (z1, z0) = ax.get_xlim(), ax.get_ylim()
    ax.set_xlim(max(x0, seen[:, 0].min() - 1.0), min(x1, seen[:, 0].max() + 1.0))
    ax.set_ylim(min(z1, seen[:, 1].max() + 1.0), max(z0, seen[:, 1].min() - 1.0))
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=130, bbox_inches="tight")
    plt.close(fig)
    return out


def _footprint(ax, pose, color: str, ls: str) -> None:
    """The person's elliptic footprint at (x, z, facing): narrow along the facing."""
    x, z, facing = (float(v) for v in pose)
    ax.add_patch(Ellipse((x, z), ADULT.depth, ADULT.width, angle=math.degrees(facing), fill=False,
                         edgecolor=color, lw=1.4, ls=ls, zorder=13))
    ax.arrow(x, z, 0.25 * math.cos(facing), 0.25 * math.sin(facing), color=color, width=0.01,
             head_width=0.06, zorder=13, length_includes_head=True)


WALKABLE_COLOR = "#7fd18b"
FRONT_COLORS = {"reached": "#2e9d4a", "unreached": "#d62728"}


def render_house(house, parts_of, out: str | Path, body=ADULT, sampling: str = "center",
                 title: str | None = None) -> Path:
    """A house from above (``draw_house``) as a PNG file."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(houses_png([house], parts_of, body, sampling, [title] if title else None))
    return out


def houses_png(houses: list, parts_of, body=ADULT, sampling: str = "center", titles: list[str] | None = None) -> bytes:
    """Houses side by side (e.g. before and after) in one PNG with a shared legend."""
    floors = np.vstack([room.room.vertices for room in houses[0].rooms])
    span = floors.max(axis=0) - floors.min(axis=0)
    panel = max(5.0, 0.75 * span[0] + 0.8)
    width = panel * len(houses) + 2.6
    fig, axes = plt.subplots(1, len(houses), figsize=(width, max(4.6, 0.75 * span[1] + 1.2)), squeeze=False)
    for k, (ax, house) in enumerate(zip(axes[0], houses)):
        draw_house(ax, house, parts_of, body, sampling, titles[k] if titles else None)
    handles = _legend_handles([house.room_scene(r.id) for house in houses for r in house.rooms])
    handles += [Patch(facecolor=WALKABLE_COLOR, alpha=0.5, label=f"walkable from the entrance ({body.name})"),
                Line2D([], [], ls="", marker="o", color=FRONT_COLORS["reached"], label="front reached"),
                Line2D([], [], ls="", marker="x", mew=2, color=FRONT_COLORS["unreached"], label="front unreached")]
    fig.tight_layout(rect=(0, 0, 1 - 2.4 / width, 1))
    fig.legend(handles=handles, loc="center left", bbox_to_anchor=(1 - 2.4 / width, 0.5), fontsize=7,
               frameon=False)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=130)
    plt.close(fig)
    return buffer.getvalue()


def draw_house(ax, house, parts_of, body=ADULT, sampling: str = "center", title: str | None = None) -> None:
    """A house from above: its rooms and their furniture, the doors (the entrance marked),
    the region walkable from the entrance for ``body`` (shaded) and every functional front,
    reached (green dot) or not (red cross)."""
    from haisor_bench.geometry import SceneGeometry
    from haisor_bench.geometry.house import house_reach

    scenes = {room.id: house.room_scene(room.id) for room in house.rooms}
    geometries = {r: SceneGeometry.from_scene(s, parts_of, sampling, body=body) for r, s in scenes.items()}
    reach = house_reach(house, geometries)
    floors = np.vstack([room.room.vertices for room in house.rooms])
    lo, hi = floors.min(axis=0), floors.max(axis=0)
    for room_id, scene in scenes.items():
        draw_scene(ax, scene, parts_of, show_paths=False, frame=False)
        grid = geometries[room_id].grid
        ax.add_collection(_cells(grid.points[0][reach.walkable[room_id][0]], grid.dx, grid.dz))
        corner = scene.room.vertices.min(axis=0)
        ax.text(corner[0] + 0.08, corner[1] + 0.08, f"{room_id.removeprefix(house.id + '-')} ({scene.room_type})",
                fontsize=7, ha="left", va="top", color="#555555", zorder=11, style="italic")
    for door in house.entrances():
        mid = (np.asarray(door.start) + np.asarray(door.end)) / 2
        ax.annotate("entrance", mid, fontsize=7, ha="center", color="#6b4f2a", zorder=12,
                    xytext=(0, -14 if mid[1] <= lo[1] + 1e-6 else 14), textcoords="offset points")
    for front in reach.fronts:
        x, z = front.point
        if front.reached >= 0.5:
            ax.plot(x, z, "o", ms=4, color=FRONT_COLORS["reached"], zorder=12)
        else:
            ax.plot(x, z, "x", ms=7, mew=2, color=FRONT_COLORS["unreached"], zorder=12)
    share = reach.entrance_reach
    _frame(ax, lo, hi, title or f"{house.id}: {body.name}, entrance reach "
                                f"{'n/a' if share is None else f'{share:.2f}'}")


def _cells(points: np.ndarray, dx: float, dz: float):
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Rectangle

    return PatchCollection([Rectangle((x - dx / 2, z - dz / 2), dx, dz) for x, z in points],
                           facecolor=WALKABLE_COLOR, edgecolor="none", alpha=0.35, zorder=0.5)
