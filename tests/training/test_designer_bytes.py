"""``train ... --data designer`` gives the checkpoint of the command without ``--data``, byte
for byte, and the weights pinned below: one tiny recipe of each model."""

import hashlib

import pytest
import torch

from tests.conftest import cli

RECIPES = {
    "rationality": ["--room", "bedroom", "--half", "A", "--scenes", "10", "--epochs", "1", "--width", "8",
                    "--copies", "1", "--held-out", "2"],
    "atiss": ["--room", "bedroom", "--scenes", "20", "--epochs", "1", "--stats-rooms", "4"],
    "atiss-small": ["--room", "bedroom", "--scenes", "20", "--epochs", "1", "--stats-rooms", "4"],
    "sync2gen": ["--room", "bedroom", "--scenes", "20", "--epochs", "1", "--stats-rooms", "4"],
    "sync2gen-small": ["--room", "bedroom", "--scenes", "20", "--epochs", "1", "--stats-rooms", "4"],
    "haisor": ["--room", "bedroom", "--env-steps", "40", "--pool", "2", "--set", "steps_per_round=20", "--set",
               "updates_per_round=2", "--set", "val_rooms=1", "--set", "parallel_envs=2", "--set",
               "imitation_steps=20"],
}
BEFORE = {
    "rationality": "15f375a65908ba8aa90e31b532d03c57a83ec40d7a66f251e048bdbf445b002a",
    "atiss-small": "15d48e3581ad36d0ad4215f734e6444857393c7430d15aef11ad1d14f6bd010e",
    "sync2gen-small": "fe5b09080d13990f736c5bc2e89678527206d58e68b2cb5c0f66448f4c9c66b9",
    "haisor": "ad1a43874772be381c00265bec77e37e458f8bcb7cb3604aa8ff25e4b1a502d0",
}
"""SHA-256 of each recipe's weights (``weights_sha256``): as the code before --data made them;
the small generators' as the first shipped networks were made; HAISOR's since a scene's free
space averages eight draws from the floor's seed (its rewards changed, and a reset draws no
grid seed)."""
MEASURED_ON = ("2.13.0+cpu", "AVX512")
"""Torch and the CPU kernels it picked where ``BEFORE`` was measured: float sums round alike
only on the same kernels."""


def weights_sha256(path) -> str:
    """SHA-256 of a checkpoint's tensors, name and bytes, in their order (the file's other
    records, such as its config, may gain fields)."""
    digest = hashlib.sha256()
    for name, tensor in torch.load(path, map_location="cpu", weights_only=True)["state_dict"].items():
        digest.update(name.encode())
        digest.update(tensor.contiguous().view(-1).view(torch.uint8).numpy().tobytes())
    return digest.hexdigest()


@pytest.mark.parametrize("model", [pytest.param(m, marks=pytest.mark.slow) if m in ("atiss", "sync2gen") else m
                                   for m in sorted(RECIPES)])  # the small generators take the same path
def test_designer_data_gives_the_checkpoint_of_before(model, tmp_path):
    def checkpoint(folder, *extra):
        done = cli("train", model, *RECIPES[model], "--workers", "1", "--out", folder, *extra)
        assert done.returncode == 0, done.stderr
        (path,) = folder.glob("*.pt")
        return path

    ours, plain = checkpoint(tmp_path / "data", "--data", "designer"), checkpoint(tmp_path / "plain")
    assert ours.read_bytes() == plain.read_bytes()
    if model in BEFORE and (torch.__version__, torch.backends.cpu.get_cpu_capability()) == MEASURED_ON:
        assert weights_sha256(ours) == BEFORE[model]
