"""``--gen file:PATH``: rooms from haisor-scene/1 files and ATISS box lists."""

import json
import math

import numpy as np
import pytest

from haisor_bench.errors import InputError
from haisor_bench.generators import make_source
from haisor_bench.generators.formats import ImportOptions, ReadContext, read_rooms
from tests.conftest import make_scene, cli

# ATISS's bedroom classes (dataset_stats.txt's class_labels), start and end included.
ATISS_BEDROOM = ["armchair", "bookshelf", "cabinet", "ceiling_lamp", "chair", "children_cabinet", "coffee_table",
                 "desk", "double_bed", "dressing_chair", "dressing_table", "kids_bed", "nightstand", "pendant_lamp",
                 "shelf", "single_bed", "sofa", "stool", "table", "tv_stand", "wardrobe", "start", "end"]


def read_atiss_boxes(path, library, warn, **options):
    """The one room of a box file."""
    (scene,) = read_rooms(path, ReadContext(ImportOptions(**options), library, warn), None)
    if isinstance(scene, Exception):
        raise scene
    return scene


def write_boxes(path, labels, scene_type="bedroom", one_hot=True, names=None, **openings):
    """A room in the layout of ATISS's boxes.npz: a 4 × 3 m floor mesh around centroid
    (10, 0, 20), boxes centred relative to it, half sizes, angles (n, 1)."""
    centroid = np.array([10.0, 0.0, 20.0])
    vertices = np.array([[8, 0, 18.5], [12, 0, 18.5], [12, 0, 21.5], [8, 0, 21.5]], dtype=float)
    faces = np.array([[0, 2, 1], [0, 3, 2]])
    n = len(labels)
    index = [ATISS_BEDROOM.index(label) for label in labels]
    class_labels = np.eye(len(ATISS_BEDROOM))[index] if one_hot else np.asarray(labels)
    translations = np.array([[-1.0 + k, 0.5, 0.3 * k] for k in range(n)])
    sizes = np.array([[0.8, 0.5, 1.0]] * n)
    angles = np.array([[math.pi / 2 * k] for k in range(n)])
    extra = {"class_names": np.asarray(names)} if names is not None else {}
    extra.update(openings)
    np.savez_compressed(path, class_labels=class_labels, translations=translations, sizes=sizes, angles=angles,
                        floor_plan_vertices=vertices, floor_plan_faces=faces, floor_plan_centroid=centroid,
                        scene_type=scene_type, scene_uid=f"{path.stem}-uid", **extra)


def test_an_atiss_box_file_becomes_a_furnished_room(tmp_path, library):
    folder = tmp_path / "generated" / "bedrooms"
    folder.mkdir(parents=True)
    (tmp_path / "generated" / "dataset_stats.txt").write_text(json.dumps({"class_labels": ATISS_BEDROOM}))
    write_boxes(folder / "boxes.npz", ["kids_bed", "ceiling_lamp", "dressing_chair"])
    warnings = []
    scene = read_atiss_boxes(folder / "boxes.npz", library, warnings.append)
    assert scene.id == "boxes-uid" and scene.room_type == "bedroom"
    from haisor_bench.generators.boxfile import FileSource

    FileSource(folder, library, warn=warnings.append).scenes()  # the import summary counts what it dropped
    assert sorted(map(tuple, scene.room.vertices.tolist())) == sorted([(8, 18.5), (12, 18.5), (12, 21.5), (8, 21.5)])
    assert [o.category for o in scene.objects] == ["single_bed", "stool"]  # the ceiling lamp is dropped
    assert warnings == [f"file:{folder}: 1 bedroom from 1 file; dropped 1 'ceiling_lamp' (not floor furniture)"]
    bed, stool = scene.objects
    assert bed.size == (1.6, 1.0, 2.0)  # half extents doubled
    assert bed.position == pytest.approx((9.0, 0.0, 20.0))  # bottom centre: centroid + t, less half the height
    assert stool.position == pytest.approx((11.0, 0.0, 20.6))
    assert stool.yaw == pytest.approx(math.pi)


def test_a_box_file_may_carry_doors_and_windows(tmp_path, library):
    # The floor spans x 8–12, z 18.5–21.5 around the centroid (10, 0, 20).
    doors = np.array([[-1.0, 1.05, -1.5, 0.45, 1.05, 0.05]])  # in the wall z = 18.5, x 8.55–9.45
    windows = np.array([[2.0, 1.5, 0.5, 0.05, 0.6, 0.7],  # in the wall x = 12, z 19.8–21.2, 0.9–2.1 m up
                        [0.0, 1.5, 0.0, 0.3, 0.3, 0.3]])  # in the middle of the room: no wall's
    path = tmp_path / "bedroom.npz"
    write_boxes(path, ["double_bed"], names=ATISS_BEDROOM, doors=doors, windows=windows)
    warnings = []
    scene = read_atiss_boxes(path, library, warnings.append)
    door, window = scene.openings
    walls = scene.room.walls
    assert (door.kind, window.kind) == ("door", "window")
    assert sorted(map(tuple, walls[door.wall].tolist())) == [(8.0, 18.5), (12.0, 18.5)]
    assert (door.offset, door.width, door.height) == pytest.approx((0.55, 0.9, 2.1))
    assert sorted(map(tuple, walls[window.wall].tolist())) == [(12.0, 18.5), (12.0, 21.5)]
    assert (window.offset, window.width, window.sill, window.height) == pytest.approx((1.3, 1.4, 0.9, 1.2))
    assert len(warnings) == 1 and "windows[1]" in warnings[0]


