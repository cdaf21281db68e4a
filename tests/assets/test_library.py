import filecmp
import json

import numpy as np
import pytest

from haisor_bench.assets import AssetLibrary, partnet_category
from haisor_bench.paths import bundled_library_dir
from haisor_bench.scene import CATEGORIES, Object
from tests.conftest import cli


def test_bundled_library_covers_every_category(library):
    counts = {c: len(library.ids_of(c)) for c in CATEGORIES}
    assert all(n >= 3 for n in counts.values()), counts
    assert len(library.ids) >= 60
    articulated = [i for i in library.ids if library.model(i).n_movable > 0]
    assert len(articulated) >= 30
    for category in ("nightstand", "dresser", "wardrobe", "cabinet", "tv_stand", "desk",
                     "dressing_table"):
        assert all(library.model(i).n_movable for i in library.ids_of(category)
                   if category != "desk" or i != "desk-03")


def test_size_variants_differ(library):
    for category in CATEGORIES:
        sizes = {tuple(np.round(library.model(i).size, 2)) for i in library.ids_of(category)}
        assert len(sizes) == len(library.ids_of(category)), category


def test_models_are_made_of_real_parts(library):
    for model_id in library.ids:
        folder = library.directory / model_id
        entries = json.loads((folder / "mobility_v2.json").read_text())
        objs = list((folder / "textured_objs").glob("*.obj"))
        assert len(objs) >= 2, model_id
        for entry in entries:
            if entry["joint"] in ("hinge", "slider"):
                names = {p["name"] for p in entry["parts"]}
                assert "handle" in names, f"{model_id} link_{entry['id']} has no handle"
        for part in library.model(model_id).parts:
            if part.movable:
                assert part.joint.travel > 0


def test_build_reproduces_the_committed_library(tmp_path):
    out = tmp_path / "lib"
    result = cli("assets", "build", "--out", out)
    assert result.returncode == 0, result.stderr
    committed = bundled_library_dir()
    cmp = filecmp.dircmp(out, committed)
    assert sorted(cmp.left_only + cmp.right_only) == []
    for model_id in cmp.common_dirs:
        sub = filecmp.dircmp(out / model_id, committed / model_id)
        assert not (sub.left_only or sub.right_only or sub.diff_files), model_id
        objs = filecmp.dircmp(out / model_id / "textured_objs", committed / model_id / "textured_objs")
        assert not (objs.left_only or objs.right_only), model_id
        _, mismatch, errors = filecmp.cmpfiles(out / model_id / "textured_objs",
                                               committed / model_id / "textured_objs",
                                               objs.common_files, shallow=False)
        assert not mismatch and not errors, model_id


def test_list_json(fixtures):
    result = cli("assets", "list", "--json")
    assert result.returncode == 0, result.stderr
    rows = json.loads(result.stdout)
    assert len(rows) >= 60
    assert all(set(r) == {"id", "category", "size", "n_movable"} for r in rows)
    other = cli("assets", "list", "--json", "--assets", fixtures / "partnet_mobility")
    rows = {r["id"]: r for r in json.loads(other.stdout)}
    assert rows["92001"]["category"] == "cabinet" and rows["92001"]["n_movable"] == 2
    assert rows["8102"]["category"] == "dining_table"


def test_parts_are_stretched_to_the_object(library):
    for model_id in ["dresser-02", "desk-02", "sofa-04", "92001"][:3]:
        model = library.model(model_id)
        size = (model.size[0] * 1.3, model.size[1] * 0.8, model.size[2] * 1.1)
        parts = library.parts(Object("o", model.category, (0, 0, 0), 0.0, size, model_id))
        lo = np.min([np.subtract(p.center, np.divide(p.extent, 2)) for p in parts], axis=0)
        hi = np.max([np.add(p.center, np.divide(p.extent, 2)) for p in parts], axis=0)
        assert hi - lo == pytest.approx(size)
        assert lo[1] == pytest.approx(0.0) and (lo[0] + hi[0]) / 2 == pytest.approx(0.0)
        for original, stretched in zip(model.parts, parts):
            if original.joint is not None and original.joint.type == "slider":
                assert stretched.joint.limit[1] == pytest.approx(original.joint.limit[1] * 1.1)
    box = library.parts(Object("b", "sofa", (0, 0, 0), 0.0, (2.0, 0.8, 0.9), None))
    assert len(box) == 1 and box[0].extent == (2.0, 0.8, 0.9) and box[0].center == (0, 0.4, 0)


def test_other_library(fixtures):
    lib = AssetLibrary(fixtures / "partnet_mobility")
    assert lib.ids == {"92001", "8101", "8102"}
    assert lib.ids_of("cabinet") == ["8101", "92001"]


@pytest.mark.parametrize("cat, size, hinges, sliders, expected", [
    ("StorageFurniture", (0.5, 2.0, 0.5), 2, 0, "wardrobe"),
    ("StorageFurniture", (1.0, 0.4, 0.4), 2, 1, "tv_stand"),
    ("StorageFurniture", (1.0, 0.7, 0.5), 0, 6, "dresser"),
    ("StorageFurniture", (0.5, 0.6, 0.4), 0, 2, "nightstand"),
    ("StorageFurniture", (1.0, 0.7, 0.43), 1, 1, "cabinet"),
    ("StorageFurniture", (0.8, 1.9, 0.3), 0, 0, "bookshelf"),
    ("Table", (1.0, 0.4, 0.6), 0, 0, "coffee_table"),
    ("Table", (0.5, 0.55, 0.5), 0, 0, "side_table"),
    ("Table", (1.2, 0.75, 0.6), 0, 2, "desk"),
    ("FoldingChair", (0.4, 0.8, 0.4), 0, 0, "chair"),
    ("Lamp", (0.3, 1.6, 0.3), 0, 0, "floor_lamp"),
    ("Lamp", (0.3, 0.5, 0.3), 0, 0, None),
    ("Refrigerator", (0.7, 1.8, 0.7), 2, 0, None),
])
def test_partnet_category_mapping(cat, size, hinges, sliders, expected):
    assert partnet_category(cat, size, hinges, sliders) == expected
