import filecmp

from haisor_bench.scene import load_scene
from tests.conftest import cli


def test_gen_writes_loadable_scenes_and_n_is_a_prefix(tmp_path):
    small, large = tmp_path / "small", tmp_path / "large"
    assert cli("gen", "--gen", "designer", "--room", "bedroom", "--scenes", "2", "--seed", "5",
                   "--out", small).returncode == 0
    result = cli("gen", "--gen", "designer", "--room", "bedroom", "--scenes", "4", "--seed", "5",
                     "--out", large)
    assert result.returncode == 0, result.stderr
    files = sorted(p.name for p in large.iterdir())
    assert len(files) == 4
    _, mismatch, errors = filecmp.cmpfiles(small, large, sorted(p.name for p in small.iterdir()),
                                           shallow=False)
    assert not mismatch and not errors
    scene = load_scene(large / files[0])
    assert scene.room_type == "bedroom" and scene.objects


def test_gen_rejects_bad_input(tmp_path):
    bad = cli("gen", "--gen", "atis", "--room", "bedroom", "--scenes", "1", "--out", tmp_path)
    assert bad.returncode == 2 and "unknown generator" in bad.stderr
    room = cli("gen", "--gen", "designer", "--room", "kitchen", "--scenes", "1", "--out", tmp_path)
    assert room.returncode == 2 and room.stderr.count("\n") == 1


def test_gen_says_what_it_wrote_and_overwrites_only_with_force(tmp_path):
    args = ["gen", "--gen", "designer", "--room", "bedroom", "--scenes", "2", "--out", tmp_path]
    first = cli(*args)
    assert first.returncode == 0 and f"wrote 2 bedroom scenes to {tmp_path}" in first.stdout
    before = {p.name: p.read_text() for p in tmp_path.iterdir()}
    (tmp_path / min(before)).write_text("mine")
    refused = cli(*args[:-3], "3", "--out", tmp_path)
    assert refused.returncode == 2 and "2 of the 3 scene files are in" in refused.stderr and "--force" in refused.stderr
    assert len(list(tmp_path.iterdir())) == 2 and (tmp_path / min(before)).read_text() == "mine"
    forced = cli(*args, "--force")
    assert forced.returncode == 0 and "2 of them replacing files that were there" in forced.stdout
    assert {p.name: p.read_text() for p in tmp_path.iterdir()} == before


def test_an_error_in_the_middle_of_a_progress_bar_starts_its_own_line(tmp_path):
    made = tmp_path / "made"
    assert cli("gen", "--gen", "designer", "--room", "bedroom", "--scenes", "2", "--out", made).returncode == 0
    short = cli("gen", "--gen", f"file:{made}", "--room", "bedroom", "--scenes", "5", "--out", tmp_path / "out")
    assert short.returncode == 2 and "has 2 bedroom scenes, scene 2 was asked for" in short.stderr
    assert "\rfile:" in short.stderr or "file:" in short.stderr.splitlines()[0]  # the bar ran
    assert short.stderr.splitlines()[-1].startswith("error: ")
    assert not (tmp_path / "out").exists()  # nothing written: the scenes are made before any file
