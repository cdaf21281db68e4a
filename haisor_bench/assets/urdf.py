"""The subset of URDF that PartNet-Mobility uses: links with mesh visuals, and fixed,
revolute, continuous and prismatic joints with origins, axes and limits."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from haisor_bench.errors import AssetError, InputError
from haisor_bench.paths import within
from haisor_bench.spatial import rpy_matrix


@dataclass(frozen=True)
class Transform:
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))
    translation: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def __matmul__(self, other: Transform) -> Transform:
        return Transform(self.rotation @ other.rotation,
                         self.rotation @ other.translation + self.translation)

    def apply(self, points: np.ndarray) -> np.ndarray:
        return points @ self.rotation.T + self.translation


@dataclass(frozen=True)
class UrdfVisual:
    origin: Transform
    mesh: Path
    scale: np.ndarray


@dataclass(frozen=True)
class UrdfJoint:
    name: str
    type: str  # fixed | revolute | continuous | prismatic | floating | planar
    parent: str
    child: str
    origin: Transform
    axis: np.ndarray
    lower: float | None
    upper: float | None


@dataclass(frozen=True)
class Urdf:
    links: dict[str, list[UrdfVisual]]
    joints: dict[str, UrdfJoint]  # keyed by child link

    def root(self) -> str:
        children = set(self.joints)
        roots = [name for name in self.links if name not in children]
        if len(roots) != 1:
            raise AssetError(f"URDF must have one root link, found {roots}")
        return roots[0]

    def link_frames(self) -> dict[str, Transform]:
        """Pose of every link frame in the root frame with all joints at zero."""
        frames = {self.root(): Transform()}
        pending = dict(self.joints)
        while pending:
            ready = [c for c, j in pending.items() if j.parent in frames]
            if not ready:
                raise AssetError(f"URDF joints do not form a tree (dangling: {sorted(pending)})")
            for child in ready:
                joint = pending.pop(child)
                frames[child] = frames[joint.parent] @ joint.origin
        return frames


JOINT_TYPES = ("fixed", "revolute", "continuous", "prismatic")
"""The joints a PartNet-Mobility part has; a model with any other (floating, planar, ball)
is refused rather than loaded with that part made static."""


def parse_urdf(path: Path) -> Urdf:
    """The links and joints of a URDF file; anything unreadable or outside the subset is an
    ``AssetError`` naming the file, the link or joint and the field."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError, UnicodeDecodeError, ValueError) as exc:
        raise AssetError(f"{path}: cannot parse URDF: {exc}") from None
    links: dict[str, list[UrdfVisual]] = {}
    for link in root.findall("link"):
        name = link.get("name")
        where = f"{path}: link {name!r}"
        if not name:
            raise AssetError(f"{path}: a link without a name")
        visuals = link.findall("visual") or link.findall("collision")
        items = []
        for vis in visuals:
            mesh = vis.find("geometry/mesh")
            if mesh is None:
                continue
            scale = _vector(mesh.get("scale", "1 1 1"), f"{where}: mesh scale")
            filename = mesh.get("filename")
            if not filename:
                raise AssetError(f"{where}: a mesh without a filename")
            try:
                mesh_path = within(path.parent, filename)
            except InputError:
                raise AssetError(f"{where}: mesh {filename!r} is outside the model's folder") from None
            items.append(UrdfVisual(_origin(vis.find("origin"), f"{where}: visual origin"), mesh_path, scale))
        links[name] = items
    joints: dict[str, UrdfJoint] = {}
    for joint in root.findall("joint"):
        name = joint.get("name")
        where = f"{path}: joint {name!r}"
        kind = joint.get("type")
        if kind not in JOINT_TYPES:
            raise AssetError(f"{where}: type {kind!r} is not supported (one of {', '.join(JOINT_TYPES)})")
        parent, child = joint.find("parent"), joint.find("child")
        if parent is None or child is None or not parent.get("link") or not child.get("link"):
            raise AssetError(f"{where}: needs a parent and a child link")
        if child.get("link") not in links or parent.get("link") not in links:
            raise AssetError(f"{where}: joins a link the file does not have")
        limit = joint.find("limit")
        axis = _vector(joint.find("axis").get("xyz", "1 0 0") if joint.find("axis") is not None else "1 0 0",
                       f"{where}: axis")
        if not np.any(axis):
            raise AssetError(f"{where}: axis is zero")
        joints[child.get("link")] = UrdfJoint(
            name=name,
            type=kind,
            parent=parent.get("link"),
            child=child.get("link"),
            origin=_origin(joint.find("origin"), f"{where}: origin"),
            axis=axis,
            lower=_optional_float(limit, "lower", f"{where}: limit"),
            upper=_optional_float(limit, "upper", f"{where}: limit"),
        )
    return Urdf(links, joints)


def _origin(element, where: str) -> Transform:
    if element is None:
        return Transform()
    xyz = _vector(element.get("xyz", "0 0 0"), f"{where} xyz")
    rpy = _vector(element.get("rpy", "0 0 0"), f"{where} rpy")
    return Transform(rpy_matrix(*rpy), xyz)


def _vector(text: str, where: str) -> np.ndarray:
    try:
        values = np.array([float(t) for t in text.split()], dtype=float)
    except ValueError:
        raise AssetError(f"{where}: {text[:40]!r} is not three numbers") from None
    if values.shape != (3,) or not np.all(np.isfinite(values)):
        raise AssetError(f"{where}: {text[:40]!r} is not three finite numbers")
    return values


def _optional_float(element, key: str, where: str) -> float | None:
    if element is None or element.get(key) is None:
        return None
    try:
        value = float(element.get(key))
    except ValueError:
        raise AssetError(f"{where} {key}: {element.get(key)[:40]!r} is not a number") from None
    if not np.isfinite(value):
        raise AssetError(f"{where} {key}: {value} is not finite")
    return value
