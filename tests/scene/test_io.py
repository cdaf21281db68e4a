import json
import math

import pytest

from haisor_bench.cli import main
from haisor_bench.errors import SceneFormatError
from haisor_bench.scene import Object, Opening, Room, Scene, load_scene, save_scene
from tests.conftest import cli

GOOD = {
    "format": "haisor-scene/1",
    "id": "bedroom-00042",
    "room_type": "bedroom",
    "floor": [[0.0, 0.0], [4.0, 0.0], [4.0, 3.5], [0.0, 3.5]],
    "objects": [
        {"id": "double_bed_0", "category": "double_bed", "asset": None,
         "position": [2.0, 0.0, 1.2], "yaw": 0.0, "size": [1.8, 1.0, 2.1]},
        {"id": "nightstand_0", "category": "nightstand", "asset": "nightstand-01",
         "position": [0.8, 0.0, 0.3], "yaw": 0.0, "size": [0.45, 0.55, 0.4]},
    ],
    "openings": [
        {"id": "door_0", "kind": "door", "wall": 0, "offset": 1.2, "width": 0.9, "height": 2.1,
         "swing": "in", "hinge": "start"},
        {"id": "window_0", "kind": "window", "wall": 2, "offset": 0.5, "width": 1.2, "height": 1.2, "sill": 0.9},
    ],
}


def test_round_trip_is_exact(tmp_path):
    scene = Scene(
        id="r", room_type="livingroom",
        room=Room(((0.0, 0.0), (5.1, 0.0), (5.1, 2.0), (2.0, 2.0), (2.0, 4.3), (0.0, 4.3))),
        objects=(Object("sofa_0", "sofa", (0.1 + 0.2, 0.0, 1.0 / 3.0), math.pi / 7, (2.1, 0.88, 0.92), "sofa-02"),
                 Object("box", "cabinet", (4.0, 0.0, 1.0), -1.25, (0.8, 0.9, 0.4), None)),
        openings=(Opening("door_0", "door", 3, 0.1 + 0.2, 0.9, 2.1, swing="out", hinge="end"),
                  Opening("window_0", "window", 0, 1.0 / 3.0, 1.4, 1.2, sill=0.85)),
    )
    path = tmp_path / "scene.json"
    save_scene(scene, path)
    assert load_scene(path) == scene
    first = path.read_text()
    save_scene(load_scene(path), path)
    assert path.read_text() == first


def test_reads_the_design_example(tmp_path):
    path = tmp_path / "s.json"
    path.write_text(json.dumps(GOOD))
    scene = load_scene(path)
    assert scene.room.area == pytest.approx(14.0)
    assert [o.id for o in scene.objects] == ["double_bed_0", "nightstand_0"]
    assert scene.object("nightstand_0").asset == "nightstand-01"
    door, window = scene.openings
    assert (door.kind, door.swing, door.hinge, window.sill) == ("door", "in", "start", 0.9)
    start, end, inward = door.span(scene.room)
    assert start.tolist() == [1.2, 0.0] and end.tolist() == pytest.approx([2.1, 0.0]) and inward.tolist() == [0, 1]


def test_a_scene_without_openings_is_written_as_before(tmp_path):
    data = {k: v for k, v in GOOD.items() if k != "openings"}
    path = tmp_path / "s.json"
    path.write_text(json.dumps(data))
    scene = load_scene(path)
    assert scene.openings == ()
    save_scene(scene, path)
    assert "openings" not in json.loads(path.read_text())


def _with(**changes):
    data = json.loads(json.dumps(GOOD))
    for key, value in changes.items():
        target = data
        for prefix, entry in (("op_", data["openings"][0]), ("obj_", data["objects"][1])):
            if key.startswith(prefix):
                target, key = entry, key.removeprefix(prefix)
        if value is _DELETE:
            del target[key]
        else:
            target[key] = value
    return data


_DELETE = object()

