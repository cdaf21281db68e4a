"""Calibration of the kinematic manipulation proxy against the SAPIEN trial, and its speed.

Runs both on the same movable parts of designer rooms and of generated (perturbed
designer) rooms, and prints their agreement (|p_phys − p_kin| ≤ 0.2; target ≥ 95%), a
table of outcomes, and each one's time per part. The trial is timed against the trial as
it was before it was made fast (``physics_reference.py``: the same trial code on the
earlier humanoid and world), on the same parts in the same run, with the share of parts
whose p stays within 0.02 of it (target ≥ 98%, at least 3× faster); a room's world and
humanoid are timed apart. The proxy is timed on rooms it has not
seen (every opening path computed afresh) and again on the same rooms (paths and trials
kept, as in an episode, where objects only translate and most neighbourhoods stay as they were), against the proxy as first written, sample by
sample in Python (``kinematic_reference.py``, same outcomes), measured in the same run.
``--rates`` also reruns physics at other simulation rates on the first parts, to show that
100 Hz gives the outcomes of 500 Hz.

    python -m benchmarks.bench_manipulation [--parts 200] [--rates 500]
"""

from __future__ import annotations

import argparse
import collections
import time
from dataclasses import replace

import numpy as np

from benchmarks.kinematic_reference import reference_trials
from benchmarks.physics_reference import ReferenceHumanoid, reference_world
from haisor_bench.assets import AssetLibrary
from haisor_bench.generators import make_source
from haisor_bench.geometry import Layout, kinematic_trials
from haisor_bench.sim import PhysicsConfig
from haisor_bench.sim.humanoid import Humanoid
from haisor_bench.sim.trial import run_trial
from haisor_bench.sim.world import build_world

SOURCES = ("designer", "perturbed:designer")


def parts_of_rooms(library, n_parts: int, seed: int = 11):
    """(scene, layout, part index) of the first ``n_parts`` movable parts, alternating
    sources and room types."""
    sources = [make_source(s, library) for s in SOURCES]
    out, index = [], 0
    while len(out) < n_parts:
        for source in sources:
            for room in ("bedroom", "livingroom"):
                scene = source.scene(room, seed, index)
                layout = Layout(scene, library.parts)
                out += [(scene, layout, t.part_index) for t in kinematic_trials(layout)]
        index += 1
    return out[:n_parts]


def timed_trials(trials, layouts: list[Layout]) -> tuple[float, list]:
    """Seconds per part of ``trials`` over the layouts, and their results."""
    t0 = time.perf_counter()
    out = [trials(layout) for layout in layouts]
    return (time.perf_counter() - t0) / max(1, sum(map(len, out))), out


