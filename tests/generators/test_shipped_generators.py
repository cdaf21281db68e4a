"""The shipped generators against designer rooms: the quality bar their manifest entries
record, measured again on rooms of another seed."""

import pytest

from haisor_bench.generators import make_source
from haisor_bench.generators.learned import generator_checkpoint
from haisor_bench.generators.stats import compare
from haisor_bench.manifest import file_sha256, read_manifest
from haisor_bench.scene import ROOM_TYPES
from haisor_bench.training.heldout import GENERATOR_CHECK_SEED

KINDS = ("atiss", "sync2gen")
N = 40
SEED = GENERATOR_CHECK_SEED  # neither the training seed nor the manifest's measuring seed


@pytest.fixture(scope="module")
def designer_rooms(library):
    designer = make_source("designer", library)
    return {room: [designer.scene(room, SEED, i) for i in range(N)] for room in ROOM_TYPES}


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("room", ROOM_TYPES)
def test_generated_rooms_resemble_designer_rooms_but_have_flaws(kind, room, library, designer_rooms):
    path = generator_checkpoint(kind, room)
    entry = read_manifest()[path.name]
    assert entry["sha256"] == file_sha256(path) and path.stat().st_size < 10e6
    assert entry["command"].startswith(f"python -m haisor_bench train {kind} --room {room}")
    source = make_source(kind, library)
    generated = [source.scene(room, SEED, i) for i in range(N)]
    stats = compare(generated, designer_rooms[room], library)
    g, d = stats["generated"], stats["reference"]
    assert stats["kl_category"] <= 0.25, stats
    assert g["distinct_rooms"] >= 35
    assert g["furnished_share"] >= 0.7
    if room == "bedroom":
        assert g["bedrooms_with_bed"] >= 0.9
    assert g["collision"] > d["collision"]


@pytest.mark.parametrize("kind", KINDS)
def test_the_small_networks_ship_and_sample_as_their_family(kind, library):
    path = generator_checkpoint(f"{kind}-small", "bedroom")
    entry = read_manifest()[path.name]
    assert entry["sha256"] == file_sha256(path)
    assert entry["command"] == f"python -m haisor_bench train {kind}-small --room bedroom"
    small, family = make_source(f"{kind}-small", library), make_source(f"{kind}:{path}", library)
    for i in range(3):  # the family's name seeds and numbers the rooms: the same rooms from the same weights
        assert small.scene("bedroom", SEED, i) == family.scene("bedroom", SEED, i)
