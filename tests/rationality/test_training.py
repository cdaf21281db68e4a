"""Perturbation data, training end to end, resuming, and the train command."""

import json

import numpy as np
import pytest

from haisor_bench.geometry import Layout
from haisor_bench.metrics.rationality import RationalityRegressor, RegressorConfig
from haisor_bench.metrics.rationality_train import PerturbedRooms, TrainConfig, evaluate, train_regressor
from haisor_bench.raster import rasterize, rasterize_layout
from haisor_bench.scene.perturb import D_MAX, perturb
from tests.conftest import cli, make_scene


@pytest.fixture(scope="module")
def designer_layouts(library):
    from haisor_bench.generators import DesignerGenerator

    designer = DesignerGenerator(library)
    return [Layout(designer.scene("bedroom", 0, i), library.parts) for i in range(12)]


def test_perturbed_rasters_are_the_rasters_of_perturbed_rooms(library):
    from haisor_bench.generators import DesignerGenerator

    scene = DesignerGenerator(library).scene("livingroom", 0, 2)
    rooms = PerturbedRooms([Layout(scene, library.parts)], "livingroom", 64)
    raster, d_rand = rooms.raster(0, np.random.default_rng(5), None)
    moved, same_d = perturb(scene, np.random.default_rng(5))
    assert d_rand == same_d and np.array_equal(raster, rasterize(moved, parts_of=library.parts))
    original, zero = rooms.raster(0, np.random.default_rng(5), 0.0)
    assert zero == 0.0 and np.array_equal(original, rasterize(scene, parts_of=library.parts))


def test_every_object_moves_by_the_same_distance(library):
    from haisor_bench.generators import DesignerGenerator

    scene = DesignerGenerator(library).scene("bedroom", 0, 4)
    moved, d_rand = perturb(scene, np.random.default_rng(1))
    steps = [np.hypot(b.position[0] - a.position[0], b.position[2] - a.position[2])
             for a, b in zip(scene.objects, moved.objects)]
    assert np.allclose(steps, d_rand * D_MAX["bedroom"])


def test_samples_and_the_fixed_set(designer_layouts):
    rooms = PerturbedRooms(designer_layouts, "bedroom", 64)
    batch = rooms.sample(np.arange(12), np.random.default_rng(0), 0.5, augment=True)
    assert batch.rasters.shape == (12, 22, 64, 64) and batch.rasters.dtype == np.uint8
    assert np.all(batch.targets[batch.original] == 1.0)
    assert np.all((batch.targets >= 0) & (batch.targets <= 1))
    fixed = rooms.fixed(copies=2, seed=3)
    again = rooms.fixed(copies=2, seed=3)
    assert len(fixed.targets) == 12 * 3 and fixed.original.sum() == 12
    assert np.array_equal(fixed.rasters, again.rasters)
    # The unperturbed rooms of the fixed set are the rooms' own rasters.
    assert np.array_equal(fixed.rasters[-12], rasterize_layout(designer_layouts[0], "bedroom", 64))


def test_augmentation_turns_the_room_about_its_centre(library):
    # A square room with one object off-centre: the raster turned a quarter is the raster
    # of the room turned a quarter about the image centre.
    from haisor_bench.metrics.rationality_train import _dihedral

    floor = [(0, 0), (4, 0), (4, 4), (0, 4)]
    scene = make_scene(floor, [("cabinet", None, (1.0, 0.8), 0.0, (0.8, 1.0, 0.4))])
    turned = make_scene(floor, [("cabinet", None, (0.8, 3.0), np.pi / 2, (0.8, 1.0, 0.4))])
    a, b = rasterize(scene, parts_of=library.parts), rasterize(turned, parts_of=library.parts)
    assert any(np.array_equal(_dihedral(a, k), b) for k in range(4))