def physics(cases, library, config: PhysicsConfig, reference: bool = False):
    """The trial of every case, one world and humanoid a room; the results, seconds a
    part in the trials and seconds a room building worlds and humanoids."""
    results, elapsed, building, worlds = [], 0.0, 0.0, {}
    for scene, layout, k in cases:
        if id(scene) not in worlds:
            t0 = time.perf_counter()
            world = (reference_world if reference else build_world)(scene, library, config)
            worlds.clear()
            worlds[id(scene)] = (world, ReferenceHumanoid(world.scene) if reference else Humanoid(world.scene))
            building += time.perf_counter() - t0
        world, humanoid = worlds[id(scene)]
        t0 = time.perf_counter()
        results.append(run_trial(world, humanoid, layout, k))
        elapsed += time.perf_counter() - t0
    return results, elapsed / len(cases), building / len({id(scene) for scene, _, _ in cases})


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--parts", type=int, default=200)
    parser.add_argument("--rates", type=int, nargs="*", default=[500])
    parser.add_argument("--rate-parts", type=int, default=40)
    args = parser.parse_args()
    library = AssetLibrary()
    cases = parts_of_rooms(library, args.parts)
    physics(cases[:1], library, PhysicsConfig())  # load the robot's meshes and compile once

    scenes = list({id(scene): scene for scene, _, _ in cases}.values())
    kinematic_trials(cases[0][1])  # compile
    reference_trials(cases[0][1])
    t_ref, reference = timed_trials(reference_trials, [Layout(scene, library.parts) for scene in scenes])
    fresh = [Layout(scene, library.parts) for scene in scenes]
    t_kin, by_scene = timed_trials(kinematic_trials, fresh)
    t_warm, again = timed_trials(kinematic_trials, fresh)
    same = all([(t.p, t.reason) for t in by_scene[i]] == [(t.p, t.reason) for t in reference[i]]
               and by_scene[i] == again[i] for i in range(len(scenes)))
    trials = {(id(scene), t.part_index): t for scene, ts in zip(scenes, by_scene) for t in ts}
    kinematic = [trials[id(scene), k] for scene, _, k in cases]
    base = PhysicsConfig()
    before, t_before, build_before = physics(cases, library, base, reference=True)
    phys, t_phys, build = physics(cases, library, base)
    n_scenes = len(scenes)

    p_kin = np.array([t.p for t in kinematic])
    p_phys = np.array([r.p for r in phys])
    agree = np.abs(p_kin - p_phys) <= 0.2
    print(f"parts: {len(cases)} from {', '.join(SOURCES)} (bedrooms and living rooms)")
    print(f"agreement |p_phys - p_kin| <= 0.2: {agree.mean() * 100:.1f}%   (target >= 95%)")
    print(f"mean p: kinematic {p_kin.mean():.3f}, physics {p_phys.mean():.3f}; "
          f"mean |difference| {np.abs(p_kin - p_phys).mean():.3f}")
    print(f"time per part: kinematic {t_kin * 1e3:.2f} ms, physics {t_phys * 1e3:.1f} ms "
          f"at {round(1 / base.timestep)} Hz (ratio {t_phys / t_kin:.0f}x)")
    print(f"kinematic proxy per part: {t_kin * 1e3:.2f} ms on new rooms, {t_warm * 1e3:.2f} ms on the same rooms "
          f"again (paths and trials kept, as an episode keeps them); the sample-by-sample reference {t_ref * 1e3:.2f} ms: {t_ref / t_kin:.1f}x and "
          f"{t_ref / t_warm:.1f}x faster (target >= 10x); outcomes {'the same' if same else 'DIFFERENT'} "
          f"on all {sum(map(len, by_scene))} parts of the {len(scenes)} rooms")
    close = np.abs(p_phys - np.array([r.p for r in before])) <= 0.02
    print(f"physics trial per part: {t_phys * 1e3:.1f} ms against {t_before * 1e3:.1f} ms before, "
          f"{t_before / t_phys:.2f}x faster (target >= 3x); p within 0.02 of before on {close.mean() * 100:.1f}% "
          f"of parts (target >= 98%)")
    print(f"world and humanoid per room: {build * 1e3:.0f} ms against {build_before * 1e3:.0f} ms before; "
          f"with them, per part: {(t_phys + build * n_scenes / len(cases)) * 1e3:.1f} ms against "
          f"{(t_before + build_before * n_scenes / len(cases)) * 1e3:.1f} ms")
    outcomes = collections.Counter((r.reason, "agree" if a else "differ") for r, a in zip(phys, agree))
    print("physics outcomes:")
    for (reason, verdict), n in sorted(outcomes.items()):
        print(f"  {reason:34s} {verdict:6s} {n}")
    kinds = collections.defaultdict(list)
    for (scene, layout, k), a in zip(cases, agree):
        kinds[layout.parts[k].joint.type].append(a)
    print("agreement by joint: " + ", ".join(f"{j} {np.mean(v) * 100:.0f}% of {len(v)}" for j, v in kinds.items()))

    subset = cases[: args.rate_parts]
    for rate in args.rates:
        other, t_other, _ = physics(subset, library, replace(base, timestep=1.0 / rate))
        same = np.abs(np.array([r.p for r in other]) - p_phys[: len(subset)]) <= 0.05
        print(f"{rate} Hz on the first {len(subset)} parts: outcome within 0.05 of 100 Hz in "
              f"{same.mean() * 100:.0f}%, {t_other * 1e3:.0f} ms per part")


if __name__ == "__main__":
    main()
