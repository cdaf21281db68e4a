"""Loading one PartNet-Mobility model into parts in the object's canonical frame.

The data set's layout (one folder per model):

- ``mobility.urdf``: root link ``base``, fixed to the body by the data set's root joint
  (rpy ``π/2 0 -π/2``, which turns the y-up mesh frame into SAPIEN's z-up frame);
  revolute / continuous / prismatic joints, each child's visuals offset by the joint origin.
- ``mobility_v2.json``: one entry per link (``link_{id}``): ``joint`` hinge / slider /
  free / heavy / static, ``jointData.axis.origin/direction`` in the mesh frame,
  ``limit.a/b`` (degrees for hinges, mesh units for sliders) and ``noLimit``.
- ``meta.json`` (``model_cat``), ``semantics.txt``, ``bounding_box.json``,
  ``result.json`` and ``textured_objs/*.obj``.

The canonical frame is y-up with the front facing +z and the origin at the centre of the
model's bottom face (closed state), as objects are placed in scenes.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from haisor_bench.assets.mesh import Mesh, read_obj
from haisor_bench.assets.obb import fit_yaw_box
from haisor_bench.assets.urdf import Transform, Urdf, parse_urdf
from haisor_bench.errors import AssetError
from haisor_bench.scene.model import Joint, Part
from haisor_bench.spatial import rotate_xz, rpy_matrix, yaw_matrix

# The data set's fixed joint between ``base`` and the body: mesh frame → URDF base frame.
DATASET_ROOT_RPY = (1.570796326794897, 0.0, -1.570796326794897)
DATASET_ROOT = Transform(rpy_matrix(*DATASET_ROOT_RPY), np.zeros(3))

MOVABLE_ANNOTATIONS = {"hinge": "hinge", "slider": "slider", "slider+": "slider"}
URDF_MOVABLE = {"revolute": "hinge", "continuous": "hinge", "prismatic": "slider"}

# Front directions in the mesh frame and the yaw that turns each onto +z.
FRONT_YAW = {"+z": 0.0, "+x": -math.pi / 2, "-z": math.pi, "-x": math.pi / 2}
FRONT_VECTORS = {"+z": (0.0, 1.0), "+x": (1.0, 0.0), "-z": (0.0, -1.0), "-x": (-1.0, 0.0)}
DATASET_FRONT = "+z"  # PartNet-Mobility models face +z in their mesh frame
# Limits closer than this (rad, m) are the same; a joint with less travel does not move.
LIMIT_AGREEMENT = {"hinge": math.radians(0.5), "slider": 1e-3}


@dataclass(frozen=True)
class AssetModel:
    """A furniture model with its parts in the canonical frame.

    Attributes:
        id: the model's folder name.
        model_cat: the data set's category (``meta.json``).
        category: our category, or None when the library has no mapping for it.
        size: full extents (x, y, z) of the closed model in the canonical frame.
        front: the mesh-frame direction the front faces ("+z", "-x", ...).
        front_source: "parts" when found from the movable parts, else "convention".
        mesh_to_canonical: takes mesh-frame points into the canonical frame.
        parts: one part per link with geometry.
        warnings: one line per flaw of the files the loader worked around, naming the
            file and what it assumed (reversed limits swapped, a joint without travel
            taken as fixed, ...).
    """

    id: str
    path: Path
    model_cat: str
    category: str | None
    size: tuple[float, float, float]
    front: str
    front_source: str
    mesh_to_canonical: Transform
    parts: tuple[Part, ...]
    warnings: tuple[str, ...] = ()

    @property
    def n_movable(self) -> int:
        return sum(p.movable for p in self.parts)

    def scaled(self, size) -> tuple[Part, ...]:
        """The parts of this model stretched to an object of ``size`` (x, y, z)."""
        s = np.asarray(size, float) / np.asarray(self.size, float)
        return tuple(scale_part(p, s) for p in self.parts)


def read_model_files(model_dir: str | Path) -> tuple[Urdf, dict[str, list[Mesh]]]:
    """A PartNet-Mobility model folder's URDF and every link's visual meshes at rest, in the
    mesh frame (``link_visual_meshes``): its files, read once for both the model and physics."""
    urdf_path = Path(model_dir) / "mobility.urdf"
    if not urdf_path.is_file():
        raise AssetError(f"{model_dir}: no mobility.urdf (not a PartNet-Mobility model folder)")
    urdf = parse_urdf(urdf_path)
    return urdf, link_visual_meshes(urdf, urdf_path)


def load_partnet_model(model_dir: str | Path, category: str | None = None,
                       files: tuple[Urdf, dict[str, list[Mesh]]] | None = None) -> AssetModel:
    """Read a PartNet-Mobility model folder.

    Args:
        model_dir: the folder holding ``mobility.urdf``.
        category: our category when the caller already knows it (the library decides it
            from ``meta.json`` and the size); stored as given.
        files: the folder's ``read_model_files``, when the caller has read them already.
    Raises:
        AssetError: when the folder does not follow the data set's format.
    """
    model_dir = Path(model_dir)
    urdf_path = model_dir / "mobility.urdf"
    urdf, meshes = files or read_model_files(model_dir)
    annotations = _read_annotations(model_dir / "mobility_v2.json")
    meta = read_json(model_dir / "meta.json", default={})

    frames = mesh_frames(urdf)
    links = []  # (name, entry, joint, closed-state vertices in the mesh frame)
    warnings: list[str] = []
    for name, mesh in merged_link_meshes(meshes).items():
        entry = annotations.get(name, {})
        joint = _mesh_joint(urdf, name, entry, frames, urdf_path, warnings)
        links.append((name, entry, joint, rest_to_closed(joint, mesh.vertices)))
    if not links:
        raise AssetError(f"{urdf_path}: no link has mesh geometry")
    whole = np.concatenate([v for *_, v in links])
    across = float(np.ptp(whole, axis=0).max())
    for name, _, joint, _ in links:
        travel = joint.limit[1] - joint.limit[0] if joint is not None else 0.0
        if joint is not None and joint.type == "slider" and travel > across:
            raise AssetError(f"{urdf_path}: joint {urdf.joints[name].name!r} slides {travel:.4g} m, further than "
                             f"the whole model is across ({across:.3g} m): not a drawer's travel")

    front, front_source = determine_front([(j, v) for _, _, j, v in links])
    rotation = yaw_matrix(FRONT_YAW[front])
    rotated = np.concatenate([v for *_, v in links]) @ rotation.T
    lo, hi = rotated.min(axis=0), rotated.max(axis=0)
    offset = np.array([(lo[0] + hi[0]) / 2, lo[1], (lo[2] + hi[2]) / 2])
    to_canonical = Transform(rotation, -offset)

    parts = []
    for name, entry, joint, vertices in links:
        center, extent, yaw = fit_yaw_box(to_canonical.apply(vertices))
        if joint is not None:
            joint = Joint(
                type=joint.type,
                origin=_vec(to_canonical.apply(np.asarray(joint.origin))),
                direction=_vec(rotation @ np.asarray(joint.direction)),
                limit=joint.limit, closed=joint.closed, continuous=joint.continuous,
            )
        parts.append(Part(name=entry.get("name") or name, link=name, center=_vec(center),
                          extent=_vec(extent), yaw=yaw, joint=joint))
    return AssetModel(
        id=model_dir.name, path=model_dir, model_cat=str(meta.get("model_cat", "")),
        category=category, size=_vec(hi - lo), front=front,
        front_source=front_source, mesh_to_canonical=to_canonical, parts=tuple(parts), warnings=tuple(warnings),
    )


def mesh_frames(urdf: Urdf) -> dict[str, Transform]:
    """Every link frame at rest, in the mesh frame (the data set's root rotation undone)."""
    mesh_from_base = Transform(DATASET_ROOT.rotation.T, np.zeros(3))
    return {name: mesh_from_base @ t for name, t in urdf.link_frames().items()}


def link_visual_meshes(urdf: Urdf, urdf_path: Path) -> dict[str, list[Mesh]]:
    """Every visual mesh of every link, at rest, in the mesh frame."""
    frames = mesh_frames(urdf)
    out = {}
    for name, visuals in urdf.links.items():
        meshes = []
        for vis in visuals:
            if not vis.mesh.is_file():
                raise AssetError(f"{urdf_path}: link {name!r}: missing mesh {vis.mesh.name}")
            mesh = read_obj(vis.mesh)
            if len(mesh.vertices):
                meshes.append(Mesh(frames[name].apply(vis.origin.apply(mesh.vertices * vis.scale)), mesh.faces))
        if meshes:
            out[name] = meshes
    return out


def merged_link_meshes(link_meshes: dict[str, list[Mesh]]) -> dict[str, Mesh]:
    """``link_visual_meshes`` as one mesh per link."""
    out = {}
    for name, meshes in link_meshes.items():
        offsets = np.cumsum([0] + [len(m.vertices) for m in meshes[:-1]])
        out[name] = Mesh(np.concatenate([m.vertices for m in meshes]),
                         np.concatenate([m.faces + o for m, o in zip(meshes, offsets)]))
    return out


def rest_to_closed(joint: Joint | None, vertices: np.ndarray) -> np.ndarray:
    """Move a link's rest-pose vertices to its closed state (they differ only when the
    rest pose lies outside the joint limits)."""
    if joint is None or joint.closed == 0.0:
        return vertices
    rot, t = joint.motion(0.0)  # closed → rest; invert it
    return (vertices - t) @ rot


def canonical_mesh(model: AssetModel) -> Mesh:
    """All of a model's visual triangles in its canonical frame, closed state."""
    urdf_path = model.path / "mobility.urdf"
    joints = {p.link: p.joint for p in model.parts}
    vertices, faces, offset = [], [], 0
    for link, mesh in merged_link_meshes(link_visual_meshes(parse_urdf(urdf_path), urdf_path)).items():
        v = rest_to_closed(joints.get(link), model.mesh_to_canonical.apply(mesh.vertices))
        vertices.append(v)
        faces.append(mesh.faces + offset)
        offset += len(v)
    return Mesh(np.concatenate(vertices), np.concatenate(faces))


def read_json(path: Path, default=None):
    """A model's JSON file; ``default`` when it is absent. A file that is not JSON, or not of
    ``default``'s type (an object, a list), is an ``AssetError`` naming it."""
    if not path.is_file():
        if default is not None:
            return default
        raise AssetError(f"{path}: missing")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError, RecursionError) as exc:
        raise AssetError(f"{path}: cannot read JSON: {type(exc).__name__}: {exc}") from None
    if default is not None and not isinstance(data, type(default)):
        kind = "a JSON object" if isinstance(default, dict) else "a JSON list"
        raise AssetError(f"{path}: expected {kind}, not {type(data).__name__}")
    return data


