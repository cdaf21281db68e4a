"""Fidelity and speed of the learned generators, and what precision their targets ask for.

Three parts, each optional:

* ``--gens``: per generator (a ``--gen`` spec, e.g. ``atiss-small``, ``atiss`` or
  ``atiss:FOLDER`` for a checkpoint in training) and room type, the fidelity targets'
  columns on ``--rooms`` rooms of ``--seed`` against as many designer rooms of that seed
  (collision per room, rooms with an object across a wall, accuracy by regressor B, the
  category KL; with ``--near-copies`` the share of near-copies of a training room), the
  network's size and training time (its manifest, or the training history beside it), and
  the seconds per furnished room (fastest of two alternated passes) against the first
  generator of the same family listed (target: within 2x of the small networks).
* ``--precision``: the designer's own rooms with every object's position and footprint
  perturbed by Gaussian noise of sigma metres; how many cross a wall shows how precisely a
  generator must place furniture that the designer puts 1 cm from the wall.
* ``--curves CSV...``: collision, rooms across a wall and accuracy against training hours
  from training histories measured with ``--measure-every``, drawn to ``--plot``.

    python -m benchmarks.bench_generators [--gens atiss-small atiss sync2gen-small sync2gen]
        [--rooms 100] [--precision] [--curves FOLDER/atiss-bedroom.csv ... --plot curves.png]
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from haisor_bench.assets import AssetLibrary
from haisor_bench.generators import make_source
from haisor_bench.generators.learned import LearnedGenerator, training_rooms
from haisor_bench.generators.stats import category_frequencies, kl_divergence, near_copy_share, source_stats
from haisor_bench.manifest import read_manifest
from haisor_bench.metrics import Rationality, compute_metrics
from haisor_bench.scene import ROOM_TYPES
from haisor_bench.training import HELD_OUT_SEED

TARGETS = {  # (collision, share across a wall, accuracy), as the fidelity targets set them
    ("atiss", "bedroom"): (2.8, 0.15, 70.0), ("atiss", "livingroom"): (4.8, 0.15, 70.0),
    ("sync2gen", "bedroom"): (5.2, 0.25, 70.0), ("sync2gen", "livingroom"): (2.2, 0.25, 70.0),
}
TARGET_KL = 0.05
SIGMAS = (0.0, 0.0025, 0.005, 0.01, 0.02, 0.05)  # m


def rooms(source, room: str, seed: int, n: int, desc: str) -> list:
    return [source.scene(room, seed, i) for i in tqdm(range(n), desc=desc, leave=False)]


def seconds_per_room(sources: dict, room: str, n: int, seed: int) -> dict[str, float]:
    """The fastest of two alternated passes of ``n`` furnished rooms per source, each loaded
    and warmed up (checkpoint, retrieval cache) on rooms of another seed first."""
    for source in sources.values():
        for i in range(5):
            source.scene(room, seed + 1, i)
    best = dict.fromkeys(sources, float("inf"))
    for _ in range(2):
        for spec, source in sources.items():
            t0 = time.perf_counter()
            for i in range(n):
                source.scene(room, seed, i)
            best[spec] = min(best[spec], (time.perf_counter() - t0) / n)
    return best


def label(spec: str) -> str:
    """``spec`` short enough for the table's first column: a checkpoint by its folder's name."""
    name, _, argument = spec.partition(":")
    return spec if len(spec) <= 28 else f"{name}:{Path(argument).name}"[:28]


def training_seconds(generator: LearnedGenerator, room: str) -> float | None:
    path = generator.checkpoint(room)
    seconds = read_manifest(path.parent).get(path.name, {}).get("train_seconds")
    history = path.with_suffix(".csv")
    if seconds is None and history.exists():
        with history.open() as f:
            seconds = float(list(csv.DictReader(f))[-1]["seconds"])
    return seconds


def fidelity(specs: list[str], room: str, n: int, seed: int, library: AssetLibrary, near_copies: bool,
             speed_rooms: int) -> None:
    regressor_b = Rationality("B")
    sources = {spec: make_source(spec, library) for spec in ("designer", *specs)}
    designer_frequencies = category_frequencies(rooms(sources["designer"], room, seed, n, "designer"))
    speed = seconds_per_room(sources, room, speed_rooms, seed)
    print(f"\n{n} {room}s of seed {seed} against as many designer rooms; seconds per furnished room over "
          f"{speed_rooms} rooms (designer {speed['designer']:.3f} s), against the family's first generator listed")
    print(f"  {'generator':28s} {'collision':>9s} {'across':>7s} {'accuracy':>8s} {'KL':>6s} {'copies':>6s}"
          f" {'params':>7s} {'trained':>8s} {'s/room':>7s} {'speed':>6s}")
    first_of_family: dict[str, float] = {}
    for spec in specs:
        generator = sources[spec]
        made, per_room = rooms(generator, room, seed, n, spec), speed[spec]
        training = None
        if near_copies and isinstance(generator, LearnedGenerator):
            source, train_seed, indices = training_rooms(generator, room)
            training = [make_source(source, library).scene(room, train_seed, i)
                        for i in tqdm(indices, desc=f"{spec}'s training rooms", leave=False)]
        g = source_stats(made, library, regressor_b)
        kl = kl_divergence(designer_frequencies, category_frequencies(made))
        family = getattr(generator, "family", spec)
        reference = first_of_family.setdefault(family, per_room)
        params = sum(p.numel() for p in generator.network(room).parameters()) / 1e6 \
            if isinstance(generator, LearnedGenerator) else None
        trained = training_seconds(generator, room) if isinstance(generator, LearnedGenerator) else None
        copies = "" if training is None else f"{near_copy_share(made, training):.0%}"
        print(f"  {label(spec):28s} {g['collision']:9.2f} {g['rooms_across_wall']:7.0%} {g['accuracy']:8.1f}"
              f" {kl:6.3f} {copies:>6s} {'' if params is None else f'{params:.2f}M':>7s}"
              f" {'' if trained is None else f'{trained / 3600:.1f} h':>8s} {per_room:7.3f} {per_room / reference:5.2f}x")
    for (family, bar_room), (c, a, acc) in TARGETS.items():
        if bar_room == room:
            print(f"  target {family}: collision <= {c}, across <= {a:.0%}, accuracy >= {acc:.0f}, KL <= {TARGET_KL}")


def precision(room: str, n: int, seed: int, library: AssetLibrary) -> None:
    """The designer's rooms with their objects' x, z, width and depth each moved by N(0, sigma)."""
    scenes = rooms(make_source("designer", library), room, seed, n, "designer")
    print(f"\n{n} designer {room}s of seed {seed}, positions and footprints perturbed by N(0, sigma)")
    print(f"  {'sigma':>7s} {'across':>7s} {'collision':>9s}")
    for sigma in SIGMAS:
        rng = np.random.default_rng(0)
        across, collision = [], []
        for scene in scenes:
            objects = []
            for o in scene.objects:
                dx, dz, dw, dd = rng.normal(0.0, sigma, 4)
                objects.append(dataclasses.replace(
                    o, position=(o.position[0] + dx, o.position[1], o.position[2] + dz),
                    size=(max(0.05, o.size[0] + dw), o.size[1], max(0.05, o.size[2] + dd))))
            m = compute_metrics(dataclasses.replace(scene, objects=objects), manip="none", library=library)
            across.append(m["n_wall"] > 0)
            collision.append(m["collision"])
        print(f"  {sigma * 100:5.2f}cm {np.mean(across):7.0%} {np.mean(collision):9.2f}")


def plot_curves(paths: list[Path], out: Path) -> None:
    """Collision, rooms across a wall and accuracy against training hours, one line per
    history, its family's target dashed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    columns = (("collision", "collision per room"), ("across_wall", "rooms across a wall"),
               ("accuracy", "accuracy (regressor B)"))
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    for path in paths:
        with path.open() as f:
            rows = [r for r in csv.DictReader(f) if r.get("collision")]
        hours = [float(r["seconds"]) / 3600 for r in rows]
        label = f"{path.parent.name}/{path.stem}"
        family, _, room = path.stem.rpartition("-")
        bars = TARGETS.get((family.removesuffix("-small"), room))
        for k, (ax, (key, _)) in enumerate(zip(axes, columns)):
            line, = ax.plot(hours, [float(r[key]) for r in rows], marker=".", label=label)
            if bars is not None:
                ax.axhline(bars[k], color=line.get_color(), linestyle="--", linewidth=0.8)
        print(f"  {label}: {len(rows)} measurements, last at {hours[-1]:.1f} h: "
              + ", ".join(f"{key} {float(rows[-1][key]):.3g}" for key, _ in columns))
    for ax, (_, title) in zip(axes, columns):
        ax.set_title(title)
        ax.set_xlabel("training hours")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--gens", nargs="*", default=["atiss-small", "atiss", "sync2gen-small", "sync2gen"])
    parser.add_argument("--room", nargs="+", default=list(ROOM_TYPES), choices=ROOM_TYPES)
    parser.add_argument("--rooms", type=int, default=100)
    parser.add_argument("--seed", type=int, default=HELD_OUT_SEED)
    parser.add_argument("--speed-rooms", type=int, default=20, help="rooms per timed pass (default: 20)")
    parser.add_argument("--near-copies", action="store_true",
                        help="search every training room for near-copies (makes those rooms again: slow)")
    parser.add_argument("--precision", action="store_true")
    parser.add_argument("--curves", nargs="*", type=Path, default=[])
    parser.add_argument("--plot", type=Path, default=Path("generator-curves.png"))
    args = parser.parse_args()
    library = AssetLibrary()
    for room in args.room:
        if args.gens:
            fidelity(args.gens, room, args.rooms, args.seed, library, args.near_copies, args.speed_rooms)
        if args.precision:
            precision(room, args.rooms, args.seed, library)
    if args.curves:
        plot_curves(args.curves, args.plot)


if __name__ == "__main__":
    main()
