"""Broken model folders: every one is an AssetError naming its file (never a traceback, never
a model loaded wrong), and a library with one skips it and says so."""

import json
import shutil

import pytest

from haisor_bench.assets import AssetLibrary, load_partnet_model
from haisor_bench.errors import AssetError
from tests.conftest import cli


def _urdf(old, new):
    return "mobility.urdf", lambda text: text.replace(old, new, 1)


def _json(name, change):
    return name, lambda text: json.dumps(change(json.loads(text)))


def _jointdata_list(entries):
    entries[0]["jointData"] = [1, 2]
    entries[0]["joint"] = "hinge"
    return entries


BROKEN = [
    ("text for a number", *_urdf('<origin xyz="0.5 0 0.2"/>', '<origin xyz="half 0 0.2"/>'), "joint 'joint_0'"),
    ("a joint without a child", *_urdf('<child link="link_0"/>', ""), "needs a parent and a child"),
    ("a joint of an unknown link", *_urdf('<child link="link_0"/>', '<child link="link_9"/>'), "does not have"),
    ("a floating joint", *_urdf('type="revolute"', 'type="floating"'), "type 'floating' is not supported"),
    ("a ball joint", *_urdf('type="revolute"', 'type="ball"'), "type 'ball' is not supported"),
    ("a NaN limit", *_urdf('upper="2.094395102"', 'upper="nan"'), "not finite"),
    ("a zero axis", *_urdf('<axis xyz="0 1 0"/>', '<axis xyz="0 0 0"/>'), "axis is zero"),
    ("an axis of two numbers", *_urdf('<axis xyz="0 1 0"/>', '<axis xyz="0 1"/>'), "not three"),
    ("non-UTF-8 JSON", "meta.json", lambda text: "\udcff", "cannot read JSON"),
    ("a list for an object", *_json("meta.json", lambda meta: [meta]), "expected a JSON object"),
    ("a list for joint data", *_json("mobility_v2.json", _jointdata_list), None),
    ("an annotation that contradicts the URDF",
     *_json("mobility_v2.json", lambda entries: [dict(e, joint="hinge") if e.get("joint") == "slider" else e
                                                 for e in entries]), "is annotated 'hinge', but its URDF joint"),
    ("text for a bounding box", *_json("bounding_box.json", lambda box: {"min": ["a", 0, 0], "max": [1, 1, 1]}),
     None),
]


def _broken_copy(tmp_path, fixtures, name, change):
    dst = tmp_path / "lib" / "broken"
    shutil.copytree(fixtures / "partnet_mobility" / "92001", dst)
    path = dst / name
    text = change(path.read_text(encoding="utf-8"))
    path.write_bytes(text.encode("utf-8", "surrogateescape"))
    return dst


@pytest.mark.parametrize("case, name, change, message", BROKEN, ids=[b[0] for b in BROKEN])
def test_a_broken_model_is_an_asset_error_naming_its_file(tmp_path, fixtures, case, name, change, message):
    dst = _broken_copy(tmp_path, fixtures, name, change)
    try:
        model = load_partnet_model(dst)
    except AssetError as exc:
        assert str(dst) in str(exc) and (message is None or message in str(exc)), str(exc)
    else:  # a mutation the loader may accept must leave a model that is whole
        assert message is None and model.parts and all(p.extent[0] > 0 for p in model.parts), case


def test_a_library_with_a_broken_model_skips_it_and_says_so(tmp_path, fixtures):
    dst = _broken_copy(tmp_path, fixtures, "mobility.urdf", BROKEN[3][2])
    shutil.copytree(fixtures / "partnet_mobility" / "92001", tmp_path / "lib" / "good")
    bad_meta = _broken_copy(tmp_path / "other", fixtures, "meta.json", BROKEN[9][2])
    shutil.move(bad_meta, tmp_path / "lib" / "unreadable")
    library = AssetLibrary(tmp_path / "lib")
    assert "good" in library.ids and "unreadable" in library.broken
    with pytest.raises(AssetError, match="expected a JSON object"):
        library.model("unreadable")
    listing = cli("assets", "list", "--assets", tmp_path / "lib")
    assert listing.returncode == 2 and "good" in listing.stdout and "broken" not in listing.stdout.split("models in")[0]
    assert f"{dst / 'mobility.urdf'}" in listing.stderr and "2 model folders cannot be read" in listing.stderr


def _random_bytes(text):
    import random

    return bytes(random.Random(0).randrange(256) for _ in range(4000)).decode("utf-8", "surrogateescape")


FLAWED = [  # (case, file, change, what is refused or assumed, refused?)
    ("a slider whose upper limit is 1e9 m", *_urdf('upper="0.3"', 'upper="1e9"'), "slides 1e+09 m, further than", True),
    ("limits that disagree with mobility_v2.json by metres",
     *_urdf('upper="0.3"', 'upper="5"'), "slides 5 m, further than the whole model", True),
    ("an OBJ of random bytes", "textured_objs/original-1.obj", _random_bytes, "not Wavefront OBJ text", True),
    ("a joint with zero travel", *_urdf('upper="0.3"', 'upper="0"'), "has no travel (0..0 m): taken as a fixed part",
     False),
    ("reversed limits", *_urdf('<limit lower="0" upper="0.3"/>', '<limit lower="0.3" upper="0"/>'),
     "gives its limits upper first (0.3 > 0 m): swapped", False),
    ("limits that disagree with mobility_v2.json",
     *_urdf('upper="0.3"', 'upper="0.28"'), "moves 0..0.28 m, mobility_v2.json says 0..0.3: the URDF's limits used",
     False),
]


@pytest.mark.parametrize("case, name, change, message, refused", FLAWED, ids=[f[0] for f in FLAWED])
def test_a_flawed_model_is_refused_or_loaded_with_one_warning_saying_what_was_assumed(
        tmp_path, fixtures, case, name, change, message, refused):
    dst = _broken_copy(tmp_path, fixtures, name, change)
    if refused:
        with pytest.raises(AssetError) as caught:
            load_partnet_model(dst)
        assert str(dst) in str(caught.value) and message in str(caught.value) and "\n" not in str(caught.value)
        return
    model = load_partnet_model(dst)
    assert len(model.warnings) == 1 and message in model.warnings[0] and str(dst) in model.warnings[0]
    sliders = [p for p in model.parts if p.joint is not None and p.joint.type == "slider"]
    assert sliders == [] if "no travel" in message else sliders[0].joint.limit == pytest.approx((0.0, 0.3 - 0.02 * (
        "disagree" in case)))
    warned = []
    library = AssetLibrary(dst.parent, warn=warned.append)
    library.model("broken")
    library.model("broken")
    assert warned == list(model.warnings)  # once, when it loads
    inspected = cli("assets", "inspect", dst)
    assert inspected.returncode == 0 and inspected.stderr.strip() == f"warning: {model.warnings[0]}"


def test_a_model_without_meta_json_is_left_out_and_the_library_says_so(tmp_path, fixtures):
    shutil.copytree(fixtures / "partnet_mobility" / "92001", tmp_path / "lib" / "good")
    (_broken_copy(tmp_path, fixtures, "meta.json", lambda text: text) / "meta.json").unlink()
    warned = []
    library = AssetLibrary(tmp_path / "lib", warn=warned.append)
    assert library.ids == {"good"} and "missing, so the model's category is unknown" in library.broken["broken"]
    assert len(warned) == 1 and "1 model folder cannot be read and is left out" in warned[0]
    with pytest.raises(AssetError, match="category is unknown"):
        library.model("broken")
