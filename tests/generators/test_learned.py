"""The learned generators: room encoding, the mixture distribution, training end to end,
sampling, and the shipped checkpoints."""

import json
import math

import numpy as np
import pytest
import torch

from haisor_bench.generators.learned import (
    FloorEncoder, MixtureOfLogistics, decode_boxes, encode_scene, floor_image, floor_walls, transformed,
)
from tests.conftest import make_scene, cli


@pytest.fixture(scope="module")
def designer_rooms(library):
    from haisor_bench.generators import DesignerGenerator

    designer = DesignerGenerator(library)
    return [designer.scene("bedroom", 0, i) for i in range(24)]


def test_encoding_round_trips(designer_rooms):
    scene = designer_rooms[0]
    room = encode_scene(scene)
    assert room.boxes.shape == (len(scene.objects), 6) and np.all(np.abs(room.boxes) <= 1)
    decoded = decode_boxes("bedroom", room.floor, room.categories, room.boxes)
    for obj, (category, position, yaw, size) in zip(scene.objects, decoded):
        assert category == obj.category
        assert np.allclose(position, obj.position, atol=1e-3)
        assert np.allclose(size, obj.size, atol=1e-3)
        assert abs(math.remainder(yaw - obj.yaw, 2 * math.pi)) < 1e-3


def test_turning_a_room_turns_its_objects_with_it():
    floor = [(0, 0), (4, 0), (4, 3), (0, 3)]
    scene = make_scene(floor, [("wardrobe", None, (0.4, 1.5), math.pi / 2, (1.0, 2.0, 0.6))])
    room = encode_scene(scene)
    turned = transformed(room, 1, False)
    # A quarter turn about +y takes (x, z) to (z, −x) about the centre (2, 1.5).
    (category, position, yaw, size), = decode_boxes("bedroom", turned.floor, turned.categories, turned.boxes)
    assert np.allclose(position, (2 + (1.5 - 1.5), 0, 1.5 - (0.4 - 2)), atol=1e-3)
    assert math.isclose(yaw, math.pi, abs_tol=1e-3) or math.isclose(yaw, -math.pi, abs_tol=1e-3)
    assert size == (1.0, 2.0, 0.6)
    mirrored = transformed(room, 0, True)
    (_, position, yaw, _), = decode_boxes("bedroom", mirrored.floor, mirrored.categories, mirrored.boxes)
    assert np.allclose(position, (3.6, 0, 1.5), atol=1e-3) and math.isclose(yaw, -math.pi / 2, abs_tol=1e-3)
    # The floor image turns with the room (the window is centred on the floor).
    a, b = floor_image(room.floor, "bedroom"), floor_image(turned.floor, "bedroom")
    assert not np.array_equal(a, b) and any(np.array_equal(np.rot90(a, k), b) for k in (1, 3))


def test_the_walls_encoder_reads_the_polygon_exactly_and_in_any_order():
    rectangle = np.array([(0, 0), (3.4, 0), (3.4, 2.9), (0, 2.9)])
    walls = floor_walls(rectangle, "bedroom")
    # Centred on the bounding box, over the bedroom window's half extent (3.1 m).
    assert np.allclose(walls[0], [-1.7 / 3.1, -1.45 / 3.1, 1.7 / 3.1, -1.45 / 3.1])
    assert np.allclose(walls[1, :2], walls[0, 2:])
    torch.manual_seed(0)
    encoder = FloorEncoder(16, kind="walls").eval()
    l_shape = np.array([(0, 0), (4, 0), (4, 2), (2.5, 2), (2.5, 3.5), (0, 3.5)])
    with torch.no_grad():
        alone = encoder(*encoder.inputs([rectangle], "bedroom"))
        padded = encoder(*encoder.inputs([rectangle, l_shape], "bedroom"))[:1]  # 4 walls padded to 6
        shifted = encoder(*encoder.inputs([np.roll(rectangle, 1, axis=0)], "bedroom"))
        wider = encoder(*encoder.inputs([rectangle * [1.01, 1]], "bedroom"))
    assert torch.allclose(alone, padded, atol=1e-6) and torch.allclose(alone, shifted, atol=1e-6)
    assert not torch.allclose(alone, wider, atol=1e-4)  # 3.4 cm wider is another room


