"""Names from data (scene ids, agent names) never become paths outside their folder."""

import pytest

from haisor_bench.errors import InputError
from haisor_bench.paths import inside, within


def test_a_name_from_data_stays_in_its_folder(tmp_path):
    assert inside(tmp_path, "atiss-bedroom-0-00001", ".json") == tmp_path / "atiss-bedroom-0-00001.json"
    for bad in ("../../../x", "a/b", "..", ".hidden", "-rf", "", "x" * 129, "C:\\\\x", "a\\nb"):
        with pytest.raises(InputError, match="cannot name a file in"):
            inside(tmp_path, bad, ".png")


def test_a_relative_path_from_data_stays_in_its_folder(tmp_path):
    (tmp_path / "m" / "textured_objs").mkdir(parents=True)
    assert within(tmp_path / "m", "textured_objs/a.obj") == (tmp_path / "m" / "textured_objs" / "a.obj").resolve()
    for bad in ("../a.obj", "textured_objs/../../a.obj", str(tmp_path / "a.obj")):
        with pytest.raises(InputError, match="points outside"):
            within(tmp_path / "m", bad)
