"""The shipped regressors: present, recorded, and as good on held-out rooms as the
manifest says; used by the metrics, the reward and the runs."""

import json

import pytest

from haisor_bench.geometry import Layout
from haisor_bench.manifest import checkpoints_dir, file_sha256, read_manifest
from haisor_bench.metrics import Rationality, compute_metrics
from haisor_bench.metrics.rationality import HALVES, RationalityRegressor, checkpoint_path
from haisor_bench.metrics.rationality_train import PerturbedRooms, evaluate
from haisor_bench.scene import ROOM_TYPES
from haisor_bench.training.heldout import RATIONALITY_CHECK_SEED as SEED
from tests.conftest import cli

CHECKPOINTS = [(room, half) for room in ROOM_TYPES for half in HALVES]


@pytest.mark.parametrize("room, half", CHECKPOINTS)
def test_every_checkpoint_is_shipped_small_and_recorded(room, half):
    path = checkpoint_path(room, half)
    entry = read_manifest()[path.name]
    assert path.stat().st_size < 10e6
    assert entry["sha256"] == file_sha256(path)
    assert entry["command"].startswith(f"python -m haisor_bench train rationality --room {room} --half {half}")
    assert entry["metrics"]["held_out_spearman"] >= 0.8
    assert entry["metrics"]["held_out_unperturbed_mean"] >= 0.8
    regressor = RationalityRegressor.load(path)
    assert (regressor.room_type, regressor.half) == (room, half)


@pytest.mark.parametrize("room", ROOM_TYPES)
def test_regressor_b_ranks_rooms_it_never_saw(room, library):
    # Neither the training seed nor the manifest's held-out seed.
    from haisor_bench.generators import DesignerGenerator

    designer = DesignerGenerator(library)
    layouts = [Layout(designer.scene(room, SEED, i), library.parts) for i in range(24)]
    test = PerturbedRooms(layouts, room, 64).fixed(copies=3, seed=SEED)
    result = evaluate(Rationality("B").regressor(room).score_rasters(test.rasters), test)
    assert result["spearman"] >= 0.75, result
    assert result["unperturbed_mean"] >= 0.75, result


def test_metrics_give_accuracy_and_the_reward_uses_regressor_a(library):
    from haisor_bench.env import RewardConfig, SceneOptEnv
    from haisor_bench.generators import DesignerGenerator

    scene = DesignerGenerator(library).scene("bedroom", SEED, 0)
    metrics = compute_metrics(scene, manip="none", library=library)
    layout = Layout(scene, library.parts)
    assert metrics["accuracy"] == pytest.approx(100 * Rationality("B")(layout, "bedroom"))
    assert compute_metrics(scene, manip="none", library=library, accuracy=False)["accuracy"] is None
    env = SceneOptEnv(scene=scene, library=library)
    env.reset(seed=0)
    _, _, terminated, _, info = env.step(env.stop_actions[0])
    assert terminated
    assert info["reward_terms"]["rationality"] == pytest.approx(100 * Rationality("A")(layout, "bedroom"), abs=0.5)
    off = SceneOptEnv(scene=scene, library=library, reward=RewardConfig(rationality=False))
    off.reset(seed=0)
    assert off.step(off.stop_actions[0])[4]["reward_terms"]["rationality"] == 0.0


def test_a_missing_checkpoint_is_bad_input_with_the_remedy(tmp_path):
    from haisor_bench.scene import save_scene
    from tests.conftest import make_scene

    scene = tmp_path / "room.json"
    save_scene(make_scene([(0, 0), (4, 0), (4, 4), (0, 4)], []), scene)
    done = cli("metrics", scene, "--manip", "none", "--checkpoints", tmp_path / "none")
    assert done.returncode == 2
    assert "rationality-bedroom-B.pt" in done.stderr
    assert "python -m haisor_bench train rationality --room bedroom --half B" in done.stderr
    assert cli("metrics", scene, "--manip", "none", "--no-accuracy",
                   "--checkpoints", tmp_path / "none").returncode == 0
    done = cli("run", "--agent", "random", "--gen", "designer", "--room", "bedroom", "--scenes", "1",
                   "--manip", "none", "--checkpoints", tmp_path / "none", "--out", tmp_path / "run")
    assert done.returncode == 2 and "rationality-bedroom-B.pt" in done.stderr
    assert not (tmp_path / "run" / "results.jsonl").exists()


def test_a_checkpoint_is_checked_against_its_manifest_its_name_and_its_weights(tmp_path):
    import shutil

    import torch

    from haisor_bench.errors import InputError

    folder = tmp_path / "ckpt"
    folder.mkdir()
    shipped = checkpoints_dir() / "rationality-bedroom-A.pt"
    shutil.copy(checkpoints_dir() / "manifest.json", folder)
    # A as B: a file of the other half under B's name.
    shutil.copy(shipped, folder / "rationality-bedroom-B.pt")
    with pytest.raises(InputError, match="not the rationality checkpoint its manifest records"):
        RationalityRegressor.load(folder / "rationality-bedroom-B.pt")
    (folder / "manifest.json").unlink()  # no manifest: the contents still say what the file is
    with pytest.raises(InputError, match="it holds half 'A', not 'B'.*train rationality --room bedroom --half B"):
        RationalityRegressor.load(folder / "rationality-bedroom-B.pt")
    shutil.copy(checkpoints_dir() / "rationality-livingroom-A.pt", folder / "rationality-bedroom-A.pt")
    with pytest.raises(InputError, match="it holds room_type 'livingroom', not 'bedroom'"):
        RationalityRegressor.load(folder / "rationality-bedroom-A.pt")
    data = torch.load(shipped, weights_only=True)
    first = next(k for k, v in data["state_dict"].items() if v.is_floating_point())
    data["state_dict"][first] = data["state_dict"][first].clone().fill_(float("nan"))
    torch.save(data, folder / "rationality-bedroom-A.pt")
    with pytest.raises(InputError, match="weights that are not finite"):
        RationalityRegressor.load(folder / "rationality-bedroom-A.pt")
    (folder / "manifest.json").write_text("{not json")
    with pytest.raises(InputError, match="not a readable manifest"):
        RationalityRegressor.load(folder / "rationality-bedroom-A.pt")


def test_runs_record_the_checkpoints_they_used(tmp_path):
    done = cli("run", "--agent", "random", "--gen", "designer", "--room", "livingroom", "--scenes", "1",
                   "--steps", "3", "--manip", "none", "--no-images", "--out", tmp_path / "run")
    assert done.returncode == 0, done.stderr
    config = json.loads((tmp_path / "run" / "config.json").read_text())
    assert config["checkpoints"] == {
        f"rationality-livingroom-{h}.pt": file_sha256(checkpoints_dir() / f"rationality-livingroom-{h}.pt")
        for h in HALVES}
    row = json.loads((tmp_path / "run" / "results.jsonl").read_text().splitlines()[0])
    assert 0.0 <= row["accuracy"] <= 100.0
