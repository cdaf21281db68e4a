"""``train ... --data designer`` gives the same checkpoint, byte for byte, as the command did
before trainings took their rooms from ``--data``: one tiny recipe of each model."""

import hashlib

import pytest
import torch

from tests.conftest import cli

RECIPES = {
    "rationality": ["--room", "bedroom", "--half", "A", "--scenes", "10", "--epochs", "1", "--width", "8",
                    "--copies", "1", "--held-out", "2"],
    "atiss": ["--room", "bedroom", "--scenes", "20", "--epochs", "1"],
    "sync2gen": ["--room", "bedroom", "--scenes", "20", "--epochs", "1"],
    "haisor": ["--room", "bedroom", "--env-steps", "40", "--pool", "2", "--set", "steps_per_round=20", "--set",
               "updates_per_round=2", "--set", "val_rooms=1", "--set", "parallel_envs=2", "--set",
               "imitation_steps=20"],
}
BEFORE = {  # SHA-256 of each recipe's checkpoint as the code before --data made it
    "rationality": "618a0511b87a0c898889a6b1aaa1f4fa43410c99cc1436a5c46beae0623ce321",
    "atiss": "52384caffe38225851d4bc1e867b0e8891d5c0a1cd9f770dc741009a880dbd1c",
    "sync2gen": "6ba40ab89bbd3e863955b4a6fa50672815099ade291ffe1a419f6d2f2bedf282",
    "haisor": "560f41c06ced427abd4c0ee9231fae5cce1a9c59196825347f1a41a4a1d041de",
}
MEASURED_ON = ("2.13.0+cpu", "AVX512")
"""Torch and the CPU kernels it picked where ``BEFORE`` was measured: float sums round alike
only on the same kernels, so elsewhere the test compares with the command without --data."""


@pytest.mark.parametrize("model", sorted(RECIPES))
def test_designer_data_gives_the_checkpoint_of_before(model, tmp_path):
    def checkpoint(folder, *extra):
        done = cli("train", model, *RECIPES[model], "--workers", "1", "--out", folder, *extra)
        assert done.returncode == 0, done.stderr
        (path,) = folder.glob("*.pt")
        return hashlib.sha256(path.read_bytes()).hexdigest()

    ours = checkpoint(tmp_path / "data", "--data", "designer")
    here = (torch.__version__, torch.backends.cpu.get_cpu_capability())
    assert ours == (BEFORE[model] if here == MEASURED_ON else checkpoint(tmp_path / "plain"))
