"""Mutated URDF files of a real model through the loader: a whole model or one AssetError
naming the file, never another exception."""

import re
import shutil

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from haisor_bench.assets import load_partnet_model
from haisor_bench.errors import AssetError
from tests.conftest import FIXTURES, fuzz_case

URDF = (FIXTURES / "partnet_mobility" / "92001" / "mobility.urdf").read_text()
ATTRIBUTES = [m.span(1) for m in re.finditer(r'="([^"]*)"', URDF)]  # every attribute value
ODD = st.one_of(st.text(max_size=12), st.sampled_from([
    "nan", "inf", "-1e400", "1 2", "1 2 3 4", "", "0 0 0", "floating", "ball", "planar", "link_9",
    "../../x.obj", "/etc/hostname", "1e-300 0 0", "2.094395102 0", "\u00e9"]))


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(changes=st.lists(st.tuples(st.sampled_from(ATTRIBUTES), ODD), min_size=1, max_size=3))
def test_a_mutated_urdf_is_a_whole_model_or_one_asset_error(tmp_path, changes):
    model_dir = tmp_path / "m"
    if not model_dir.exists():
        shutil.copytree(FIXTURES / "partnet_mobility" / "92001", model_dir)
    text = URDF
    for (start, end), value in sorted(changes, key=lambda c: -c[0][0]):
        text = text[:start] + value.replace('"', "'").replace("<", "").replace("&", "") + text[end:]
    (model_dir / "mobility.urdf").write_text(text)
    with fuzz_case("URDF model folders") as case:
        try:
            model = load_partnet_model(model_dir)
        except AssetError as exc:
            case.rejected()
            assert str(model_dir) in str(exc) and "\n" not in str(exc)
        else:
            for part in model.parts:
                assert np.all(np.isfinite(part.extent)) and np.all(np.asarray(part.extent) > 0)
                if part.joint is not None:
                    assert np.all(np.isfinite(part.joint.limit)) and part.joint.limit[0] <= part.joint.limit[1]