def test_evaluate_measures_rank_error_and_originals():
    from haisor_bench.metrics.rationality_train import Sample

    targets = np.array([0.1, 0.5, 0.9, 1.0], dtype=np.float32)
    sample = Sample(np.zeros((4, 22, 8, 8), np.uint8), targets, np.array([False, False, False, True]))
    result = evaluate(np.array([0.2, 0.4, 0.8, 0.95]), sample)
    assert result["spearman"] == pytest.approx(1.0)
    assert result["mae"] == pytest.approx(0.1)
    assert result["unperturbed_mean"] == pytest.approx(0.95)


TINY = TrainConfig(epochs=3, copies=4, batch_size=16, patience=5, val_copies=2, seed=0)


def test_an_interrupted_training_resumes_to_the_same_model(tmp_path, designer_layouts):
    train = PerturbedRooms(designer_layouts[:9], "bedroom", 32)
    val = PerturbedRooms(designer_layouts[9:], "bedroom", 32)
    config = RegressorConfig(resolution=32, width=8)
    whole = train_regressor(train, val, config, TINY, log=lambda line: None)
    assert [row["epoch"] for row in whole.history] == [1, 2, 3]
    assert 1 <= whole.best_epoch <= 3

    state = tmp_path / "state"

    def stop_after_first(line):
        if line.startswith("epoch 1:"):
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        train_regressor(train, val, config, TINY, state_path=state, log=stop_after_first)
    assert state.is_file()
    lines = []
    resumed = train_regressor(train, val, config, TINY, state_path=state, log=lines.append)
    assert lines[0].startswith("resuming after epoch 1")
    untimed = [[{k: v for k, v in row.items() if k != "seconds"} for row in run.history] for run in (whole, resumed)]
    np.testing.assert_equal(untimed[1], untimed[0])  # NaN where a tiny model scores all rooms alike
    for key, value in whole.model.state_dict().items():
        assert np.array_equal(value.numpy(), resumed.model.state_dict()[key].numpy()), key


def test_train_command_end_to_end(tmp_path):
    out = tmp_path / "ckpt"
    args = ["train", "rationality", "--room", "bedroom", "--half", "B", "--scenes", "10", "--epochs", "2",
            "--width", "8", "--copies", "2", "--held-out", "4", "--out", out]
    done = cli(*args)
    assert done.returncode == 0, done.stderr
    assert "held-out bedrooms: Spearman" in done.stdout
    path = out / "rationality-bedroom-B.pt"
    manifest = json.loads((out / "manifest.json").read_text())
    entry = manifest["rationality-bedroom-B.pt"]
    assert entry["command"].startswith("python -m haisor_bench train rationality --room bedroom --half B")
    assert entry["data"]["description"].startswith("odd indices 1..19")
    assert entry["data"]["dataset"] == {"source": "designer"}
    assert (entry["data"]["train"]["rooms"], entry["data"]["val"]["rooms"], entry["data"]["test"]["rooms"]) == (8, 2, 4)
    assert {"held_out_spearman", "held_out_mae", "held_out_unperturbed_mean", "val_mae"} <= set(entry["metrics"])
    assert (out / "rationality-bedroom-B.png").stat().st_size > 10_000
    assert not (out / "rationality-bedroom-B.train-state").exists()
    assert RationalityRegressor.load(path).config.width == 8
    # The same command gives the same checkpoint, byte for byte.
    first = path.read_bytes()
    assert cli(*args).returncode == 0
    assert path.read_bytes() == first
    # Training the other half measures how far the two agree.
    args[5] = "A"
    assert cli(*args).returncode == 0
    entry = json.loads((out / "manifest.json").read_text())["rationality-bedroom-A.pt"]
    assert set(entry["metrics"]["agreement_with_other_half"]) == {"spearman", "mean_abs_difference"}


def test_train_command_rejects_bad_input():
    done = cli("train", "rationality", "--room", "kitchen", "--half", "A")
    assert done.returncode == 2 and "kitchen" in done.stderr
    done = cli("train", "rationality", "--room", "bedroom", "--half", "A", "--scenes", "3")
    assert done.returncode == 2 and "--scenes" in done.stderr
