"""Mutated scene files by the hundred through load_scene and compute_metrics: a valid file or
one SceneFormatError, never another exception, never a hang."""

import json
import time

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from haisor_bench.errors import SceneFormatError
from haisor_bench.metrics import compute_metrics
from haisor_bench.scene import load_scene
from tests.scene.test_io import GOOD

# Values a field may be replaced with: other types, edge numbers, huge and deep structures.
ODD = st.one_of(
    st.none(), st.booleans(), st.integers(min_value=-10 ** 400, max_value=10 ** 400),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=40),
    st.just(1e-300), st.just(-0.0), st.just("../../../x"), st.just([]), st.just({}),
    st.just([[0, 0]] * 300), st.recursive(st.integers(), lambda inner: st.lists(inner, max_size=3), max_leaves=20),
)


def _paths(doc, prefix=()):
    """Every (path, value) of a decoded JSON document."""
    yield prefix, doc
    if isinstance(doc, dict):
        for key, value in doc.items():
            yield from _paths(value, prefix + (key,))
    elif isinstance(doc, list):
        for index, value in enumerate(doc):
            yield from _paths(value, prefix + (index,))


PATHS = [path for path, _ in _paths(GOOD) if path]


def _set(doc, path, value):
    doc = json.loads(json.dumps(doc))
    node = doc
    for key in path[:-1]:
        node = node[key]
    if value is _DELETE:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return doc


_DELETE = object()
MUTATION = st.tuples(st.sampled_from(PATHS), st.one_of(ODD, st.just(_DELETE)))


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(mutations=st.lists(MUTATION, min_size=1, max_size=3), as_bytes=st.booleans(), cut=st.integers(0, 40))
def test_a_mutated_scene_file_is_valid_or_one_scene_format_error(tmp_path, mutations, as_bytes, cut):
    doc = GOOD
    for path, value in mutations:
        try:
            doc = _set(doc, path, value)
        except (KeyError, IndexError, TypeError):  # an earlier mutation removed the path
            continue
    text = json.dumps(doc, allow_nan=True)
    if cut:  # a file cut short, or bytes that are not UTF-8
        text = text[:-cut]
    path = tmp_path / "scene.json"
    path.write_bytes(text.encode() + (b"\xff\xfe" if as_bytes else b""))
    start = time.monotonic()
    try:
        scene = load_scene(path)
    except SceneFormatError as exc:
        assert exc.problems and all(str(path) in p for p in exc.problems)
    else:
        metrics = compute_metrics(scene, manip="kinematic", accuracy=False)
        assert 0.0 <= metrics["free_space"] <= 1.0 and metrics["collision"] >= 0
    assert time.monotonic() - start < 20
