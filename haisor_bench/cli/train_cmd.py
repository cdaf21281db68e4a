"""``train rationality|atiss|sync2gen ...``: train a model the benchmark ships and record it
in the checkpoint manifest (command, seed, data, metrics, hash)."""

from __future__ import annotations

import multiprocessing
import shlex
import sys
from dataclasses import asdict
from pathlib import Path

import numpy as np
from scipy.stats import spearmanr

from haisor_bench import __version__
from haisor_bench.assets import AssetLibrary
from haisor_bench.cli.common import add_assets_option, progress
from haisor_bench.errors import InputError
from haisor_bench.generators import make_source
from haisor_bench.geometry.layout import Layout
from haisor_bench.manifest import checkpoints_dir, record
from haisor_bench.metrics.rationality import (
    HALVES, RationalityRegressor, RegressorConfig, checkpoint_path, file_sha256, save_checkpoint,
)
from haisor_bench.metrics.rationality_train import PerturbedRooms, TrainConfig, evaluate, plot_history, train_regressor
from haisor_bench.scene import ROOM_TYPES
from haisor_bench.scene.model import Scene

HELD_OUT_SEED = 1000  # designer seed of the rooms the models are measured on, never trained on
STATS_ROOMS = 40  # generated rooms compared with as many designer rooms


def configure(parser) -> None:
    sub = parser.add_subparsers(dest="model", metavar="MODEL", required=True, parser_class=type(parser))
    ra = sub.add_parser("rationality", help="a rationality regressor (ResNet-18 on the top-down raster)",
                        description="Train rationality regressor A (the reward) or B (the Accuracy metric) "
                                    "of one room type on its half of the designer rooms.")
    ra.add_argument("--room", required=True, choices=ROOM_TYPES)
    ra.add_argument("--half", required=True, choices=HALVES,
                    help="A: even-numbered source rooms (the reward); B: odd-numbered (the metric)")
    ra.add_argument("--scenes", type=int, default=1000, help="source rooms of the half (default: 1000)")
    ra.add_argument("--epochs", type=int, default=TrainConfig.epochs, help="at most (default: %(default)s)")
    ra.add_argument("--res", type=int, default=RegressorConfig.resolution, help="raster side (default: %(default)s)")
    ra.add_argument("--width", type=int, default=RegressorConfig.width,
                    help="channels of the first stage (default: %(default)s)")
    ra.add_argument("--copies", type=int, default=TrainConfig.copies,
                    help="perturbed samples per room per epoch (default: %(default)s)")
    ra.add_argument("--held-out", type=int, default=200, metavar="N",
                    help=f"held-out rooms (designer seed {HELD_OUT_SEED}) the result is measured on (default: 200)")
    ra.set_defaults(train=_rationality)

    from haisor_bench.generators.atiss import AtissTrainConfig
    from haisor_bench.generators.sync2gen import Sync2GenTrainConfig

    for name, defaults, text in (("atiss", AtissTrainConfig, "the ATISS-style autoregressive transformer"),
                                 ("sync2gen", Sync2GenTrainConfig, "the Sync2Gen-style slot VAE")):
        gen = sub.add_parser(name, help=f"{text} (--gen {name})",
                             description=f"Train {text} of one room type on designer rooms.")
        gen.add_argument("--room", required=True, choices=ROOM_TYPES)
        gen.add_argument("--scenes", type=int, default=4000, help="designer rooms to learn from (default: 4000)")
        gen.add_argument("--epochs", type=int, default=defaults.epochs, help="(default: %(default)s)")
        gen.set_defaults(train=_atiss if name == "atiss" else _sync2gen)
    for cmd in sub.choices.values():
        cmd.add_argument("--seed", type=int, default=0, help="seed of the designer rooms and of training (default: 0)")
        cmd.add_argument("--out", type=Path, default=None, metavar="DIR",
                         help="checkpoint folder (default: assets/checkpoints, recorded in its manifest)")
        cmd.add_argument("--workers", type=int, default=2, help="processes making designer rooms (default: 2)")
        add_assets_option(cmd)


def run(args) -> int:
    if args.workers < 1:
        raise InputError("train: --workers must be at least 1")
    return args.train(args)


