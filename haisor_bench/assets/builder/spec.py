"""Model specifications and the writer that emits them in PartNet-Mobility's layout."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from haisor_bench.assets.mesh import Mesh, write_obj
from haisor_bench.assets.partnet import DATASET_ROOT_RPY


@dataclass
class Piece:
    """A PartNet leaf part: a semantic name and the meshes (one OBJ each) it is made of."""

    name: str
    meshes: list[Mesh]


@dataclass
class LinkSpec:
    """One link of the articulation.

    ``joint`` is the PartNet-Mobility annotation: "heavy" (the root body), "static",
    "hinge" or "slider". For hinges, ``limit`` is in degrees; for sliders in metres.
    ``parent`` indexes another link of the model (None for the root body).
    """

    name: str
    joint: str
    pieces: list[Piece]
    parent: int | None = None
    axis_origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis_direction: tuple[float, float, float] = (0.0, 0.0, 0.0)
    limit: tuple[float, float] = (0.0, 0.0)


@dataclass
class ModelSpec:
    id: str
    category: str  # ours
    model_cat: str  # PartNet-Mobility's vocabulary
    links: list[LinkSpec] = field(default_factory=list)

    def add(self, link: LinkSpec) -> int:
        self.links.append(link)
        return len(self.links) - 1


def write_model(spec: ModelSpec, out_dir: Path) -> None:
    """Write ``spec`` as a PartNet-Mobility model folder.

    Geometry is given in furniture coordinates (floor at y = 0, front +z); the mesh frame
    of the written model is centred on its bounding box, as the data set's meshes are.
    Links are numbered movable parts first and the body last, as in the data set.
    """
    order = sorted(range(len(spec.links)), key=lambda i: (spec.links[i].joint == "heavy",
                                                          spec.links[i].joint == "static", i))
    link_id = {old: new for new, old in enumerate(order)}
    all_vertices = np.concatenate([m.vertices for link in spec.links for p in link.pieces
                                   for m in p.meshes])
    lo, hi = all_vertices.min(axis=0), all_vertices.max(axis=0)
    shift = -(lo + hi) / 2.0

    objs_dir = out_dir / "textured_objs"
    objs_dir.mkdir(parents=True, exist_ok=True)
    obj_index = 0
    part_index = 0
    entries, semantics, result_children = [], [], []
    link_xml: dict[int, list[str]] = {}
    # Link frames are axis-aligned with the mesh frame; a hinge's frame sits on its axis.
    frame_origin: dict[int, np.ndarray] = {}
    for old in _parents_first(spec):
        link = spec.links[old]
        parent_origin = frame_origin[link.parent] if link.parent is not None else np.zeros(3)
        own = np.asarray(link.axis_origin) + shift if link.joint == "hinge" else parent_origin
        frame_origin[old] = own
    for old in order:
        link = spec.links[old]
        lid = link_id[old]
        parts_json, objs_for_link, visuals, collisions = [], [], [], []
        for piece in link.pieces:
            part_index += 1
            names = []
            for mesh in piece.meshes:
                obj_index += 1
                name = f"original-{obj_index}"
                write_obj(objs_dir / f"{name}.obj", mesh.transformed(np.eye(3), shift), piece.name)
                names.append(name)
                xyz = _fmt(-frame_origin[old])
                visuals.append(
                    f'\t\t<visual name="{piece.name}-{part_index}">\n\t\t\t<origin xyz="{xyz}"/>\n'
                    f'\t\t\t<geometry>\n\t\t\t\t<mesh filename="textured_objs/{name}.obj"/>\n'
                    f"\t\t\t</geometry>\n\t\t</visual>"
                )
                collisions.append(
                    f'\t\t<collision>\n\t\t\t<origin xyz="{xyz}"/>\n\t\t\t<geometry>\n'
                    f'\t\t\t\t<mesh filename="textured_objs/{name}.obj"/>\n\t\t\t</geometry>\n'
                    f"\t\t</collision>"
                )
            parts_json.append({"id": part_index, "name": piece.name, "children": []})
            objs_for_link.extend(names)
        link_xml[lid] = [f'\t<link name="link_{lid}">', *visuals, *collisions, "\t</link>"]
        parent_id = link_id[link.parent] if link.parent is not None else -1
        joint_data = {}
        if link.joint in ("hinge", "slider"):
            joint_data = {
                "axis": {"origin": _round(np.asarray(link.axis_origin) + shift),
                         "direction": _round(link.axis_direction)},
                "limit": {"a": link.limit[0], "b": link.limit[1], "noLimit": False},
            }
        entries.append({"id": lid, "parent": parent_id, "joint": link.joint, "name": link.name,
                        "parts": parts_json, "jointData": joint_data})
        semantics.append(f"link_{lid} {link.joint} {link.name}")
        result_children.append({"text": link.name, "id": lid + 1, "name": link.name,
                                "objs": objs_for_link})

    urdf = [f'<?xml version="1.0" ?>\n<robot name="partnet_{spec.id}">', '\t<link name="base"/>']
    for old in order:
        link = spec.links[old]
        lid = link_id[old]
        urdf += link_xml[lid]
        parent = f"link_{link_id[link.parent]}" if link.parent is not None else "base"
        if link.parent is None:
            urdf.append(_joint_xml(lid, "fixed", parent, origin_rpy=_fmt(DATASET_ROOT_RPY, 15)))
            continue
        rel = frame_origin[old] - frame_origin[link.parent]
        if link.joint == "hinge":
            urdf.append(_joint_xml(lid, "revolute", parent, _fmt(rel), link.axis_direction,
                                   (math.radians(link.limit[0]), math.radians(link.limit[1]))))
        elif link.joint == "slider":
            urdf.append(_joint_xml(lid, "prismatic", parent, _fmt(rel), link.axis_direction,
                                   link.limit))
        else:
            urdf.append(_joint_xml(lid, "fixed", parent, _fmt(rel)))
    urdf.append("</robot>")

    entries.sort(key=lambda e: e["id"])
    semantics.sort(key=lambda line: int(line.split()[0].split("_")[1]))
    result_children.sort(key=lambda c: c["id"])
    (out_dir / "mobility.urdf").write_text("\n".join(urdf) + "\n", encoding="utf-8")
    (out_dir / "mobility_v2.json").write_text(json.dumps(entries), encoding="utf-8")
    (out_dir / "semantics.txt").write_text("\n".join(semantics) + "\n", encoding="utf-8")
    (out_dir / "meta.json").write_text(json.dumps(
        {"model_cat": spec.model_cat, "anno_id": f"h{spec.id}", "version": "1",
         "haisor_category": spec.category}), encoding="utf-8")
    (out_dir / "bounding_box.json").write_text(json.dumps(
        {"min": _round(lo + shift), "max": _round(hi + shift)}), encoding="utf-8")
    (out_dir / "result.json").write_text(json.dumps(
        [{"text": spec.model_cat, "id": 0, "name": spec.model_cat.lower(),
          "children": result_children}]), encoding="utf-8")


def _parents_first(spec: ModelSpec) -> list[int]:
    done: list[int] = []
    while len(done) < len(spec.links):
        for i, link in enumerate(spec.links):
            if i not in done and (link.parent is None or link.parent in done):
                done.append(i)
    return done


def _joint_xml(lid, jtype, parent, origin_xyz="0 0 0", axis=None, limit=None, origin_rpy=None):
    origin = f'xyz="{origin_xyz}"' if origin_rpy is None else f'rpy="{origin_rpy}" xyz="0 0 0"'
    lines = [f'\t<joint name="joint_{lid}" type={quoteattr(jtype)}>', f"\t\t<origin {origin}/>"]
    if axis is not None:
        lines.append(f'\t\t<axis xyz="{_fmt(axis)}"/>')
    lines += [f'\t\t<child link="link_{lid}"/>', f'\t\t<parent link="{parent}"/>']
    if limit is not None:
        lines.append(f'\t\t<limit lower="{limit[0]:.9g}" upper="{limit[1]:.9g}"/>')
    lines.append("\t</joint>")
    return "\n".join(lines)


def _round(values, digits: int = 6) -> list[float]:
    return [round(float(v), digits) + 0.0 for v in values]


def _fmt(values, digits: int = 6) -> str:
    return " ".join(repr(round(float(v), digits) + 0.0) for v in values)
