"""The exact arithmetic (``haisor_bench.exact``) and the regressors' exact inference: equal
bits whatever the batch, the thread count or the order of a sum, close to the float model."""

import math

import numpy as np
import pytest
import torch
from torch.nn import functional as F

from haisor_bench import exact
from haisor_bench.metrics import Rationality
from haisor_bench.metrics.resnet import ExactResNet18, ResNet18, fold_batchnorm


def test_exp_is_accurate_over_the_whole_range():
    x = np.concatenate([np.linspace(-708, 709, 200_001), np.linspace(-1, 1, 10_001), [0.0, -0.0]])  # normal results
    assert np.max(np.abs(exact.exp(x) / np.exp(x) - 1)) < 4e-16
    with np.errstate(over="ignore"):
        assert exact.exp(np.array([800.0, 709.9]))[0] == np.inf and exact.exp(np.array([709.9]))[0] == np.exp(709.9)
    assert exact.exp(np.array([-800.0, -np.inf]))[0] == 0.0 and np.isnan(exact.exp(np.array([np.nan]))[0])
    assert exact.sigmoid(np.array([0.0]))[0] == 0.5


def test_grid_weights_keep_every_sum_below_the_exact_limit():
    weight = torch.randn(16, 8, 3, 3) * 0.1
    bias = torch.randn(16)
    grid = exact.grid_weights(weight, bias, 16, 2.0 ** 28)
    bound = grid.weight.abs().flatten(1).sum(1) * 2.0 ** 28 + grid.bias.abs()
    assert bound.max() < exact.EXACT_LIMIT
    finer = exact.to_grid(weight.double(), grid.bits + 1)
    assert (finer.abs().flatten(1).sum(1) * 2.0 ** 28).max() >= exact.EXACT_LIMIT / 2  # as fine as it can be
    assert torch.allclose(grid.weight * 2.0 ** -grid.bits, weight.double(), atol=2.0 ** -grid.bits)


def test_a_sum_of_grid_integers_is_the_same_in_any_order():
    rng = np.random.default_rng(0)
    w = exact.grid_weights(torch.from_numpy(rng.normal(size=(4, 512))), None, 16, 2.0 ** 28)
    x = torch.round(torch.from_numpy(rng.uniform(0, 2.0 ** 28, size=(64, 512))))
    forward = x @ w.weight.T
    for perm in (rng.permutation(512) for _ in range(5)):
        assert torch.equal(x[:, perm] @ w.weight[:, perm].T, forward)
    assert torch.equal(torch.stack([(x[:, k:k + 1] * w.weight[:, k]).squeeze(1) for k in range(512)]).sum(0),
                       forward)


def test_float32_parts_give_the_float64_convolution_exactly():
    torch.manual_seed(1)
    weight = torch.randn(8, 22, 7, 7) * 0.05
    x = ((torch.rand(3, 22, 32, 32) < 0.3) * 255).float()
    parts = exact.float32_parts(weight / 255, 255.0, 2)
    assert len(parts) == 2 and parts[1].bits > parts[0].bits
    sums = [torch.ops.aten.mkldnn_convolution(x, p.weight, None, [3, 3], [2, 2], [1, 1], 1) for p in parts]
    joined = exact.join_parts(sums, parts)
    direct = sum(F.conv2d(x.double(), p.weight.double(), None, 2, 3) * 2.0 ** (parts[-1].bits - p.bits)
                 for p in parts)
    assert torch.equal(joined, direct)


@pytest.fixture(scope="module")
def regressor():
    return Rationality("A").regressor("bedroom")


def rasters(n, seed=0):
    return ((np.random.default_rng(seed).random((n, 22, 64, 64)) > 0.8) * 255).astype(np.uint8)


def test_scores_do_not_depend_on_the_batch_or_the_threads(regressor):
    batch = rasters(9)
    together = regressor.score_rasters(batch)
    alone = np.concatenate([regressor.score_rasters(batch[k:k + 1]) for k in range(len(batch))])
    previous = torch.get_num_threads()
    try:
        torch.set_num_threads(1)
        one_thread = regressor.score_rasters(batch)
    finally:
        torch.set_num_threads(previous)
    assert together.dtype == np.float32
    assert np.array_equal(together, alone) and np.array_equal(together, one_thread)


def test_exact_scores_are_the_float_networks_to_a_ten_thousandth(regressor):
    batch = rasters(16, seed=3)
    with torch.inference_mode():
        float_scores = torch.sigmoid(regressor.model(torch.from_numpy(batch).float() / 255)).numpy()
    assert np.abs(regressor.score_rasters(batch) - float_scores).max() < 1e-4


def test_exact_inference_refuses_a_model_in_training_mode():
    with pytest.raises(ValueError, match="eval mode"):
        ExactResNet18(ResNet18(22, 8))
    assert isinstance(ExactResNet18(fold_batchnorm(ResNet18(22, 8))), ExactResNet18)
    assert math.isfinite(float(ExactResNet18(fold_batchnorm(ResNet18(22, 8)))(torch.zeros(1, 22, 64, 64))[0]))