# -- rationality ----------------------------------------------------------------------
def _rationality(args) -> int:
    if args.scenes < 10 or args.epochs < 1 or args.res < 16 or args.width < 4 or args.copies < 1 or args.held_out < 1:
        raise InputError("train rationality: --scenes ≥ 10, --epochs ≥ 1, --res ≥ 16, --width ≥ 4, "
                         "--copies ≥ 1 and --held-out ≥ 1")
    library = AssetLibrary(args.assets)
    folder = args.out or checkpoints_dir()
    out = checkpoint_path(args.room, args.half, folder)
    config = RegressorConfig(resolution=args.res, width=args.width)
    cfg = TrainConfig(epochs=args.epochs, copies=args.copies, seed=args.seed)

    # Half A takes the even-numbered designer rooms of the seed, half B the odd ones; the
    # last tenth of the half validates (early stopping), the held-out seed measures.
    offset = HALVES.index(args.half)
    indices = [2 * k + offset for k in range(args.scenes)]
    n_val = max(2, args.scenes // 10)
    layouts = _layouts(library, designer_scenes(library, args.room, args.seed, indices,
                                                f"designer {args.room}s, half {args.half}", args.workers))
    held_out = _layouts(library, designer_scenes(library, args.room, HELD_OUT_SEED, list(range(args.held_out)),
                                                 "held-out rooms", args.workers))
    train = PerturbedRooms(layouts[:-n_val], args.room, args.res)
    val = PerturbedRooms(layouts[-n_val:], args.room, args.res)

    state = out.with_suffix(".train-state")
    result = train_regressor(train, val, config, cfg, state_path=state, progress=progress, log=_log)
    save_checkpoint(result.model, config, args.room, args.half, out)
    plot = plot_history(result.history, result.best_epoch,
                        f"rationality regressor {args.half}, {args.room}s: best epoch {result.best_epoch}",
                        out.with_suffix(".png"))

    # Measure what ships: the saved checkpoint, on rooms and perturbations never seen.
    regressor = RationalityRegressor.load(out)
    test = PerturbedRooms(held_out, args.room, args.res).fixed(copies=4, seed=HELD_OUT_SEED)
    scores = regressor.score_rasters(test.rasters)
    metrics = {f"held_out_{k}": v for k, v in evaluate(scores, test).items()}
    best = result.history[result.best_epoch - 1]
    metrics.update({k: best[k] for k in ("val_mae", "val_spearman", "val_unperturbed_mean")})
    other = checkpoint_path(args.room, HALVES[1 - offset], folder)
    if other.is_file():
        other_scores = RationalityRegressor.load(other).score_rasters(test.rasters)
        metrics["agreement_with_other_half"] = {
            "spearman": float(spearmanr(scores, other_scores).statistic),
            "mean_abs_difference": float(np.mean(np.abs(scores - other_scores)))}
    data = {"source": "designer", "seed": args.seed,
            "rooms": f"{'even' if offset == 0 else 'odd'} indices {indices[0]}..{indices[-1]} "
                     f"({args.scenes} rooms; the last {n_val} validate)",
            "held_out": f"designer seed {HELD_OUT_SEED}, rooms 0..{args.held_out - 1}, 4 perturbations each "
                        "and the room itself"}
    manifest = _record(out, args, data, {**asdict(config), **asdict(cfg)}, result.best_epoch, result.history,
                       result.seconds, metrics, folder)
    state.unlink(missing_ok=True)
    print(f"held-out {args.room}s: Spearman {metrics['held_out_spearman']:.3f}, MAE {metrics['held_out_mae']:.3f}, "
          f"unperturbed rooms {metrics['held_out_unperturbed_mean']:.3f}")
    if "agreement_with_other_half" in metrics:
        agreement = metrics["agreement_with_other_half"]
        print(f"agreement with half {HALVES[1 - offset]}: Spearman {agreement['spearman']:.3f}, "
              f"mean |difference| {agreement['mean_abs_difference']:.3f}")
    print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB), {plot}; recorded in {manifest}")
    return 0


# -- generators -----------------------------------------------------------------------
def _atiss(args) -> int:
    from haisor_bench.generators.atiss import AtissGenerator, AtissTrainConfig, save_atiss, train_atiss

    cfg = AtissTrainConfig(epochs=args.epochs, seed=args.seed)
    return _generator(args, "atiss", cfg, train_atiss, save_atiss, AtissGenerator)


def _sync2gen(args) -> int:
    from haisor_bench.generators.sync2gen import Sync2GenGenerator, Sync2GenTrainConfig, save_sync2gen, train_sync2gen

    cfg = Sync2GenTrainConfig(epochs=args.epochs, seed=args.seed)
    return _generator(args, "sync2gen", cfg, train_sync2gen, save_sync2gen, Sync2GenGenerator)