def _read_annotations(path: Path) -> dict[str, dict]:
    """mobility_v2.json entries keyed by link name."""
    entries = read_json(path, default=[])
    return {f"link_{e['id']}": e for e in entries if isinstance(e, dict) and "id" in e}


def _mesh_joint(urdf: Urdf, link: str, entry: dict, frames, urdf_path: Path, warnings: list[str]) -> Joint | None:
    """The link's joint in the mesh frame, or None when the link does not move.

    A link moves when its URDF joint is revolute / continuous / prismatic; an annotation
    that calls it something else than that joint's hinge or slider is an ``AssetError``
    (the part is not made static behind the user's back). Limits come from the URDF
    (radians / metres); the annotation's degrees are used only where the URDF has none.
    What the files leave to assume is appended to ``warnings``: limits given upper first
    (swapped), limits that disagree with the annotation's (the URDF's used, as in
    physics), and a joint without travel (a fixed part).
    """
    ujoint = urdf.joints.get(link)
    if ujoint is None or ujoint.type not in URDF_MOVABLE:
        return None
    kind = URDF_MOVABLE[ujoint.type]
    annotated = entry.get("joint")
    annotations = urdf_path.parent / "mobility_v2.json"
    if annotated is not None and MOVABLE_ANNOTATIONS.get(annotated) != kind:
        raise AssetError(f"{annotations}: link {link!r} is annotated {annotated!r}, but "
                         f"its URDF joint {ujoint.name!r} is {ujoint.type}")
    frame = frames[link]
    direction = frame.rotation @ ujoint.axis
    norm = np.linalg.norm(direction)
    if norm < 1e-9:
        raise AssetError(f"{urdf_path}: joint {ujoint.name!r} has a zero axis")
    direction = direction / norm
    origin = frame.translation
    limit_data = entry.get("jointData") or {}
    limit_data = limit_data.get("limit") if isinstance(limit_data, dict) else None
    limit_data = limit_data if isinstance(limit_data, dict) else {}
    continuous = ujoint.type == "continuous" or bool(limit_data.get("noLimit", False))
    unit = "rad" if kind == "hinge" else "m"
    annotated_limit = None
    if "a" in limit_data and "b" in limit_data:
        try:
            a, b = float(limit_data["a"]), float(limit_data["b"])
        except (TypeError, ValueError):
            raise AssetError(f"{annotations}: link {link!r}: limit "
                             f"{limit_data['a']!r}..{limit_data['b']!r} is not two numbers") from None
        if not (math.isfinite(a) and math.isfinite(b)):
            raise AssetError(f"{annotations}: link {link!r}: limit is not finite")
        annotated_limit = (math.radians(a), math.radians(b)) if kind == "hinge" else (a, b)
    if kind == "hinge" and continuous:
        lo, hi = 0.0, 2 * math.pi
    elif ujoint.lower is not None and ujoint.upper is not None:
        lo, hi = ujoint.lower, ujoint.upper
        if lo > hi:
            warnings.append(f"{urdf_path}: joint {ujoint.name!r} gives its limits upper first "
                            f"({lo:.4g} > {hi:.4g} {unit}): swapped")
    elif annotated_limit is not None:
        lo, hi = annotated_limit
    else:
        raise AssetError(f"{urdf_path}: joint {ujoint.name!r} has no limits")
    lo, hi = min(lo, hi), max(lo, hi)
    if hi - lo < LIMIT_AGREEMENT[kind]:
        warnings.append(f"{urdf_path}: joint {ujoint.name!r} has no travel ({lo:.4g}..{hi:.4g} {unit}): "
                        "taken as a fixed part")
        return None
    if (annotated_limit is not None and not continuous and ujoint.lower is not None and ujoint.upper is not None
            and not np.allclose(sorted(annotated_limit), (lo, hi), atol=LIMIT_AGREEMENT[kind])):
        a, b = sorted(annotated_limit)
        warnings.append(f"{urdf_path}: joint {ujoint.name!r} moves {lo:.4g}..{hi:.4g} {unit}, "
                        f"{annotations.name} says {a:.4g}..{b:.4g}: the URDF's limits used")
    closed = min(max(0.0, lo), hi)
    return Joint(type=kind, origin=_vec(origin), direction=_vec(direction),
                 limit=(float(lo), float(hi)), closed=closed, continuous=continuous)


