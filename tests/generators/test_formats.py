"""Other systems' room files: each format's fixture is written as that system's own code
writes it (the module docstrings name the script), from a known room, and read back."""

import json
import math
import re

import numpy as np
import pytest

from haisor_bench.errors import InputError
from haisor_bench.generators import make_source
from haisor_bench.generators.formats import ImportOptions, ReadContext, read_rooms, writers
from tests.conftest import cli

# ATISS's bedroom classes (dataset_stats.txt's class_labels); DiffuScene and PhyScene add an empty class.
CLASSES = ["armchair", "bookshelf", "cabinet", "ceiling_lamp", "chair", "children_cabinet", "coffee_table", "desk",
           "double_bed", "dressing_chair", "dressing_table", "kids_bed", "nightstand", "pendant_lamp", "shelf",
           "single_bed", "sofa", "stool", "table", "tv_stand", "wardrobe"]
FLOOR = [(8.0, 18.5), (12.0, 18.5), (12.0, 21.5), (8.0, 21.5)]  # 4 × 3 m, centroid (10, 20)
CENTROID = np.array([10.0, 0.0, 20.0])
# The known room: (class, box centre (x, y, z), full size (x, y, z), yaw).
KNOWN = [("double_bed", (9.0, 0.5, 19.7), (1.6, 1.0, 2.0), 0.0),
         ("nightstand", (11.2, 0.25, 18.9), (0.5, 0.5, 0.4), -math.pi / 2),
         ("wardrobe", (11.65, 1.1, 20.8), (1.2, 2.2, 0.6), 2.5)]


def read(path, library, warn=None, **options):
    rooms = read_rooms(path, ReadContext(ImportOptions(**options), library, warn or (lambda m: None)), None)
    for room in rooms:
        if isinstance(room, Exception):
            raise room
    return rooms


def assert_known(scene):
    """The known room, to 1 mm, 1e-4 rad and exact sizes."""
    assert [o.category for o in scene.objects] == [k[0] for k in KNOWN]
    for obj, (_, centre, size, yaw) in zip(scene.objects, KNOWN):
        bottom = (centre[0], centre[1] - size[1] / 2, centre[2])
        assert np.abs(np.subtract(obj.position, bottom)).max() < 1e-3
        assert abs((obj.yaw - yaw + math.pi) % (2 * math.pi) - math.pi) < 1e-4
        assert obj.size == pytest.approx(size, abs=1e-9)
    assert sorted(map(tuple, scene.room.vertices.tolist())) == sorted(FLOOR)


def write_atiss_room(folder, scene_id="Bedroom-803", house="52e1f54c"):
    """ATISS's preprocessed room (preprocess_data.py): ``HOUSE_ROOM/boxes.npz`` with the
    floor mesh in absolute coordinates and boxes relative to the centroid."""
    room = folder / f"{house}_{scene_id}"
    room.mkdir(parents=True)
    vertices = np.array([[x, 0.0, z] for x, z in FLOOR])
    np.savez_compressed(room / "boxes.npz", uids=np.array(["u0"]), jids=np.array(["j0"]), scene_id=scene_id,
                        scene_uid=f"{house}_{scene_id}", scene_type="bedroom", json_path=house,
                        room_layout=np.zeros((64, 64, 1)), floor_plan_vertices=vertices,
                        floor_plan_faces=np.array([[0, 2, 1], [0, 3, 2]]), floor_plan_centroid=CENTROID,
                        class_labels=np.zeros((0, len(CLASSES) + 2)), translations=np.zeros((0, 3)),
                        sizes=np.zeros((0, 3)), angles=np.zeros((0, 1)))
    return room


