"""Mutated scene files by the hundred through load_scene and compute_metrics: a valid file or
one SceneFormatError, never another exception, never a hang."""

import json
import time

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from haisor_bench.errors import SceneFormatError
from haisor_bench.metrics import compute_metrics
from haisor_bench.scene import load_scene
from tests.conftest import HANG_SECONDS, fuzz_case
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
MUTATION = st.tuples(st.sampled_from(PATHS), st.one_of(ODD, st.just(_DELETE), st.floats(-4.0, 4.0)))
NUMBERS = [path for path, value in _paths(GOOD) if isinstance(value, float | int) and not isinstance(value, bool)]


def check(path):
    """``path`` is a valid scene whose metrics are in range, or one SceneFormatError naming it;
    within a hang's bound either way."""
    start = time.monotonic()
    with fuzz_case("scene files") as case:
        try:
            scene = load_scene(path)
        except SceneFormatError as exc:
            case.rejected()
            assert exc.problems and all(str(path) in p for p in exc.problems)
        else:
            metrics = compute_metrics(scene, manip="kinematic", accuracy=False)
            assert 0.0 <= metrics["free_space"] <= 1.0 and metrics["collision"] >= 0
    assert time.monotonic() - start < HANG_SECONDS


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(mutations=st.lists(MUTATION, min_size=1, max_size=3), as_bytes=st.sampled_from([False] * 5 + [True]),
       cut=st.one_of(st.just(0), st.integers(1, 40)))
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
    check(path)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(moves=st.lists(st.tuples(st.sampled_from(NUMBERS), st.floats(-1.0, 1.0)), min_size=1, max_size=6))
def test_a_scene_with_its_numbers_moved_is_valid_or_one_scene_format_error(tmp_path, moves):
    """Plausible changes (floor corners, positions, sizes, yaws moved by up to 1): most files
    stay valid, so the metrics of odd but legal rooms are fuzzed too."""
    doc = GOOD
    for path, delta in moves:
        node = doc
        for key in path:
            node = node[key]
        doc = _set(doc, path, node + delta)
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(doc))
    check(path)