def test_mixture_of_logistics_is_a_distribution_and_samples_follow_it():
    mol = MixtureOfLogistics(components=3)
    params = torch.tensor([[0.0, 1.0, -1.0, -0.5, 0.2, 0.8, -3.0, -2.5, -3.5]])
    grid = torch.linspace(-1, 1, 256)
    probs = mol.log_prob(params.expand(256, -1), grid).exp()
    assert probs.sum().item() == pytest.approx(1.0, abs=0.02)
    samples = mol.sample(params.expand(4000, -1), np.random.default_rng(0))
    assert np.all(np.abs(samples) <= 1)
    # The mixture's mean matches the samples' mean.
    mean = float((probs * grid).sum() / probs.sum())
    assert samples.mean() == pytest.approx(mean, abs=0.03)


def test_measuring_during_training_records_the_rooms_and_changes_no_weight(tmp_path):
    def train(out, *extra):
        done = cli("train", "atiss", "--room", "bedroom", "--scenes", "24", "--epochs", "2", "--workers", "1",
                       "--stats-rooms", "4", "--out", out, *extra)
        assert done.returncode == 0, done.stderr
        return out / "atiss-bedroom.pt"

    measured, plain = train(tmp_path / "measured", "--measure-every", "1"), train(tmp_path / "plain")
    a, b = (torch.load(p, weights_only=True)["state_dict"] for p in (measured, plain))
    assert all(torch.equal(a[k], b[k]) for k in a)
    header, row = (line.split(",") for line in measured.with_suffix(".csv").read_text().splitlines())
    numbers = dict(zip(header, row))
    assert {"kl_category", "collision", "across_wall", "accuracy"} <= set(numbers)
    assert 0 <= float(numbers["across_wall"]) <= 1 and 0 <= float(numbers["accuracy"]) <= 100
    assert "across_wall" not in plain.with_suffix(".csv").read_text()


@pytest.mark.parametrize("kind, net", [  # the default networks are the slow ones' (each option changes one part)
    pytest.param("atiss", [], marks=pytest.mark.slow),
    ("atiss", ["--net", "floor_encoder=walls", "--net", "bins=4096"]),
    pytest.param("sync2gen", [], marks=pytest.mark.slow),
    ("sync2gen", ["--net", "floor_encoder=walls", "--net", "uncertainty=yes", "--net", "relative=yes",
                  "--net", "yaw_classes=8"]),
])
def test_train_tiny_and_generate(kind, net, tmp_path):
    out = tmp_path / "ckpt"
    done = cli("train", kind, "--room", "bedroom", "--scenes", "24", "--epochs", "2", "--workers", "1",
               "--stats-rooms", "4", "--out", out, *net)
    assert done.returncode == 0, done.stderr
    config = torch.load(out / f"{kind}-bedroom.pt", weights_only=True)["config"]
    assert all(str(config[k]).lower() in (v, "true" if v == "yes" else v)
               for k, v in (pair.split("=") for pair in net[1::2]))
    assert f"{kind} bedrooms against designer rooms" in done.stdout
    path = out / f"{kind}-bedroom.pt"
    assert path.is_file() and (out / f"{kind}-bedroom.png").is_file()
    history = (out / f"{kind}-bedroom.csv").read_text().splitlines()
    assert history[0].startswith("epoch,train_") and len(history) == 2  # one validation, at the last epoch
    scenes = tmp_path / "scenes"
    done = cli("gen", "--gen", f"{kind}:{path}", "--room", "bedroom", "--scenes", "3", "--out", scenes)
    assert done.returncode == 0, done.stderr
    again = tmp_path / "again"
    assert cli("gen", "--gen", f"{kind}:{path}", "--room", "bedroom", "--scenes", "2", "--out", again).returncode == 0
    for f in sorted(again.iterdir()):  # scene i depends only on (generator, room, seed, i)
        assert f.read_text() == (scenes / f.name).read_text()
    generated = json.loads((out / "manifest.json").read_text())[f"{kind}-bedroom.pt"]["metrics"]["generated"]
    assert 0 <= generated["near_copies"] <= 1 and 0 <= generated["accuracy"] <= 100
    # gen-stats finds the training rooms from the manifest and searches them for near-copies.
    done = cli("gen-stats", "--gen", f"{kind}:{path}", "--room", "bedroom", "--scenes", "3", "--workers", "1")
    assert done.returncode == 0, done.stderr
    for row in ("rooms with an object across a wall", "near-copies of a training room", "accuracy (regressor B)"):
        assert row in done.stdout