def diffuscene_boxes(path):
    """DiffuScene's post-processed boxes, written by the lines docs/importing.md gives: one-hot
    over the classes and the empty class, objectness true on empty slots."""
    names = CLASSES + ["empty"]
    rows = [(names.index(c), np.subtract(centre, CENTROID), np.divide(size, 2), yaw) for c, centre, size, yaw in KNOWN]
    rows.insert(1, (names.index("empty"), np.zeros(3), np.full(3, 0.1), 0.0))
    labels = np.full((len(rows), len(names)), -1.0)
    for k, (index, *_) in enumerate(rows):
        labels[k, index] = 1.0
    np.savez(path, class_labels=labels,
             translations=np.array([r[1] for r in rows]), sizes=np.array([r[2] for r in rows]),
             angles=np.array([[r[3]] for r in rows]), objectness=labels[:, -1:] >= 0,
             class_names=np.array(CLASSES), floor_plan_vertices=np.array([[x, 0.0, z] for x, z in FLOOR]),
             floor_plan_faces=np.array([[0, 2, 1], [0, 3, 2]]), floor_plan_centroid=CENTROID,
             scene_type="bedroom", scene_id="Bedroom-803")


def test_a_diffuscene_box_dump_with_empty_slots(tmp_path, library):
    diffuscene_boxes(tmp_path / "Bedroom-803_0_000.npz")
    (scene,) = read(tmp_path / "Bedroom-803_0_000.npz", library)
    assert scene.id == "Bedroom-803"
    assert_known(scene)


def physcene_result(path, scene_ids):
    """PhyScene's calc_ckl.py save_result: rooms × slots arrays as lists, raw class channels
    with the empty class last, objectness the empty channel (≥ 0: empty)."""
    names = CLASSES + ["empty"]
    slots = len(KNOWN) + 2
    labels, translations, sizes, angles = (np.zeros((len(scene_ids), slots, d)) for d in (len(names), 3, 3, 1))
    labels[:] = -0.9
    for r in range(len(scene_ids)):
        for k in range(slots):
            if k < len(KNOWN):
                c, centre, size, yaw = KNOWN[k]
                labels[r, k, names.index(c)] = 0.95
                translations[r, k], sizes[r, k] = np.subtract(centre, CENTROID), np.divide(size, 2)
                angles[r, k, 0] = yaw
            else:
                labels[r, k, -1] = 0.97  # an empty slot
    result = {"class_labels": labels.tolist(), "translations": translations.tolist(), "sizes": sizes.tolist(),
              "angles": angles.tolist(), "objfeats_32": np.zeros((len(scene_ids), slots, 32)).tolist(),
              "objectness": labels[:, :, -1:].tolist(), "scene_ids": scene_ids}
    path.write_text(json.dumps(result, indent=4))
    (path.parent / "dataset_stats.txt").write_text(json.dumps({"class_labels": CLASSES}))


def test_a_physcene_result_json_with_floors_from_atiss_rooms(tmp_path, library):
    floors = tmp_path / "data_output"
    write_atiss_room(floors)
    physcene_result(tmp_path / "result.json", ["Bedroom-803", "Bedroom-803"])
    rooms = read(tmp_path / "result.json", library, floors=floors)
    assert [r.id for r in rooms] == ["Bedroom-803-0000", "Bedroom-803-0001"]
    for scene in rooms:
        assert scene.room_type == "bedroom"
        assert_known(scene)
    with pytest.raises(InputError, match="floors=DIR"):
        read(tmp_path / "result.json", library)


def test_a_physcene_room_without_its_floor_fails_alone(tmp_path, library):
    floors = tmp_path / "data_output"
    write_atiss_room(floors)
    physcene_result(tmp_path / "result.json", ["Bedroom-803", "Bedroom-9"])
    good, bad = read_rooms(tmp_path / "result.json", ReadContext(ImportOptions(floors=floors), library, print), None)
    assert good.id == "Bedroom-803" and isinstance(bad, InputError) and "no room 'Bedroom-9'" in str(bad)
    assert bad.room_type == "bedroom"


def layoutgpt_output(path, query_id, per_pixel):
    """run_layoutgpt_3d.py's predictions in pixel mode: full extents, centre from the floor's
    smallest x and z, depth the centre's height, degrees."""
    x0, z0 = min(x for x, _ in FLOOR), min(z for _, z in FLOOR)
    objects = [[c, {"depth": centre[1] * per_pixel, "height": size[1] * per_pixel, "left": (centre[0] - x0) * per_pixel,
                    "length": size[0] * per_pixel, "orientation": math.degrees(yaw),
                    "top": (centre[2] - z0) * per_pixel, "width": size[2] * per_pixel}]
               for c, centre, size, yaw in KNOWN]
    path.write_text(json.dumps([{"iter": 0, "object_list": objects, "prompt": "Condition:\n", "query_id": query_id}],
                               indent=4))


