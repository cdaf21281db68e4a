"""The training data layer: splits of stored rooms, ATISS's files, the record of a dataset."""

from pathlib import Path

import pytest

from haisor_bench.errors import InputError
from haisor_bench.training.data import (
    DataSettings, StoredRoom, TrainingData, dataset_key, describe_dataset, hash_split, id_parity, read_split_file,
    split_rooms, trained_on, write_split_file,
)


class Stored:
    """A stored source of ``n`` rooms per type, the last one unreadable."""

    name = "test"

    def __init__(self, n=60, room_types=("bedroom",)):
        self.rooms = {t: [StoredRoom(i, f"{t}-{i:03d}", {"instanceid": f"Room-{i}", "models": [f"m{i % 7}"]})
                          for i in range(n - 1)] + [StoredRoom(n - 1, f"{t}-broken", {}, "unreadable or invalid file")]
                      for t in room_types}

    def stored_rooms(self, room_type):
        return self.rooms.get(room_type, [])

    def scene(self, room_type, seed, index):
        return self.rooms[room_type][index].id


def _data(settings=None, source=None):
    return TrainingData(settings or DataSettings("file:/x"), source or Stored(), ("bedroom", "livingroom"),
                        scenes=lambda spec, room, seed, indices, desc: [f"{room}-{i:03d}" for i in indices],
                        log=lambda line: None)


def test_the_hash_split_is_stable_and_near_its_shares():
    # SHA-256 of the id decides: these are fixed for every machine and every version.
    assert [hash_split(f"room-{i}") for i in range(6)] == [hash_split(f"room-{i}") for i in range(6)]
    names = [hash_split(f"bedroom-{i:05d}") for i in range(4000)]
    assert names.count("train") / 4000 == pytest.approx(0.8, abs=0.02)
    assert names.count("val") / 4000 == pytest.approx(0.1, abs=0.015)
    parities = [id_parity(f"bedroom-{i:05d}") for i in range(4000)]
    assert sum(parities) / 4000 == pytest.approx(0.5, abs=0.03)
    # the half does not follow the split
    train = [p for p, n in zip(parities, names) if n == "train"]
    assert sum(train) / len(train) == pytest.approx(0.5, abs=0.04)


def test_split_counts_what_it_leaves_out(tmp_path):
    rooms = Stored().stored_rooms("bedroom")
    split = split_rooms(rooms, "bedroom", DataSettings("file:/x"))
    assert split.total == 59 and split.skipped == {"unreadable or invalid file": 1}
    assert set(split.ids["test"]).isdisjoint(split.ids["train"])
    invalid = tmp_path / "invalid.txt"
    invalid.write_text("Room-3\nbedroom-004\n")
    black = tmp_path / "black.txt"
    black.write_text("m6\n")
    split = split_rooms(rooms, "bedroom", DataSettings("file:/x", invalid_rooms=str(invalid), blacklist=str(black)))
    assert split.skipped["invalid room (--invalid-rooms)"] == 2  # by the import's room id and by the scene id
    assert split.skipped["blacklisted model (--blacklist)"] == 8  # rooms 6, 13, …, 55
    assert "skipped 11: 8 blacklisted model" in split.summary("file:/x")


def test_an_atiss_split_file_decides_and_leaves_out_the_rooms_it_does_not_name(tmp_path):
    rooms = Stored().stored_rooms("bedroom")
    path = tmp_path / "bedroom_threed_front_splits.csv"
    path.write_text("".join(f"Room-{i},{'test' if i < 5 else 'train'}\n" for i in range(40)) + "bedroom-045,val\n")
    split = split_rooms(rooms, "bedroom", DataSettings("file:/x", splits=str(path)))
    assert split.ids["test"] == tuple(f"bedroom-{i:03d}" for i in range(5))
    assert split.ids["val"] == ("bedroom-045",)
    assert (split.count("train"), split.skipped["not in the split file"]) == (35, 18)
    out = tmp_path / "written.csv"
    write_split_file(out, [split])
    assert read_split_file(out) == {**{f"bedroom-{i:03d}": "test" for i in range(5)},
                                    **{f"bedroom-{i:03d}": "train" for i in range(5, 40)}, "bedroom-045": "val"}


@pytest.mark.parametrize("text, problem", [("a,train\nb,holdout\n", ":2: not a ROOM_ID,SPLIT row"),
                                           ("a,train,x\n", ":1: not a ROOM_ID,SPLIT row"),
                                           ("a,train\na,test\n", ":2: room 'a' is in both train and test")])
def test_a_broken_split_file_is_one_line(tmp_path, text, problem):
    path = tmp_path / "s.csv"
    path.write_text(text)
    with pytest.raises(InputError, match=problem):
        read_split_file(path)


def test_no_training_takes_a_test_room():
    data = _data()
    first = data.indices("bedroom", "train")[:3]
    assert data.rooms("bedroom", "train", limit=3) == [f"bedroom-{i:03d}" for i in first]
    with pytest.raises(InputError, match="test split of file:/x is held out"):
        data.rooms("bedroom", "test")
    train = set(data.indices("bedroom", "train"))
    assert train.isdisjoint(data.indices("bedroom", "test", what="measurement"))
    with pytest.raises(InputError, match="has 0 living rooms|has no livingroom rooms"):
        data.rooms("livingroom", "train")
    with pytest.raises(InputError, match=r"has \d+ bedrooms in its val split, 100 needed"):
        data.rooms("bedroom", "val", needs=100)


def test_options_need_files_and_a_stored_source(tmp_path):
    with pytest.raises(InputError, match="split by seed"):
        DataSettings.from_options("designer", splits=tmp_path / "s.csv")
    with pytest.raises(InputError, match="no such file"):
        DataSettings.from_options("3dfront:front", splits=tmp_path / "missing.csv")
    assert DataSettings.from_options("3dfront:front").source == f"3dfront:{Path('front').resolve()}"
    with pytest.raises(InputError, match="not the rooms of a generator"):
        TrainingData(DataSettings("atiss"), object(), ("bedroom",))


def test_a_dataset_is_its_rooms_and_split_wherever_it_lies():
    here = _data().dataset()
    there = _data(DataSettings("file:/elsewhere")).dataset()
    assert here["rooms"] == {"bedroom": 59} and here["split"] == "hash"
    assert dataset_key(here) == dataset_key(there) != dataset_key({"source": "designer"})
    assert describe_dataset({"source": "designer"}) == "designer rooms"
    assert describe_dataset(here).startswith("file:/x: 59 bedrooms, split by the SHA-256 of the room ids")
    assert trained_on({"a.pt": here, "b.pt": there}) == describe_dataset(here)
    assert trained_on({"a.pt": here, "b.pt": {"source": "designer"}}).startswith("mixed data: a.pt on file:/x")