DOOR = 'opening "door_0"'
# (case, document or raw text, object id (or 'opening "ID"') named in the message or None, field or None)
BAD = [
    ("invalid json", '{"format": "haisor-scene/1",', None, None),
    ("top level list", "[]", None, None),
    ("wrong format", _with(format="haisor-scene/2"), None, "format"),
    ("unknown top key", _with(extra=1), None, "extra"),
    ("missing top key", _with(objects=_DELETE), None, "objects"),
    ("unknown room type", _with(room_type="garage"), None, "room_type"),
    ("objects not a list", _with(objects={}), None, "objects"),
    ("unknown object key", _with(obj_colour="red"), "nightstand_0", "colour"),
    ("missing object key", _with(obj_yaw=_DELETE), "nightstand_0", "yaw"),
    ("position wrong type", _with(obj_position="0 0 0"), "nightstand_0", "position"),
    ("position wrong length", _with(obj_position=[1.0, 2.0]), "nightstand_0", "position"),
    ("yaw string", _with(obj_yaw="0"), "nightstand_0", "yaw"),
    ("yaw boolean", _with(obj_yaw=True), "nightstand_0", "yaw"),
    ("category not a string", _with(obj_category=3), "nightstand_0", "category"),
    ("id not a string", _with(obj_id=7), "#1", "id"),
    ("scene id a path", _with(id="../../../x"), None, "id"),
    ("object id with a slash", _with(obj_id="a/b"), "a/b", "id"),
    ("object id a dot-name", _with(obj_id=".."), "..", "id"),
    ("floor not a list", _with(floor="square"), None, "floor"),
    ("floor two vertices", _with(floor=[[0, 0], [1, 0]]), None, "floor"),
    ("floor bow tie", _with(floor=[[0, 0], [4, 3], [4, 0], [0, 3]]), None, "floor"),
    ("floor repeated vertex", _with(floor=[[0, 0], [4, 0], [4, 0], [4, 3], [0, 3]]), None, "floor"),
    ("floor clockwise", _with(floor=[[0, 0], [0, 3], [4, 3], [4, 0]]), None, "floor"),
    ("nan position", _with(obj_position=[float("nan"), 0.0, 0.0]), "nightstand_0", "position"),
    ("infinite yaw", _with(obj_yaw=float("inf")), "nightstand_0", "yaw"),
    ("absurd position", _with(obj_position=[5000.0, 0.0, 0.0]), "nightstand_0", "position"),
    ("absurd floor", _with(floor=[[0, 0], [4000, 0], [4000, 3], [0, 3]]), None, "floor"),
    ("zero size", _with(obj_size=[0.45, 0.0, 0.4]), "nightstand_0", "size"),
    ("negative size", _with(obj_size=[-0.45, 0.55, 0.4]), "nightstand_0", "size"),
    ("duplicate id", _with(obj_id="double_bed_0"), "double_bed_0", "id"),
    ("unknown category", _with(obj_category="spaceship"), "nightstand_0", "category"),
    ("unknown asset", _with(obj_asset="no-such-model"), "nightstand_0", "asset"),
    ("yaw in degrees", _with(obj_yaw=90.0), "nightstand_0", "yaw"),
    ("size too small to be real", _with(obj_size=[0.45, 1e-300, 0.4]), "nightstand_0", "size"),
    ("object below the floor", _with(obj_position=[0.8, -0.5, 0.3]), "nightstand_0", "position"),
    ("floor of thousands of vertices", _with(floor=[[4 + 2 * math.cos(a), 4 + 2 * math.sin(a)] for a in
                                                    (2 * math.pi * k / 5000 for k in range(5000))]), None, "floor"),
    ("integer of hundreds of digits", _with(obj_yaw=10 ** 400), "nightstand_0", "yaw"),
    ("integer past the parser's digit limit", '{"format": ' + "9" * 5000 + "}", None, None),
    ("not UTF-8", b'{"format": "haisor-scene/1", "id": "\xff\xfe"}', None, None),
    ("binary", bytes(range(256)) * 4, None, None),
    ("nested a thousand deep", "[" * 100_000 + "]" * 100_000, None, None),
    ("larger than any scene", " " * 10_000_001, None, None),
    ("openings not a list", _with(openings={}), None, "openings"),
    ("opening of no known kind", _with(op_kind="vent"), DOOR, "kind"),
    ("opening without a kind", _with(op_kind=_DELETE), DOOR, "kind"),
    ("opening on no wall of the floor", _with(op_wall=4), DOOR, "wall"),
    ("opening wall not an integer", _with(op_wall=1.0), DOOR, "wall"),
    ("opening past its wall's end", _with(op_offset=3.5), DOOR, "offset"),
    ("opening before its wall's start", _with(op_offset=-0.1), DOOR, "offset"),
    ("opening of no width", _with(op_width=0.0), DOOR, "width"),
    ("opening of absurd height", _with(op_height=1e9), DOOR, "height"),
    ("door swinging sideways", _with(op_swing="sideways"), DOOR, "swing"),
    ("door hinged in the middle", _with(op_hinge="middle"), DOOR, "hinge"),
    ("door without a hinge", _with(op_hinge=_DELETE), DOOR, "hinge"),
    ("door with a sill", _with(op_sill=0.5), DOOR, "sill"),
    ("opening id a path", _with(op_id="../door"), 'opening "../door"', "id"),
    ("duplicate opening id", _with(openings=[GOOD["openings"][0], dict(GOOD["openings"][1], id="door_0")]),
     DOOR, "id"),
    ("window below the floor", _with(openings=[dict(GOOD["openings"][1], sill=-0.2)]), 'opening "window_0"', "sill"),
    ("overlapping openings", _with(openings=[GOOD["openings"][0], dict(GOOD["openings"][1], wall=0, offset=1.9)]),
     'opening "window_0"', "offset"),
]