def test_a_layoutgpt_layout_in_pixels_and_in_metres(tmp_path, library):
    floors = tmp_path / "data_output"
    write_atiss_room(floors)
    query = "52e1f54c_Bedroom-803"
    layoutgpt_output(tmp_path / "gpt4.bedroom.k-similar.k_8.px_regular.json", query, 256 / 3.0)
    (scene,) = read(tmp_path / "gpt4.bedroom.k-similar.k_8.px_regular.json", library, floors=floors)
    assert scene.id == query
    assert_known(scene)
    layoutgpt_output(tmp_path / "gpt4.bedroom.k-similar.k_8.m.json", query, 1.0)
    assert_known(read(tmp_path / "gpt4.bedroom.k-similar.k_8.m.json", library, floors=floors)[0])
    layoutgpt_output(tmp_path / "layout.json", query, 1.0)
    with pytest.raises(InputError, match="unit=px or unit=m"):
        read(tmp_path / "layout.json", library, floors=floors)
    with pytest.raises(InputError, match="holds no floor"):
        read(tmp_path / "gpt4.bedroom.k-similar.k_8.m.json", library)


def sceneeval_state(path, sizes):
    """SceneEval's scene state: z up, column-major 4×4 transforms of y-up models whose origin
    is their bottom centre, a Floor and Walls with holes; the models' sizes in a map."""
    to_z_up = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])
    objects, table = [], {}
    for index, (c, centre, size, yaw) in enumerate(KNOWN):
        model = f"objaverse.{index:04d}"
        table[model] = {"size": [s / 2 for s in size], "category": c}  # a model half the size, scaled by 2
        turn = np.array([[math.cos(yaw), 0, math.sin(yaw), 0], [0, 1, 0, 0], [-math.sin(yaw), 0, math.cos(yaw), 0],
                         [0, 0, 0, 1]]) @ np.diag([2.0, 2.0, 2.0, 1.0])
        turn[:3, 3] = (centre[0], centre[1] - size[1] / 2, centre[2])
        matrix = to_z_up @ turn
        objects.append({"index": index, "modelId": model, "transform": {"data": matrix.T.reshape(-1).tolist()}})
    floor = [[x, -z, 0.0] for x, z in FLOOR]
    walls = [{"id": f"wall|bedroom|{k}", "roomId": "bedroom", "type": "Wall", "height": 2.8,
              "points": [floor[k], floor[(k + 1) % 4]],
              "holes": [{"type": "Door", "box": {"min": [0.5, 0.0], "max": [1.4, 2.1]}}] if k == 0 else []}
             for k in range(4)]
    path.write_text(json.dumps({"format": "sceneState", "scene": {
        "version": "scene@1.0.2", "up": [0, 0, 1], "front": [0, 1, 0], "unit": 1.0, "object": objects,
        "arch": {"version": "arch@1.0.2", "elements": [*walls, {"id": "floor", "roomId": "bedroom", "type": "Floor",
                                                                 "points": floor}]}}}, indent=2))
    sizes.write_text(json.dumps(table))


def test_a_sceneeval_scene_state_with_a_sizes_map(tmp_path, library):
    sceneeval_state(tmp_path / "bedroom_0.json", tmp_path / "models.json")
    (scene,) = read(tmp_path / "bedroom_0.json", library, sizes=tmp_path / "models.json")
    assert scene.room_type == "bedroom"
    assert_known(scene)
    (door,) = scene.openings
    start, end, _ = door.span(scene.room)
    assert np.allclose(sorted([tuple(start), tuple(end)]), [(8.5, 18.5), (9.4, 18.5)])
    assert door.height == pytest.approx(2.1)
    with pytest.raises(InputError, match="sizes=FILE"):
        read(tmp_path / "bedroom_0.json", library)