def test_synchronising_weighs_absolute_and_relative_positions_by_their_deviations():
    from haisor_bench.generators.sync2gen import synchronise

    absolute = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, -1.0]])
    first, second = np.array([0, 0, 1]), np.array([1, 2, 2])
    agreeing = absolute[second] - absolute[first]
    ones = np.ones((3, 2))
    assert np.allclose(synchronise(absolute, ones, agreeing, ones, first, second), absolute)
    # An object whose own position is vague goes where its sharp relations put it.
    vague = ones.copy()
    vague[2] = 1e3
    moved = agreeing + np.array([[0.0, 0.0], [0.5, 0.5], [0.5, 0.5]])
    sharp = np.full((3, 2), 1e-3)
    out = synchronise(absolute, vague, moved, sharp, first, second)
    assert np.allclose(out[:2], absolute[:2], atol=1e-3) and np.allclose(out[2], absolute[2] + 0.5, atol=1e-3)
    # Equal weights meet halfway, per axis.
    half = synchronise(absolute[:2], ones[:2], np.array([[2.0, 2.0]]), ones[:1], first[:1], second[:1])
    assert np.allclose(half, [[-1 / 3, 0.0], [4 / 3, 2.0]])
    assert synchronise(np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 2)),
                       np.zeros(0, int), np.zeros(0, int)).shape == (0, 2)


def test_yaw_sectors_round_trip_and_centre_sector_zero_on_yaw_zero():
    from haisor_bench.generators.sync2gen import sector_yaw, yaw_sector

    yaw = torch.linspace(-math.pi, math.pi, 97)
    sector, residual = yaw_sector(yaw, 8)
    assert sector.min() >= 0 and sector.max() < 8 and residual.abs().max() <= 1 + 1e-6
    back = sector_yaw(sector, residual, 8)
    assert torch.allclose(torch.cos(back), torch.cos(yaw), atol=1e-5)
    assert torch.allclose(torch.sin(back), torch.sin(yaw), atol=1e-5)
    quarter_turns = torch.tensor([0.0, math.pi / 2, math.pi, -math.pi / 2])
    sector, residual = yaw_sector(quarter_turns, 8)
    assert sector.tolist() == [0, 2, 4, 6] and torch.allclose(residual, torch.zeros(4), atol=1e-6)


def test_the_network_and_training_settings_are_checked(tmp_path):
    for kind, extra, message in (("atiss", ["--net", "width=3"], "unknown key 'width'"),
                                 ("atiss", ["--net", "bins=many"], "bins"),
                                 ("atiss", ["--set", "epochs=3"], "give --epochs and --seed as themselves"),
                                 ("sync2gen", ["--net", "relative=yes"], "needs uncertainty=yes")):
        done = cli("train", kind, "--room", "bedroom", "--scenes", "24", "--out", tmp_path, *extra)
        assert done.returncode == 2 and message in done.stderr, (kind, extra, done.stderr)


def test_a_missing_generator_checkpoint_is_bad_input(tmp_path):
    done = cli("gen", "--gen", f"atiss:{tmp_path / 'atiss-bedroom.pt'}", "--room", "bedroom", "--scenes", "1",
                   "--out", tmp_path / "x")
    assert done.returncode == 2
    assert "python -m haisor_bench train atiss --room bedroom" in done.stderr


@pytest.mark.parametrize("kind", ["atiss", "sync2gen"])
def test_an_interrupted_generator_training_resumes_to_the_same_weights(kind, tmp_path, designer_rooms):
    if kind == "atiss":
        from haisor_bench.generators.atiss import AtissConfig as Net
        from haisor_bench.generators.atiss import AtissTrainConfig as Cfg
        from haisor_bench.generators.atiss import train_atiss as train
        net_cfg = Net(d_model=32, layers=1, heads=2, feedforward=32)
    else:
        from haisor_bench.generators.sync2gen import Sync2GenConfig as Net
        from haisor_bench.generators.sync2gen import Sync2GenTrainConfig as Cfg
        from haisor_bench.generators.sync2gen import train_sync2gen as train
        net_cfg = Net(latent=8, hidden=64)
    rooms = [encode_scene(s) for s in designer_rooms]
    cfg = Cfg(epochs=3, batch_size=8, val_every=1)
    whole = train(rooms[:20], rooms[20:], cfg, net_cfg, log=lambda line: None)
    assert [row["epoch"] for row in whole.history] == [1, 2, 3]
    state = tmp_path / "state"

    def stop_after_first(line):
        if line.startswith("epoch 1:"):
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        train(rooms[:20], rooms[20:], cfg, net_cfg, state_path=state, log=stop_after_first)
    lines = []
    resumed = train(rooms[:20], rooms[20:], cfg, net_cfg, state_path=state, log=lines.append)
    assert lines[0].startswith("resuming after epoch 1")
    for key, value in whole.model.state_dict().items():
        assert torch.equal(value, resumed.model.state_dict()[key]), key