def opening_direction(joint: Joint, vertices: np.ndarray) -> np.ndarray:
    """Unit direction in which the part starts to move when opened, taken at the point
    that moves fastest: the slider's direction, or for a hinge the tangent of the arc at
    the part's edge farthest from the axis (a door's free edge)."""
    sign = 1.0 if joint.opened >= joint.closed else -1.0
    d = np.asarray(joint.direction) * sign
    if joint.type == "slider":
        return d
    rel = vertices - np.asarray(joint.origin)
    radial = rel - np.outer(rel @ np.asarray(joint.direction), joint.direction)
    far = radial[np.argmax(np.linalg.norm(radial, axis=1))]
    v = np.cross(d, far)
    n = np.linalg.norm(v)
    return v / n if n > 1e-9 else v


def determine_front(links) -> tuple[str, str]:
    """Front of a model from its openable parts: drawers slide out of the front and doors
    swing toward it. Each openable part whose opening is mostly horizontal votes with its
    horizontal opening direction; with no clear vote the data set's convention (+z) holds.

    Args:
        links: (joint or None, closed-state vertices in the mesh frame) per link.
    Returns:
        (front label in the mesh frame, "parts" or "convention").
    """
    vote = np.zeros(2)
    for joint, vertices in links:
        if joint is None or joint.continuous or joint.travel <= 0:
            continue
        direction = opening_direction(joint, vertices)
        horizontal = direction[[0, 2]]
        if np.linalg.norm(horizontal) >= 0.5:
            vote += horizontal / np.linalg.norm(horizontal)
    if np.linalg.norm(vote) < 0.5:
        return DATASET_FRONT, "convention"
    label = max(FRONT_VECTORS, key=lambda k: float(np.dot(vote, FRONT_VECTORS[k])))
    return label, "parts"


