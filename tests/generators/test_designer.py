import math

import numpy as np
import pytest

from haisor_bench.generators import DesignerGenerator, make_source
from haisor_bench.geometry import Layout, SceneGeometry
from haisor_bench.metrics import compute_metrics

N = 12  # per room type in the default run; the slow test measures 60


@pytest.fixture(scope="module")
def designer(library):
    return DesignerGenerator(library)


@pytest.fixture(scope="module")
def rooms(designer):
    return {room: [designer.scene(room, 0, i) for i in range(N)] for room in ("bedroom", "livingroom")}


def _stats(scenes, library):
    metrics = [compute_metrics(s, library=library) for s in scenes]
    manip = [m["movable_manipulation"] for m in metrics if m["movable_manipulation"] is not None]
    return metrics, manip


@pytest.mark.parametrize("room, lo, hi, counts", [("bedroom", 3.0, 6.0, (3, 13)), ("livingroom", 4.0, 9.0, (3, 21))])
def test_rooms_are_nearly_perfect(rooms, library, room, lo, hi, counts):
    scenes = rooms[room]
    metrics, manip = _stats(scenes, library)
    assert sum(m["n_wall"] for m in metrics) == 0
    assert sum(m["n_obj"] > 0 for m in metrics) <= 0.05 * len(scenes) + 1e-9
    assert np.mean(manip) > 0.75
    assert np.mean([m["free_space"] for m in metrics]) > 0.35
    for scene in scenes:
        x0, z0, x1, z1 = scene.room.bounds
        assert lo - 1e-9 <= x1 - x0 <= hi + 1e-9 and lo - 1e-9 <= z1 - z0 <= hi + 1e-9
        assert counts[0] <= len(scene.objects) <= counts[1]
        assert all(o.asset is not None for o in scene.objects)
    if room == "bedroom":
        assert all(any(o.category in ("double_bed", "single_bed") for o in s.objects) for s in scenes)


def test_designer_groups(rooms):
    """Nightstands stand beside a bed's head; sofas face a TV stand; chairs face their
    table."""
    for scene in rooms["bedroom"]:
        beds = [o for o in scene.objects if o.category.endswith("_bed")]
        for stand in (o for o in scene.objects if o.category == "nightstand"):
            bed = beds[0]
            assert math.isclose(math.cos(stand.yaw - bed.yaw), 1.0, abs_tol=1e-9)
            gap = math.hypot(stand.position[0] - bed.position[0], stand.position[2] - bed.position[2])
            assert gap < bed.size[2] / 2 + bed.size[0] / 2 + 0.8
    for scene in rooms["livingroom"]:
        sofas = [o for o in scene.objects if o.category == "sofa"]
        tvs = [o for o in scene.objects if o.category == "tv_stand"]
        if sofas and tvs:
            assert math.isclose(math.cos(sofas[0].yaw - tvs[0].yaw), -1.0, abs_tol=1e-9)
        for table in (o for o in scene.objects if o.category == "dining_table"):
            for chair in (o for o in scene.objects if o.category == "chair"):
                to_table = np.array([table.position[0] - chair.position[0],
                                     table.position[2] - chair.position[2]])
                if np.linalg.norm(to_table) < max(table.size) / 2 + chair.size[2]:
                    front = np.array([math.sin(chair.yaw), math.cos(chair.yaw)])
                    assert np.dot(to_table, front) > 0


def test_l_shaped_rooms_occur(rooms):
    shapes = [len(s.room.floor) for r in rooms.values() for s in r]
    assert 4 in shapes and 6 in shapes


def test_scene_i_depends_only_on_its_index(designer, library):
    again = DesignerGenerator(library)
    a = designer.scene("livingroom", 7, 3)
    assert again.scene("livingroom", 7, 3) == a
    assert designer.scene("livingroom", 8, 3) != a
    assert designer.scene("bedroom", 7, 3) != a


def test_tucked_chairs_are_collision_free_part_by_part(rooms, library):
    for scene in rooms["livingroom"]:
        geo = SceneGeometry.from_scene(scene, library.parts, "center", 0)
        assert geo.n_obj == 0, scene.id
        layout = Layout(scene, library.parts)
        assert layout.n_objects == len(scene.objects)


def test_registry_names_the_designer(library):
    assert make_source("designer", library).name == "designer"
    with pytest.raises(Exception, match="did you mean 'designer'"):
        make_source("desiner", library)


@pytest.mark.slow
@pytest.mark.parametrize("room", ["bedroom", "livingroom"])
def test_designer_statistics_on_60_rooms(designer, library, room):
    scenes = [designer.scene(room, 1, i) for i in range(60)]
    metrics, manip = _stats(scenes, library)
    assert sum(m["n_wall"] for m in metrics) == 0
    assert sum(m["n_obj"] > 0 for m in metrics) <= 3
    assert np.mean(manip) > 0.85