def _generator(args, kind: str, cfg, train_fn, save_fn, generator_cls) -> int:
    from haisor_bench.generators.learned import encode_scene, generator_checkpoint
    from haisor_bench.generators.stats import compare

    if args.scenes < 20 or args.epochs < 1:
        raise InputError(f"train {kind}: --scenes ≥ 20 and --epochs ≥ 1")
    library = AssetLibrary(args.assets)
    folder = args.out or checkpoints_dir()
    out = generator_checkpoint(kind, args.room, folder)
    scenes = designer_scenes(library, args.room, args.seed, list(range(args.scenes)), f"designer {args.room}s",
                             args.workers)
    rooms = [encode_scene(s) for s in scenes]
    n_val = max(2, args.scenes // 20)
    state = out.with_suffix(".train-state")
    net, history = train_fn(rooms[:-n_val], rooms[-n_val:], cfg, state_path=state, progress=progress, log=_log)
    save_fn(net, args.room, out)
    plot = _plot_generator(kind, history, out.with_suffix(".png"))

    # Measure what ships: rooms of the saved checkpoint against as many held-out designer rooms.
    generator = generator_cls(library, out)
    n = STATS_ROOMS
    generated = [generator.scene(args.room, HELD_OUT_SEED, i) for i in progress(range(n), f"{kind} rooms")]
    reference = designer_scenes(library, args.room, HELD_OUT_SEED, list(range(n)), "designer rooms", 1)
    stats = compare(generated, reference, library)
    best = min(history, key=lambda row: row["val_loss"])
    data = {"source": "designer", "seed": args.seed,
            "rooms": f"indices 0..{args.scenes - 1} ({args.scenes} rooms; the last {n_val} validate)",
            "measured_on": f"{n} rooms of seed {HELD_OUT_SEED} against designer rooms 0..{n - 1} of that seed"}
    metrics = {"best_val_loss": best["val_loss"], "kl_category": stats["kl_category"],
               "generated": stats["generated"], "designer": stats["reference"]}
    manifest = _record(out, args, data, asdict(cfg), best["epoch"], history, history[-1]["seconds"], metrics, folder)
    state.unlink(missing_ok=True)
    g, r = stats["generated"], stats["reference"]
    print(f"{kind} {args.room}s against designer rooms ({n} each): category KL {stats['kl_category']:.3f}; "
          f"distinct {g['distinct_rooms']}/{n}; furnished {g['furnished_share']:.0%}; "
          + (f"with a bed {g['bedrooms_with_bed']:.0%}; " if g["bedrooms_with_bed"] is not None else "")
          + f"collision {g['collision']:.2f} (designer {r['collision']:.2f}); free space {g['free_space']:.2f} "
          f"({r['free_space']:.2f}); manipulation {_fmt(g['movable_manipulation'])} ({_fmt(r['movable_manipulation'])})")
    print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB), {plot}; recorded in {manifest}")
    return 0


def _plot_generator(kind: str, history: list[dict], out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    epochs = [row["epoch"] for row in history]
    keys = [k for k in history[0] if k.startswith(("train_", "val_")) and k != "val_loss"]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.4))
    for ax, prefix in zip(axes, ("train_", "val_")):
        for key in (k for k in keys if k.startswith(prefix)):
            ax.plot(epochs, [row[key] for row in history], label=key[len(prefix):])
        ax.set_title("training" if prefix == "train_" else "validation", fontsize=9)
        ax.set_xlabel("epoch")
        ax.legend(frameon=False, fontsize=8)
    fig.suptitle(f"{kind}: negative log-likelihood terms", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


# -- shared ---------------------------------------------------------------------------
def _record(out: Path, args, data: dict, config: dict, best_epoch: int, history: list[dict], seconds: float,
            metrics: dict, folder: Path) -> Path:
    entry = {
        "command": "python -m haisor_bench " + shlex.join(sys.argv[1:]),
        "seed": args.seed, "data": data, "config": config,
        "best_epoch": best_epoch, "epochs_run": history[-1]["epoch"], "train_seconds": round(seconds, 1),
        "metrics": _rounded(metrics), "sha256": file_sha256(out), "bytes": out.stat().st_size,
        "haisor_bench": __version__,
    }
    return record(out.name, entry, folder)


def _rounded(value):
    if isinstance(value, float):
        return round(value, 4)
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in value.items()}
    return value


def _fmt(value) -> str:
    return "n/a" if value is None else f"{value:.2f}"


def _log(line: str) -> None:
    print(line, file=sys.stderr)


def _layouts(library: AssetLibrary, scenes: list[Scene]) -> list[Layout]:
    return [Layout(scene, library.parts) for scene in scenes]


def designer_scenes(library: AssetLibrary, room: str, seed: int, indices: list[int], desc: str,
                    workers: int = 2) -> list[Scene]:
    """Designer rooms ``indices`` of ``seed``, made by ``workers`` processes."""
    if workers <= 1 or len(indices) < 50:
        source = make_source("designer", library)
        return [source.scene(room, seed, i) for i in progress(indices, desc)]
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(workers, _init_designer, (str(library.directory),)) as pool:
        jobs = pool.imap(_designer_scene, [(room, seed, i) for i in indices], chunksize=8)
        return list(progress(jobs, desc, total=len(indices)))


_DESIGNER = None  # one per worker process


def _init_designer(directory: str) -> None:
    global _DESIGNER
    _DESIGNER = make_source("designer", AssetLibrary(directory))


def _designer_scene(job: tuple[str, int, int]) -> Scene:
    return _DESIGNER.scene(*job)