@pytest.mark.parametrize("fmt", sorted(writers()))
def test_an_export_reads_back_as_the_room(fmt, tmp_path, library):
    scenes = [make_source("designer", library).scene(room, 3, 0) for room in ("bedroom", "livingroom")]
    files = writers()[fmt].write(scenes, tmp_path / "out", library)
    target = f"{files[0]}?floors={tmp_path / 'out' / 'rooms'}" if fmt == "layoutgpt" else tmp_path / "out"
    back = {s.id: s for rooms in make_source(f"file:{target}", library).scenes().values() for s in rooms}
    for scene in scenes:
        again = back[scene.id]
        assert again.room_type == scene.room_type and np.allclose(again.room.floor, scene.room.floor)
        assert [o.category for o in again.objects] == [o.category for o in scene.objects]
        for a, b in zip(scene.objects, again.objects):
            assert np.abs(np.subtract(a.position, b.position)).max() < 1e-6 and a.size == pytest.approx(b.size)
            assert abs((a.yaw - b.yaw + math.pi) % (2 * math.pi) - math.pi) < 1e-6
            assert fmt == "layoutgpt" or a.asset == b.asset  # LayoutGPT names no models: retrieved again
        def spans(openings):
            return sorted((o.kind, o.wall, *np.round([o.offset, o.width, o.height, o.sill], 6)) for o in openings)

        assert spans(again.openings) == spans(scene.openings)  # a door's swing and hinge: these formats have none


def test_the_format_is_detected_or_named(tmp_path, library):
    (tmp_path / "odd.json").write_text(json.dumps({"rooms": []}))
    with pytest.raises(InputError, match="not a room file of a known format"):
        read(tmp_path / "odd.json", library)
    sceneeval_state(tmp_path / "bedroom_0.json", tmp_path / "sizes.json")  # sizes.json beside: found
    assert read(tmp_path / "bedroom_0.json", library, format="sceneeval")[0].objects
    with pytest.raises(InputError, match="not a layoutgpt file"):
        read(tmp_path / "bedroom_0.json", library, format="layoutgpt")
    with pytest.raises(InputError, match="unknown file format 'layout-gpt'; did you mean 'layoutgpt'"):
        read(tmp_path / "bedroom_0.json", library, format="layout-gpt")


def test_objects_outside_the_floor_warn_with_the_likely_cause(tmp_path, library):
    # A hand-written box file whose floor is relative to the centroid as well.
    names = np.array(CLASSES)
    np.savez(tmp_path / "room.npz", class_labels=np.array([c for c, *_ in KNOWN]),
             translations=np.array([np.subtract(c, CENTROID) for _, c, _, _ in KNOWN]),
             sizes=np.array([np.divide(s, 2) for _, _, s, _ in KNOWN]), angles=np.array([y for *_, y in KNOWN]),
             class_names=names, floor_plan_vertices=np.array([[x - 10, 0.0, z - 20] for x, z in FLOOR]),
             floor_plan_faces=np.array([[0, 2, 1], [0, 3, 2]]), floor_plan_centroid=CENTROID, scene_type="bedroom")
    warnings = []
    read(tmp_path / "room.npz", library, warnings.append)
    (line,) = warnings
    assert "3 of 3 objects stand outside the floor" in line and "leave the centroid out" in line


def test_file_options_on_the_command_line(tmp_path):
    floors = tmp_path / "data_output"
    write_atiss_room(floors)
    layoutgpt_output(tmp_path / "gpt4.bedroom.px.json", "52e1f54c_Bedroom-803", 256 / 3.0)
    done = cli("gen", "--gen", f"file:{tmp_path / 'gpt4.bedroom.px.json'}?floors={floors}", "--room", "bedroom",
               "--scenes", "1", "--out", tmp_path / "out")
    assert done.returncode == 0, done.stderr
    assert len(list((tmp_path / "out").glob("*.json"))) == 1
    done = cli("gen", "--gen", f"file:{tmp_path / 'gpt4.bedroom.px.json'}?flors={floors}", "--room", "bedroom",
               "--scenes", "1", "--out", tmp_path / "out2")
    assert done.returncode == 2 and "'flors=" in done.stderr and "floors" in done.stderr
    done = cli("export", tmp_path / "out", "--format", "sceneeval", "--out", tmp_path / "se")
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "se" / "sizes.json").is_file()


