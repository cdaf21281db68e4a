import json
import math
import shutil

import numpy as np
import pytest

from haisor_bench.assets import load_partnet_model
from haisor_bench.assets.mesh import read_obj
from haisor_bench.errors import AssetError
from tests.conftest import cli


def by_link(model):
    return {p.link: p for p in model.parts}


def test_dataset_sample_92001(fixtures):
    model = load_partnet_model(fixtures / "partnet_mobility" / "92001")
    assert model.model_cat == "StorageFurniture"
    assert model.front == "+z" and model.front_source == "parts"
    assert model.size == pytest.approx((1.0, 0.7, 0.43))
    parts = by_link(model)
    door, drawer, body = parts["link_0"], parts["link_1"], parts["link_2"]
    assert door.name == "rotation_door" and door.joint.type == "hinge"
    assert door.joint.limit == pytest.approx((0.0, math.radians(120)))
    assert door.joint.direction == pytest.approx((0, 1, 0))
    # Hinge on the right edge (mesh x = 0.5), at the front (mesh z = 0.2), origin at the
    # bottom centre: y shifts by +0.35 and z by -(0.23 - 0.2) / 2 ... of the bounding box.
    assert door.joint.origin == pytest.approx((0.5, 0.35, 0.2 - 0.015))
    assert drawer.joint.type == "slider" and drawer.joint.limit == pytest.approx((0.0, 0.3))
    assert drawer.joint.direction == pytest.approx((0, 0, 1))
    assert body.joint is None and not body.movable
    assert body.extent == pytest.approx((1.0, 0.7, 0.4 - 0.02))
    lows = [p.center[1] - p.extent[1] / 2 for p in model.parts]
    assert min(lows) == pytest.approx(0.0)


def test_three_states_of_movable_parts(fixtures):
    model = load_partnet_model(fixtures / "partnet_mobility" / "92001")
    door, drawer = by_link(model)["link_0"], by_link(model)["link_1"]
    (q0, c0, _, _), (q1, c1, _, quat1), (q2, c2, _, quat2) = door.states()
    assert (q0, q1, q2) == pytest.approx((0.0, math.radians(60), math.radians(120)))
    assert c0 == pytest.approx(door.center)
    # The door swings out of the front: its centre moves toward +z, around the hinge.
    assert c1[2] > c0[2] + 0.3 and c2[2] > c0[2] + 0.3
    hinge = np.asarray(door.joint.origin)
    r0 = np.linalg.norm((c0 - hinge)[[0, 2]])
    assert np.linalg.norm((c2 - hinge)[[0, 2]]) == pytest.approx(r0)
    assert quat1 == pytest.approx([math.cos(math.radians(30)), 0, math.sin(math.radians(30)), 0])
    states = drawer.states()
    assert [s[1][2] - drawer.center[2] for s in states] == pytest.approx([0.0, 0.15, 0.3])


def test_model_facing_minus_x_is_turned_to_face_plus_z(fixtures):
    """Hand-written real-format model: front toward mesh -x, a hinge about (0, 1, 0), one
    about (0, -1, 0) with limits in degrees, and a drawer sliding along -x."""
    model = load_partnet_model(fixtures / "partnet_mobility" / "8101")
    assert model.front == "-x" and model.front_source == "parts"
    assert model.size == pytest.approx((1.0, 0.8, 0.65))
    parts = by_link(model)
    door_up, door_down, drawer = parts["link_0"], parts["link_1"], parts["link_2"]
    assert door_up.joint.direction == pytest.approx((0, 1, 0))
    assert door_down.joint.direction == pytest.approx((0, -1, 0))
    assert door_up.joint.limit == pytest.approx((0, math.pi / 2))
    assert door_down.joint.limit == pytest.approx((0, 2 * math.pi / 3))
    # Mesh z = +0.5 becomes canonical x = +0.5: the +y hinge sits on the right edge.
    assert door_up.joint.origin[0] == pytest.approx(0.5)
    assert door_down.joint.origin[0] == pytest.approx(-0.5)
    assert drawer.joint.direction == pytest.approx((0, 0, 1), abs=1e-12)
    for door in (door_up, door_down):
        middle = door.states()[1][1]
        assert middle[2] > door.center[2] + 0.1, "both doors must open toward the front"
    for part in model.parts:
        assert part.yaw == 0.0
    # Annotations (degrees) agree with the URDF (radians).
    entries = json.loads((fixtures / "partnet_mobility" / "8101" / "mobility_v2.json").read_text())
    for e in entries:
        if e["joint"] == "hinge":
            limit = parts[f"link_{e['id']}"].joint.limit
            assert limit[1] == pytest.approx(math.radians(e["jointData"]["limit"]["b"]))


