"""ResNet-18, its inference form, and checkpoints."""

import copy

import numpy as np
import pytest
import torch

from haisor_bench.errors import InputError
from haisor_bench.metrics.rationality import RationalityRegressor, RegressorConfig, save_checkpoint
from haisor_bench.metrics.resnet import BasicBlock, ResNet18, fold_batchnorm


def trained_looking(width=8):
    """A ResNet whose batch-norm statistics are not the identity."""
    torch.manual_seed(0)
    model = ResNet18(22, width)
    for m in model.modules():
        if isinstance(m, torch.nn.BatchNorm2d):
            m.weight.data.uniform_(0.5, 1.5)
    model.train()
    with torch.no_grad():
        for _ in range(3):
            model(torch.rand(8, 22, 64, 64))
    return model.eval()


def test_resnet18_layout():
    model = ResNet18(22, 64)
    blocks = [m for m in model.modules() if isinstance(m, BasicBlock)]
    assert len(blocks) == 8  # [2, 2, 2, 2]
    assert [b.conv2.out_channels for b in blocks] == [64, 64, 128, 128, 256, 256, 512, 512]
    assert model.stem[0].in_channels == 22 and model.stem[0].kernel_size == (7, 7)
    assert 11.1e6 < sum(p.numel() for p in model.parameters()) < 11.3e6  # ResNet-18's 11.2 M
    assert model(torch.rand(3, 22, 64, 64)).shape == (3,)


def test_folding_batch_norm_keeps_the_outputs():
    model = trained_looking()
    x = torch.rand(4, 22, 64, 64)
    with torch.no_grad():
        expected = model(x)
        folded = fold_batchnorm(copy.deepcopy(model))
        got = folded(x)
    assert not any(isinstance(m, torch.nn.BatchNorm2d) for m in folded.modules())
    assert torch.allclose(expected, got, atol=1e-4)


def test_checkpoint_round_trip(tmp_path):
    model = trained_looking()
    path = tmp_path / "rationality-bedroom-A.pt"
    save_checkpoint(model, RegressorConfig(width=8), "bedroom", "A", path)
    regressor = RationalityRegressor.load(path)
    assert (regressor.room_type, regressor.half, regressor.config.width) == ("bedroom", "A", 8)
    rasters = (np.random.default_rng(0).random((5, 22, 64, 64)) > 0.7).astype(np.uint8) * 255
    with torch.no_grad():
        expected = torch.sigmoid(model(torch.from_numpy(rasters).float() / 255)).numpy()
    assert np.allclose(regressor.score_rasters(rasters), expected, atol=2e-3)  # half-precision weights
    # Width 32, as shipped, stays well under the 10 MB a checkpoint may take.
    big = tmp_path / "big.pt"
    save_checkpoint(ResNet18(22, 32), RegressorConfig(), "bedroom", "A", big)
    assert big.stat().st_size < 6.5e6


def test_missing_and_corrupt_checkpoints_name_the_path_and_the_remedy(tmp_path):
    missing = tmp_path / "rationality-livingroom-B.pt"
    with pytest.raises(InputError, match="train rationality --room livingroom --half B"):
        RationalityRegressor.load(missing)
    missing.write_bytes(b"not a checkpoint")
    with pytest.raises(InputError, match=str(missing).replace("\\", "\\\\") + ".*not a usable"):
        RationalityRegressor.load(missing)
    other = tmp_path / "rationality-bedroom-A.pt"
    torch.save({"format": "something-else"}, other)
    with pytest.raises(InputError, match="something-else"):
        RationalityRegressor.load(other)