@pytest.mark.parametrize("case, doc, object_id, field", BAD, ids=[b[0] for b in BAD])
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, case, doc, object_id, field):
    path = tmp_path / "bad.json"
    if isinstance(doc, bytes):
        path.write_bytes(doc)
    else:
        path.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    assert main(["validate", str(path)]) == 2
    *problems, summary = capsys.readouterr().err.strip().splitlines()
    assert summary == "1 of 1 files invalid" and len(problems) == 1, problems
    line = problems[0]
    assert line.startswith("error: ") and "Traceback" not in line
    assert str(path) in line
    if object_id is not None:
        assert (object_id if object_id.startswith("opening ") else f'object "{object_id}"') in line
    if field is not None:
        assert f'field "{field}"' in line


def test_bad_input_through_a_real_process(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(_with(obj_size=[0.45, -1.0, 0.4])))
    result = cli("validate", path)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 2 and "Traceback" not in result.stderr
    assert 'object "nightstand_0": field "size"' in result.stderr
    assert cli("validate", tmp_path / "missing.json").returncode == 2


def test_validate_reports_every_problem_of_every_file(tmp_path, capsys):
    good, bad, worse = tmp_path / "good.json", tmp_path / "bad.json", tmp_path / "worse.json"
    good.write_text(json.dumps(GOOD))
    bad.write_text(json.dumps(_with(obj_yaw=90.0)))
    doc = _with(id="../x", room_type="garage", obj_size=[0.4, 0.0, 0.4], obj_colour="red")
    doc["objects"][0]["category"] = "spaceship"
    worse.write_text(json.dumps(doc))
    assert main(["validate", str(bad), str(good), str(worse)]) == 2
    out = capsys.readouterr()
    assert out.out.strip() == f"{good}: ok (bedroom, 2 objects)"
    *problems, summary = out.err.strip().splitlines()
    assert summary == "2 of 3 files invalid"
    assert [p for p in problems if str(bad) in p] == [p for p in problems if 'field "yaw"' in p]
    fields = sorted(p.split("field ")[1].split(":")[0] for p in problems if str(worse) in p)
    assert fields == ['"category"', '"colour"', '"id"', '"room_type"', '"size"']
    with pytest.raises(SceneFormatError) as caught:
        load_scene(worse)
    assert len(caught.value.problems) == 5 and str(caught.value).count(str(worse)) == 5


def test_duplicate_json_key_is_rejected(tmp_path):
    path = tmp_path / "dup.json"
    path.write_text('{"format": "haisor-scene/1", "format": "haisor-scene/1"}')
    with pytest.raises(SceneFormatError, match="duplicate key"):
        load_scene(path)


def test_invalid_scene_is_never_half_written(tmp_path):
    good = load_scene_from(tmp_path, GOOD)
    target = tmp_path / "out.json"
    bad = Scene(good.id, good.room_type, good.room,
                                (Object("x", "chair", (0.0, 0.0, 0.0), float("nan"), (1.0, 1.0, 1.0)),))
    with pytest.raises(SceneFormatError, match='field "yaw"'):
        save_scene(bad, target)
    assert not target.exists()
    save_scene(good, target)
    before = target.read_text()
    with pytest.raises(SceneFormatError):
        save_scene(bad, target)
    assert target.read_text() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in.json", "out.json"]


def test_written_files_are_readable_by_others_as_the_umask_allows(tmp_path):
    import os
    import stat

    target = tmp_path / "out.json"
    save_scene(load_scene_from(tmp_path, GOOD), target)
    assert stat.S_IMODE(target.stat().st_mode) == stat.S_IMODE((tmp_path / "in.json").stat().st_mode)
    mask = os.umask(0o077)
    try:
        save_scene(load_scene(target), tmp_path / "private.json")
    finally:
        os.umask(mask)
    assert stat.S_IMODE((tmp_path / "private.json").stat().st_mode) == 0o600


def load_scene_from(tmp_path, doc):
    path = tmp_path / "in.json"
    path.write_text(json.dumps(doc))
    return load_scene(path)


def test_other_asset_library_is_honoured(tmp_path, fixtures):
    path = tmp_path / "s.json"
    path.write_text(json.dumps(_with(obj_asset="92001")))
    with pytest.raises(SceneFormatError, match="unknown asset"):
        load_scene(path)
    assert load_scene(path, asset_ids={"92001"}).object("nightstand_0").asset == "92001"
    assert main(["validate", str(path), "--assets", str(fixtures / "partnet_mobility")]) == 0


def test_validate_takes_folders(tmp_path, capsys):
    (tmp_path / "rooms" / "more").mkdir(parents=True)
    (tmp_path / "rooms" / "a.json").write_text(json.dumps(GOOD))
    (tmp_path / "rooms" / "more" / "b.json").write_text(json.dumps(_with(obj_yaw=90.0)))
    (tmp_path / "rooms" / "notes.txt").write_text("not a scene")
    assert main(["validate", str(tmp_path / "rooms")]) == 2
    out = capsys.readouterr()
    assert out.out.strip() == f"{tmp_path / 'rooms' / 'a.json'}: ok (bedroom, 2 objects)"
    assert out.err.strip().splitlines()[-1] == "1 of 2 files invalid"
    (tmp_path / "empty").mkdir()
    assert main(["validate", str(tmp_path / "empty")]) == 2
    assert "a folder without .json files" in capsys.readouterr().err
