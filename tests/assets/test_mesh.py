import numpy as np
import pytest

from haisor_bench.assets.mesh import box_mesh, frustum_mesh, read_obj, write_obj
from haisor_bench.errors import AssetError


def test_read_obj_with_texture_indices_negative_indices_and_quads(tmp_path):
    path = tmp_path / "m.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nf 1/1/1 2/1/1 3/1/1 4/1/1\nf -4 -3 -2\n")
    mesh = read_obj(path)
    assert mesh.vertices.tolist() == [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]  # the file's order
    assert len(mesh.faces) == 3 and mesh.faces[2].tolist() == [0, 1, 2]
    assert mesh.surface_area().sum() == pytest.approx(1.5)  # the quad in two triangles, then one more


@pytest.mark.parametrize("text", ["v 0 0 0\nv 1 0 0\nv 1 1\nf 1 2 3\n", "v 0 0 0\nv a b c\n",
                                  "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 9\n"])
def test_a_malformed_obj_is_an_asset_error_naming_the_file(tmp_path, text):
    path = tmp_path / "bad.obj"
    path.write_text(text)
    with pytest.raises(AssetError, match="bad.obj: not a readable OBJ mesh"):
        read_obj(path)


def test_write_then_read(tmp_path):
    box = box_mesh((-1, 0, -2), (1, 3, 2))
    write_obj(tmp_path / "b.obj", box, "box")
    back = read_obj(tmp_path / "b.obj")
    assert np.allclose(back.vertices, box.vertices) and (back.faces == box.faces).all()
    assert back.surface_area().sum() == np.float64(2 * (2 * 3 + 2 * 4 + 3 * 4))


def test_box_faces_point_outward():
    box = box_mesh((0, 0, 0), (1, 2, 3))
    a, b, c = (box.vertices[box.faces[:, k]] for k in range(3))
    normals = np.cross(b - a, c - a)
    outward = (a + b + c) / 3 - box.vertices.mean(axis=0)
    assert (np.einsum("ij,ij->i", normals, outward) > 0).all()


def test_frustum_along_each_axis():
    for axis, long_axis in (("y", 1), ("x", 0), ("z", 2)):
        mesh = frustum_mesh((0.0, 0.0), 0.0, 2.0, 0.5, 0.25, axis=axis)
        span = mesh.vertices.max(axis=0) - mesh.vertices.min(axis=0)
        assert np.argmax(span) == long_axis