def test_static_free_and_continuous_parts(fixtures):
    model = load_partnet_model(fixtures / "partnet_mobility" / "8102")
    parts = by_link(model)
    assert model.front == "+z" and model.front_source == "convention"
    knob, tray = parts["link_0"], parts["link_1"]
    assert knob.movable and knob.joint.continuous and knob.joint.limit == pytest.approx((0, 2 * math.pi))
    assert not tray.movable
    assert parts["link_3"].name == "leg"
    assert len(knob.states()) == 3


def test_yaw_only_boxes_for_rotated_geometry(tmp_path, fixtures):
    """A body modelled at 30° about y gets a box at that yaw, not a bloated aligned one."""
    dst = tmp_path / "92001"
    shutil.copytree(fixtures / "partnet_mobility" / "92001", dst)
    c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
    rot = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    for k in range(9, 15):  # the body's panels
        obj = dst / "textured_objs" / f"original-{k}.obj"
        mesh = read_obj(obj)
        v = mesh.vertices @ rot.T
        obj.write_text("\n".join(f"v {a} {b} {d}" for a, b, d in v) + "\n"
                       + "\n".join(f"f {i + 1} {j + 1} {m + 1}" for i, j, m in mesh.faces) + "\n")
    body = by_link(load_partnet_model(dst))["link_2"]
    assert abs(body.yaw) == pytest.approx(math.radians(30), abs=0.02)
    assert sorted(body.extent) == pytest.approx(sorted((1.0, 0.7, 0.4 - 0.02)), abs=0.01)


def test_broken_models_raise_asset_errors(tmp_path, fixtures):
    with pytest.raises(AssetError, match="no mobility.urdf"):
        load_partnet_model(tmp_path)
    dst = tmp_path / "m"
    shutil.copytree(fixtures / "partnet_mobility" / "92001", dst)
    (dst / "textured_objs" / "original-3.obj").unlink()
    with pytest.raises(AssetError, match="missing mesh original-3.obj"):
        load_partnet_model(dst)
    result = cli("assets", "inspect", dst, "--json")
    assert result.returncode == 2 and "original-3.obj" in result.stderr


def test_a_mesh_outside_its_model_folder_is_refused(tmp_path, fixtures):
    dst = tmp_path / "lib" / "m"
    shutil.copytree(fixtures / "partnet_mobility" / "92001", dst)
    (tmp_path / "secret.obj").write_text((dst / "textured_objs" / "original-3.obj").read_text())
    urdf = dst / "mobility.urdf"
    text = urdf.read_text()
    urdf.write_text(text.replace('filename="textured_objs/original-3.obj"', 'filename="../../secret.obj"', 1))
    assert urdf.read_text() != text
    with pytest.raises(AssetError, match="mesh '../../secret.obj' is outside the model's folder"):
        load_partnet_model(dst)
    urdf.write_text(text.replace('filename="textured_objs/original-3.obj"', f'filename="{tmp_path / "secret.obj"}"', 1))
    with pytest.raises(AssetError, match="is outside the model's folder"):
        load_partnet_model(dst)


def test_inspect_json_document(fixtures):
    result = cli("assets", "inspect", fixtures / "partnet_mobility" / "8101", "--json")
    assert result.returncode == 0, result.stderr
    doc = json.loads(result.stdout)
    assert set(doc) == {"id", "category", "size", "front", "parts", "warnings"} and doc["warnings"] == []
    assert doc["id"] == "8101" and doc["category"] == "cabinet" and doc["front"] == "-x"
    for part in doc["parts"]:
        assert set(part) == {"name", "link", "movable", "joint", "limit", "axis_origin",
                             "axis_direction", "obb", "states"}
        assert set(part["obb"]) == {"center", "extent", "quat"}
        if part["movable"]:
            assert part["joint"] in ("hinge", "slider") and len(part["states"]) == 3
            assert all(set(s) == {"q", "center", "extent", "quat"} for s in part["states"])
        else:
            assert part["joint"] is None and part["limit"] is None and part["states"] == []