def holodeck_house(path, sizes):
    """A Holodeck house (AI2-THOR, Unity's left-handed frame): the bedroom of the known room
    and a kitchen; walls as generate_wall_polygon writes them; a door in the bedroom's own
    wall and one whose wall0 is the kitchen's side of the bedroom's east wall."""
    floor = [{"x": x, "y": 0, "z": -z} for x, z in FLOOR]

    def wall(room, name, a, b):
        return {"id": f"wall|{room}|{name}", "roomId": room, "height": 2.7,
                "polygon": [{"x": a[0], "y": 0, "z": a[1]}, {"x": a[0], "y": 2.7, "z": a[1]},
                            {"x": b[0], "y": 2.7, "z": b[1]}, {"x": b[0], "y": 0, "z": b[1]}]}

    corners = [(p["x"], p["z"]) for p in floor]
    walls = [wall("bedroom", str(k), corners[k], corners[(k + 1) % 4]) for k in range(4)]
    walls.append(wall("kitchen", "west", (12.0, -21.5), (12.0, -18.5)))
    objects = [{"assetId": f"asset-{k}", "id": f"{c} ({'bedroom'})", "object_name": f"{c.replace('_', ' ')}-0",
                "roomId": "bedroom", "kinematic": True, "position": {"x": centre[0], "y": centre[1], "z": -centre[2]},
                "rotation": {"x": 0, "y": math.degrees(math.pi - yaw), "z": 0}}
               for k, (c, centre, size, yaw) in enumerate(KNOWN)]
    objects.append({"assetId": "asset-fridge", "id": "fridge (kitchen)", "roomId": "kitchen",
                    "position": {"x": 13.0, "y": 0.9, "z": -20.0}, "rotation": {"x": 0, "y": 0, "z": 0}})
    doors = [{"id": "door|0|bedroom|exterior", "wall0": "wall|bedroom|0", "wall1": "wall|bedroom|0|exterior",
              "holePolygon": [{"x": 0.5, "y": 0, "z": 0}, {"x": 1.4, "y": 2.1, "z": 0}]},
             {"id": "door|1|kitchen|bedroom", "wall0": "wall|kitchen|west", "wall1": "wall|bedroom|1",
              "holePolygon": [{"x": 0.2, "y": 0, "z": 0}, {"x": 1.1, "y": 2.0, "z": 0}]}]
    house = {"rooms": [{"id": "bedroom", "roomType": "bedroom", "floorPolygon": floor},
                       {"id": "kitchen", "roomType": "kitchen",
                        "floorPolygon": [{"x": 12, "y": 0, "z": -18.5}, {"x": 14, "y": 0, "z": -18.5},
                                         {"x": 14, "y": 0, "z": -21.5}, {"x": 12, "y": 0, "z": -21.5}]}],
             "walls": walls, "doors": doors, "windows": [], "objects": objects}
    path.write_text(json.dumps(house, indent=2))
    table = {f"asset-{k}": {"size": list(size)} for k, (_, _, size, _) in enumerate(KNOWN)}
    sizes.write_text(json.dumps({**table, "asset-fridge": {"size": [0.7, 1.8, 0.7]}}))


def test_a_holodeck_house_with_a_sizes_map(tmp_path, library):
    holodeck_house(tmp_path / "house.json", tmp_path / "sizes.json")
    warnings = []
    (scene,) = read(tmp_path / "house.json", library, warnings.append, sizes=tmp_path / "sizes.json")
    assert scene.id == "house-bedroom" and scene.room_type == "bedroom"
    assert_known(scene)
    spans = sorted(tuple(np.round(np.concatenate(o.span(scene.room)[:2]), 6)) for o in scene.openings)
    assert spans == [(8.5, 18.5, 9.4, 18.5), (12.0, 20.4, 12.0, 21.3)]
    assert any("left out 1 kitchen" in w for w in warnings)
    (tmp_path / "sizes.json").write_text(json.dumps({"asset-0": {"size": [1, 1, 1]}}))
    with pytest.raises(InputError, match="3 assets have no size"):
        read(tmp_path / "house.json", library, sizes=tmp_path / "sizes.json")
    with pytest.raises(InputError, match="give sizes=FILE"):
        read(tmp_path / "house.json", library)


