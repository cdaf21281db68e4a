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


def parse_urdf(path: Path) -> Urdf:
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise AssetError(f"{path}: cannot parse URDF: {exc}") from None
    links: dict[str, list[UrdfVisual]] = {}
    for link in root.findall("link"):
        visuals = link.findall("visual") or link.findall("collision")
        items = []
        for vis in visuals:
            mesh = vis.find("geometry/mesh")
            if mesh is None:
                continue
            scale = np.array([float(s) for s in mesh.get("scale", "1 1 1").split()])
            filename = mesh.get("filename")
            if not filename:
                raise AssetError(f"{path}: link {link.get('name')!r}: a mesh without a filename")
            try:
                mesh_path = within(path.parent, filename)
            except InputError:
                raise AssetError(f"{path}: link {link.get('name')!r}: mesh {filename!r} is outside the model's "
                                 "folder") from None
            items.append(UrdfVisual(_origin(vis.find("origin")), mesh_path, scale))
        links[link.get("name")] = items
    joints: dict[str, UrdfJoint] = {}
    for joint in root.findall("joint"):
        limit = joint.find("limit")
        axis = joint.find("axis")
        child = joint.find("child").get("link")
        joints[child] = UrdfJoint(
            name=joint.get("name"),
            type=joint.get("type"),
            parent=joint.find("parent").get("link"),
            child=child,
            origin=_origin(joint.find("origin")),
            axis=_vector(axis.get("xyz") if axis is not None else "1 0 0"),
            lower=_optional_float(limit, "lower"),
            upper=_optional_float(limit, "upper"),
        )
    return Urdf(links, joints)


def _origin(element) -> Transform:
    if element is None:
        return Transform()
    xyz = _vector(element.get("xyz", "0 0 0"))
    rpy = _vector(element.get("rpy", "0 0 0"))
    return Transform(rpy_matrix(*rpy), xyz)


def _vector(text: str) -> np.ndarray:
    return np.array([float(t) for t in text.split()], dtype=float)


def _optional_float(element, key: str) -> float | None:
    if element is None or element.get(key) is None:
        return None
    return float(element.get(key))
