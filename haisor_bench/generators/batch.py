"""Many scenes of a source at once, on an executor's workers: what the trainings need
(thousands of designer rooms). Scene ``i`` depends only on (source, room type, seed, i),
so the result is the same on any executor."""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

from tqdm import tqdm

from haisor_bench.assets import AssetLibrary
from haisor_bench.generators import SceneSource, make_source
from haisor_bench.scene.model import Scene

PARALLEL_FROM = 50  # fewer scenes are made here: starting workers costs more


def make_scenes(spec: str, room: str, seed: int, indices: Sequence[int], library: AssetLibrary,
                executor=None, desc: str = "", progress: bool = True) -> list[Scene]:
    """Scenes ``indices`` of source ``spec``, in order; on ``executor`` (an
    ``haisor_bench.bench.executors`` executor) when there are many."""
    jobs = [(room, seed, int(i)) for i in indices]
    bar = dict(desc=desc or f"{spec} {room}s", total=len(jobs), unit="scene", file=sys.stderr,
               disable=not progress, dynamic_ncols=True)
    if executor is None or executor.workers == 1 or len(jobs) < PARALLEL_FROM:
        source = make_source(spec, library)
        return [source.scene(*job) for job in tqdm(jobs, **bar)]
    results = executor.map(_scene, jobs, setup=_source, setup_arg=(spec, str(library.directory)))
    return list(tqdm(results, **bar))


def _source(arg: tuple[str, str]) -> SceneSource:
    spec, directory = arg
    return make_source(spec, AssetLibrary(Path(directory)))


def _scene(source: SceneSource, job: tuple[str, int, int]) -> Scene:
    return source.scene(*job)
