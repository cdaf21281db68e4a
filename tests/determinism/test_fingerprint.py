"""The exact outputs of everything that decides a move or makes a published number, on the
committed inputs of ``tests/data/fingerprint/``, against their committed SHA-256s: a machine,
a package version or a change of code that gives other bits fails here, naming the part
(``haisor_bench.bench.fingerprint``). ``python -m benchmarks.bench_determinism`` shows which
of this machine's kernel levers change which part, and ``--write`` records new hashes after a
change meant to change outputs (the published reports are then made again)."""

import json

import numpy as np
import pytest

from haisor_bench.assets import AssetLibrary
from haisor_bench.bench.fingerprint import PARTS, FingerprintInputs, digest, fingerprint
from tests.conftest import REPO

INPUTS = REPO / "tests" / "data" / "fingerprint"


@pytest.fixture(scope="module")
def inputs():
    return FingerprintInputs(INPUTS, AssetLibrary.bundled())


@pytest.mark.parametrize("part", PARTS + ("physics",))
def test_the_exact_outputs_are_the_committed_ones(inputs, part):
    expected = json.loads((INPUTS / "expected.json").read_text())
    got = fingerprint(inputs, (part,))[part]
    assert got == expected[part], (
        f"{part}: the exact outputs differ from tests/data/fingerprint/expected.json on this machine; "
        "python -m benchmarks.bench_determinism shows which kernels they depend on")


def test_the_digest_sees_every_bit():
    a = np.array([0.1, 0.2])
    b = a.copy()
    b[1] = np.nextafter(b[1], 1.0)
    assert digest(a) != digest(b) and digest(a) == digest(a.copy())
    assert digest(a) != digest(a.astype(np.float32)) and digest(a) != digest(a[None])
    assert digest({"x": 0.1, "y": [1, 2]}) == digest({"y": [1, 2], "x": 0.1}) != digest({"x": 0.1, "y": [2, 1]})


def test_the_committed_inputs_are_what_the_fingerprint_reads(inputs):
    assert len(inputs.scenes) == 4 and {s.room_type for s in inputs.scenes} == {"bedroom", "livingroom"}
    assert {room: r.shape for room, r in inputs.rasters.items()} == {
        "bedroom": (16, 22, 64, 64), "livingroom": (16, 22, 64, 64)}
    with pytest.raises(ValueError, match="unknown fingerprint parts"):
        fingerprint(inputs, ("nothing",))