def test_file_sources_read_folders_of_boxes_and_scenes(tmp_path, library):
    write_boxes(tmp_path / "a.npz", ["double_bed", "nightstand", "wardrobe"], names=ATISS_BEDROOM)
    write_boxes(tmp_path / "b.npz", ["sofa", "coffee_table"], scene_type="LivingRoom", one_hot=False)
    from haisor_bench.scene import save_scene

    save_scene(make_scene([(0, 0), (3, 0), (3, 3), (0, 3)], [], scene_id="mine"), tmp_path / "c.json")
    source = make_source(f"file:{tmp_path}", library)
    bedrooms = [source.scene("bedroom", 0, i) for i in range(2)]
    assert [s.id for s in bedrooms] == ["a-uid", "mine"]
    assert all(o.asset is not None for o in bedrooms[0].objects)  # furnished by retrieval
    assert source.scene("livingroom", 5, 0).id == "b-uid"
    with pytest.raises(InputError, match="has 1 livingroom scenes"):
        source.scene("livingroom", 0, 1)
    # The same file gives the same models every time.
    again = make_source(f"file:{tmp_path / 'a.npz'}", library).scene("bedroom", 3, 0)
    assert [o.asset for o in again.objects] == [o.asset for o in bedrooms[0].objects]


def test_a_folder_with_broken_files_imports_the_good_ones_and_lists_the_bad(tmp_path, library):
    from haisor_bench.generators.boxfile import FileSource
    from haisor_bench.scene import save_scene

    room = [(0, 0), (3, 0), (3, 3), (0, 3)]
    for k in range(3):
        save_scene(make_scene(room, [], scene_id=f"room{k}"), tmp_path / f"bedroom-{k}.json")
    (tmp_path / "bedroom-1.json").write_text((tmp_path / "bedroom-1.json").read_text()[:40])  # cut short
    (tmp_path / "x.json").write_bytes(b"\xff\xfe")  # not even text
    np.savez(tmp_path / "nan.npz", class_labels=np.array(["desk"]), translations=np.full((1, 3), np.nan),
             sizes=np.ones((1, 3)), angles=np.zeros(1), floor_plan_vertices=np.array([[0, 0, 0], [3, 0, 0], [3, 0, 3]]),
             floor_plan_faces=np.array([[0, 2, 1]]), scene_type="bedroom")
    warnings = []
    source = FileSource(tmp_path, library, warn=warnings.append)
    assert [source.scene("bedroom", 0, i).id for i in range(2)] == ["room0", "room2"]
    assert source.counts() == {"bedroom": 2}
    assert len(warnings) == 4 and all(w.startswith("left out: ") for w in warnings[:3])
    assert warnings[3] == f"file:{tmp_path}: 2 bedrooms from 5 files; 3 rooms left out (unreadable)"
    assert any("bedroom-1.json" in w for w in warnings) and any("nan.npz" in w and "not finite" in w for w in warnings)
    with pytest.raises(InputError, match="has 2 bedroom scenes"):
        source.scene("bedroom", 0, 2)
    assert [r.problem for r in source.stored_rooms("bedroom")] == [None, None, "unreadable or invalid file",
                                                                   "unreadable or invalid file"]


def test_bad_box_files_are_bad_input(tmp_path):
    np.savez(tmp_path / "partial.npz", class_labels=np.eye(3), translations=np.zeros((3, 3)))
    done = cli("gen", "--gen", f"file:{tmp_path / 'partial.npz'}", "--room", "bedroom", "--scenes", "1",
                   "--out", tmp_path / "out")
    assert done.returncode == 2 and "no sizes, angles, floor_plan_vertices, floor_plan_faces" in done.stderr
    write_boxes(tmp_path / "nameless.npz", ["desk"])
    done = cli("gen", "--gen", f"file:{tmp_path / 'nameless.npz'}", "--room", "bedroom", "--scenes", "1",
                   "--out", tmp_path / "out")
    assert done.returncode == 2 and "dataset_stats.txt" in done.stderr
    done = cli("gen", "--gen", f"file:{tmp_path / 'nowhere'}", "--room", "bedroom", "--scenes", "1",
                   "--out", tmp_path / "out")
    assert done.returncode == 2 and "no such file or folder" in done.stderr
