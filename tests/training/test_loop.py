"""The one training loop, through a trainer registered here as a third party would: it
trains a tiny model, is interrupted, resumes, and ends with the weights of an
uninterrupted run; it keeps the best epoch, stops early, and writes its curves."""

import csv
import json

import numpy as np
import pytest
import torch
from torch import nn

from haisor_bench.cli import main
from haisor_bench.training import TRAINERS, Learner, TrainContext, Trainer, TrainFiles, fit, register_trainer


class LineLearner(Learner):
    """Fit y = 2x + 1 from noisy samples; validation on a fixed grid."""

    learning_rate = 0.2
    title = "line"

    def __init__(self, epochs: int, stop_at: int | None = None, patience: int | None = None, noise: float = 0.1):
        self.model = nn.Linear(1, 1)
        self.epochs, self.steps_per_epoch, self.patience = epochs, 4, patience
        self.stop_at, self.noise = stop_at, noise
        self.grid = torch.linspace(-1, 1, 11)[:, None]

    def lr_factor(self, step: int) -> float:
        return 0.95 ** step

    def training_step(self, epoch, step, rng):
        x = torch.from_numpy(rng.uniform(-1, 1, (16, 1)).astype(np.float32))
        y = 2 * x + 1 + self.noise * torch.from_numpy(rng.standard_normal((16, 1)).astype(np.float32))
        loss = ((self.model(x) - y) ** 2).mean()
        return loss, {"loss": loss.item()}

    def validate(self, epoch):
        if self.stop_at == epoch + 1:
            raise KeyboardInterrupt
        return {"val_loss": float(((self.model(self.grid) - (2 * self.grid + 1)) ** 2).mean())}


class LineTrainer(Trainer):
    description = "a line, for the training loop's tests"

    def add_arguments(self, parser):
        parser.add_argument("--epochs", type=int, default=6)
        parser.add_argument("--stop-at", type=int, default=None)

    def run(self, args, ctx: TrainContext):
        out = ctx.out / "line.pt"
        files = TrainFiles(out)
        result = fit(lambda: LineLearner(args.epochs, args.stop_at), seed=args.seed, settings={"epochs": args.epochs},
                     threads=1, files=files, progress=False, log=ctx.log)
        torch.save(result.model.state_dict(), out)
        ctx.record(out, args.seed, {"source": "a line"}, {"epochs": args.epochs}, result,
                   {"val_loss": result.best["val_loss"]})
        files.state.unlink(missing_ok=True)
        return out


@pytest.fixture()
def line_trainer():
    register_trainer("test-line")(LineTrainer)
    yield
    TRAINERS._entries.pop("test-line")


def test_a_registered_trainer_resumes_to_the_weights_of_an_uninterrupted_run(line_trainer, tmp_path, capsys):
    assert main(["train", "test-line", "--out", str(tmp_path / "whole")]) == 0
    assert main(["train", "test-line", "--out", str(tmp_path / "cut"), "--stop-at", "4"]) == 130
    assert (tmp_path / "cut" / "line.train-state").is_file()
    capsys.readouterr()
    assert main(["train", "test-line", "--out", str(tmp_path / "cut")]) == 0
    assert "resuming after epoch 3" in capsys.readouterr().err
    whole, resumed = (torch.load(tmp_path / d / "line.pt") for d in ("whole", "cut"))
    assert all(torch.equal(whole[k], resumed[k]) for k in whole)
    assert torch.allclose(whole["weight"], torch.tensor([[2.0]]), atol=0.3)
    history = list(csv.DictReader((tmp_path / "cut" / "line.csv").open()))
    assert [int(row["epoch"]) for row in history] == [1, 2, 3, 4, 5, 6]
    assert list(history[0]) == ["epoch", "train_loss", "val_loss", "seconds"]
    assert (tmp_path / "cut" / "line.png").stat().st_size > 5_000
    entry = json.loads((tmp_path / "cut" / "manifest.json").read_text())["line.pt"]
    assert entry["command"] == f"python -m haisor_bench train test-line --out {tmp_path / 'cut'}"
    assert entry["epochs_run"] == 6 and entry["seed"] == 0 and len(entry["sha256"]) == 64


def test_best_epoch_kept_and_early_stopping(tmp_path):
    # A rate that blows up after a few steps: validation gets worse, the early weights are kept.
    class Diverging(LineLearner):
        def lr_factor(self, step):
            return 1.0 if step < 8 else 40.0

    result = fit(lambda: Diverging(epochs=20, patience=2), seed=0, settings={}, threads=1, progress=False,
                 log=lambda line: None)
    losses = [row["val_loss"] for row in result.history]
    assert result.best_epoch == 1 + int(np.argmin(losses)) and result.best_epoch < len(losses)
    assert len(result.history) == result.best_epoch + 3  # patience 2: three more epochs without a better one
    state = result.model.state_dict()
    again = fit(lambda: Diverging(epochs=20, patience=2), seed=0, settings={}, threads=1, progress=False,
                log=lambda line: None)
    assert all(torch.equal(state[k], again.model.state_dict()[k]) for k in state)  # deterministic for a seed


def test_a_state_file_of_other_settings_is_refused(tmp_path):
    from haisor_bench.errors import InputError

    state = tmp_path / "s"
    fit(lambda: LineLearner(epochs=1), seed=0, settings={"a": 1}, threads=1, state_path=state, progress=False,
        log=lambda line: None)
    with pytest.raises(InputError, match="other settings"):
        fit(lambda: LineLearner(epochs=2), seed=0, settings={"a": 2}, threads=1, state_path=state, progress=False,
            log=lambda line: None)


def test_checkpoints_go_to_a_working_folder_by_default_and_every_model_is_listed(capsys):
    from haisor_bench.bench.training import model_parser
    from haisor_bench.training import available_trainers, load_trainer

    assert {"rationality", "atiss", "sync2gen", "haisor"} <= set(available_trainers())
    args = model_parser("atiss", load_trainer("atiss")()).parse_args(["--room", "bedroom"])
    assert str(args.out) == "runs/checkpoints" and "assets" not in str(args.out)
    assert main(["train"]) == 0 and "haisor" in capsys.readouterr().out
    assert main(["train", "atis"]) == 2  # did you mean 'atiss'?


class _Hostile:
    """An object whose unpickling would run code: it touches ``marker``."""

    def __init__(self, marker):
        self.marker = marker

    def __reduce__(self):
        from pathlib import Path

        return Path.touch, (Path(self.marker),)


def test_a_state_file_whose_pickle_would_run_code_is_refused_without_running_it(line_trainer, tmp_path, capsys):
    marker = tmp_path / "the file's code ran"
    out = tmp_path / "cut"
    out.mkdir()
    torch.save({"settings": {"epochs": 6}, "model": _Hostile(marker)}, out / "line.train-state")
    capsys.readouterr()
    assert main(["train", "test-line", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "not a readable training state" in err and "would call getattr" in err, err
    assert not marker.exists()
