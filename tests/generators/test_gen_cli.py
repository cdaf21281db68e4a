import filecmp

from haisor_bench.scene import load_scene
from tests.conftest import run_cli


def test_gen_writes_loadable_scenes_and_n_is_a_prefix(tmp_path):
    small, large = tmp_path / "small", tmp_path / "large"
    assert run_cli("gen", "--gen", "designer", "--room", "bedroom", "-n", "2", "--seed", "5",
                   "--out", small).returncode == 0
    result = run_cli("gen", "--gen", "designer", "--room", "bedroom", "-n", "4", "--seed", "5",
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
    bad = run_cli("gen", "--gen", "atis", "--room", "bedroom", "-n", "1", "--out", tmp_path)
    assert bad.returncode == 2 and "unknown generator" in bad.stderr
    room = run_cli("gen", "--gen", "designer", "--room", "kitchen", "-n", "1", "--out", tmp_path)
    assert room.returncode == 2 and room.stderr.count("\n") == 1