def scale_part(part: Part, s: np.ndarray) -> Part:
    """Stretch a part by per-axis factors ``s`` of the object frame.

    An axis-aligned box stays exact. A box at another yaw becomes a parallelogram under
    unequal x/z factors; it is replaced by the smallest box at the stretched yaw that
    contains it.
    """
    sx, sy, sz = s
    center = _vec(np.asarray(part.center) * s)
    w, h, d = part.extent
    yaw = part.yaw
    if yaw == 0.0 or math.isclose(sx, sz, rel_tol=1e-9):
        extent = (float(w * sx), float(h * sy), float(d * sz))
    else:
        corners = np.array([[-w, -d], [w, -d], [w, d], [-w, d]]) / 2.0
        stretched = rotate_xz(corners, yaw) * [sx, sz]
        yaw = math.atan2(math.sin(yaw) * sz, math.cos(yaw) * sx)
        local = rotate_xz(stretched, -yaw)
        span = local.max(axis=0) - local.min(axis=0)
        extent = (float(span[0]), float(h * sy), float(span[1]))
    joint = part.joint
    if joint is not None:
        stretched_dir = np.asarray(joint.direction) * s
        stretch = float(np.linalg.norm(stretched_dir))
        factor = stretch if joint.type == "slider" else 1.0
        joint = Joint(
            type=joint.type,
            origin=_vec(np.asarray(joint.origin) * s),
            direction=_vec(stretched_dir / stretch),
            limit=(joint.limit[0] * factor, joint.limit[1] * factor),
            closed=joint.closed * factor, continuous=joint.continuous,
        )
    return Part(name=part.name, link=part.link, center=center, extent=extent, yaw=yaw, joint=joint)


def _vec(values) -> tuple[float, ...]:
    return tuple(float(v) + 0.0 for v in values)  # + 0.0 turns -0.0 into 0.0
