"""Triangle meshes: Wavefront OBJ reading (trimesh) and writing, and the primitives the
furniture builder is made of."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from trimesh.exchange.obj import load_obj

from haisor_bench.errors import AssetError


@dataclass(frozen=True)
class Mesh:
    vertices: np.ndarray  # (V, 3) float
    faces: np.ndarray  # (F, 3) int, zero-based, counter-clockwise seen from outside

    def transformed(self, rotation: np.ndarray, translation: np.ndarray) -> Mesh:
        return Mesh(self.vertices @ np.asarray(rotation).T + translation, self.faces)

    def surface_area(self) -> np.ndarray:
        """Area of each face."""
        a, b, c = (self.vertices[self.faces[:, k]] for k in range(3))
        return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)


def read_obj(path: Path) -> Mesh:
    """Vertices and triangles of a Wavefront OBJ file, read with trimesh's OBJ parser in
    the file's own vertex order (polygons are triangulated; materials, texture and normal
    indices are ignored; the groups of a file are concatenated). A file it cannot read is
    an ``AssetError`` naming it."""
    try:
        with open(path, "rb") as fh:
            groups = list(load_obj(fh, maintain_order=True, skip_materials=True)["geometry"].values())
        vertices = [np.asarray(g["vertices"], dtype=float) for g in groups]
        if any(v.ndim != 2 or v.shape[1] != 3 for v in vertices if len(v)):
            raise ValueError("vertices need three coordinates")
        offsets = np.cumsum([0] + [len(v) for v in vertices[:-1]])
        faces = [np.asarray(g.get("faces", np.zeros((0, 3))), dtype=np.int64).reshape(-1, 3) + o
                 for g, o in zip(groups, offsets)]
        vertices = np.concatenate(vertices).reshape(-1, 3) if vertices else np.zeros((0, 3))
        faces = np.concatenate(faces) if faces else np.zeros((0, 3), dtype=np.int64)
        if not np.isfinite(vertices).all():
            raise ValueError("a vertex coordinate is not finite")
        if len(faces) and (faces.min() < 0 or faces.max() >= len(vertices)):
            raise ValueError("a face names a vertex the file does not have")
        if not len(vertices) and _has_content(path):
            raise ValueError("no vertex in a file that is not empty: not Wavefront OBJ text")
    except Exception as exc:  # noqa: BLE001 - a malformed mesh is bad input, whatever the parser raises
        raise AssetError(f"{path}: not a readable OBJ mesh ({type(exc).__name__}: {exc})") from None
    return Mesh(vertices, faces)


def _has_content(path: Path) -> bool:
    """Whether a file holds anything but blank lines and comments."""
    with open(path, "rb") as fh:
        return any(line.strip() and not line.lstrip().startswith(b"#") for line in fh)


def write_obj(path: Path, mesh: Mesh, comment: str) -> None:
    lines = [f"# {comment}"]
    lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in mesh.vertices]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in mesh.faces]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


_BOX_FACES = np.array(
    [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
     [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]]
)


def box_mesh(lo, hi) -> Mesh:
    """Axis-aligned box between corners ``lo`` and ``hi``."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    v = np.array([[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0],
                  [x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]], dtype=float)
    return Mesh(v, _BOX_FACES.copy())


def frustum_mesh(center_xz, y0: float, y1: float, r0: float, r1: float, axis: str = "y",
                 segments: int = 16) -> Mesh:
    """Closed truncated cone (a cylinder when r0 == r1) between heights y0 and y1 along
    ``axis`` ("y" vertical, "x" or "z" horizontal), centred on ``center_xz`` in the other
    two coordinates."""
    t = 2 * np.pi * (np.arange(segments) + 0.5) / segments
    ring = np.stack([np.cos(t), np.sin(t)], axis=1)
    a, b = center_xz
    bottom = np.column_stack([a + r0 * ring[:, 0], np.full(segments, y0), b + r0 * ring[:, 1]])
    top = np.column_stack([a + r1 * ring[:, 0], np.full(segments, y1), b + r1 * ring[:, 1]])
    v = np.vstack([bottom, top, [[a, y0, b], [a, y1, b]]])
    cb, ct = 2 * segments, 2 * segments + 1
    faces = []
    for i in range(segments):
        j = (i + 1) % segments
        faces += [[i, segments + i, j], [j, segments + i, segments + j], [cb, i, j],
                  [ct, segments + j, segments + i]]
    mesh = Mesh(v, np.array(faces))
    if axis == "y":
        return mesh
    # Rotate the vertical solid so its axis lies along x or z; (a, b) stay the other coords.
    x, y, z = v[:, 0], v[:, 1], v[:, 2]
    if axis == "x":
        return Mesh(np.column_stack([y, x, z]), mesh.faces[:, ::-1].copy())
    return Mesh(np.column_stack([x, z, y]), mesh.faces[:, ::-1].copy())