def test_an_instructscene_box_dump_takes_its_floor_from_the_room_it_names(tmp_path, library):
    # InstructScene's rooms have no floor: the lines docs/importing.md gives write its boxes
    # (one-hot over the object types and the empty node) with the room's scene_uid.
    floors = tmp_path / "data_output"
    write_atiss_room(floors)
    labels = np.zeros((len(KNOWN), len(CLASSES) + 1))
    labels[np.arange(len(KNOWN)), [CLASSES.index(c) for c, *_ in KNOWN]] = 1
    np.savez(tmp_path / "0000_00@52e1f54c_Bedroom-803.npz", class_labels=labels,
             translations=np.array([np.subtract(c, CENTROID) for _, c, _, _ in KNOWN]),
             sizes=np.array([np.divide(s, 2) for _, _, s, _ in KNOWN]), angles=np.array([[y] for *_, y in KNOWN]),
             class_names=np.array(CLASSES), scene_uid="52e1f54c_Bedroom-803")
    (scene,) = read(tmp_path / "0000_00@52e1f54c_Bedroom-803.npz", library, floors=floors)
    assert scene.room_type == "bedroom"
    assert_known(scene)
    with pytest.raises(InputError, match="needs floors=DIR"):
        read(tmp_path / "0000_00@52e1f54c_Bedroom-803.npz", library)


def test_the_docs_worked_files_import_as_they_say(tmp_path, library):
    # docs/importing.md's worked files, each the same bed: its box centred at (9, 0.5, 19.7), 1.6 × 1.0 × 2.0 m.
    from tests.conftest import REPO

    text = (REPO / "docs" / "importing.md").read_text()
    blocks = re.findall(r"```json\n(.*?)```", text, re.S)
    physcene, layoutgpt, sceneeval, holodeck = (json.loads(b) for b in blocks)
    floors = tmp_path / "data_output"
    write_atiss_room(floors)
    (tmp_path / "dataset_stats.txt").write_text(json.dumps({"class_labels": CLASSES}))
    (tmp_path / "result.json").write_text(json.dumps(physcene))
    (tmp_path / "gpt4.bedroom.px.json").write_text(json.dumps(layoutgpt))
    (tmp_path / "state.json").write_text(json.dumps(sceneeval))
    (tmp_path / "sizes.json").write_text(json.dumps({"objaverse.bed01": {"size": [1.6, 1.0, 2.0],
                                                                         "category": "double_bed"}}))
    (tmp_path / "house.json").write_text(json.dumps(holodeck))
    (tmp_path / "thor.json").write_text(json.dumps({"Bed_12": {"size": [1.6, 1.0, 2.0]}}))
    scenes = [read(tmp_path / "result.json", library, floors=floors)[0],
              read(tmp_path / "gpt4.bedroom.px.json", library, floors=floors)[0],
              read(tmp_path / "state.json", library)[0],
              read(tmp_path / "house.json", library, sizes=tmp_path / "thor.json")[0]]
    for scene in scenes:
        (bed,) = scene.objects
        assert bed.category == "double_bed" and abs(bed.yaw) < 1e-4
        assert np.abs(np.subtract(bed.position, (9.0, 0.0, 19.7))).max() < 2e-3
        assert np.abs(np.subtract(bed.size, (1.6, 1.0, 2.0))).max() < 2e-3
        assert sorted(map(tuple, scene.room.vertices.tolist())) == sorted(FLOOR)


def test_one_room_file_is_the_floor_of_a_layout_that_names_another(tmp_path, library):
    floors = tmp_path / "data_output"
    write_atiss_room(floors)
    layoutgpt_output(tmp_path / "gpt4.bedroom.m.json", "my-own-room", 1.0)
    (scene,) = read(tmp_path / "gpt4.bedroom.m.json", library, floors=floors / "52e1f54c_Bedroom-803" / "boxes.npz")
    assert_known(scene)
    with pytest.raises(InputError, match="no room 'my-own-room'"):
        read(tmp_path / "gpt4.bedroom.m.json", library, floors=floors)
