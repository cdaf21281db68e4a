"""The exact outputs of everything that decides a move or makes a published number, on a
committed set of scenes and rasters, as one SHA-256 each: two machines whose fingerprints are
equal give the same rows. ``tests/test_fingerprint.py`` compares them with the committed
ones; ``benchmarks/bench_determinism.py`` with those of the same machine under other kernels,
instruction sets and thread counts.

Parts (each hashes the exact bits: float arrays as little-endian bytes, records as JSON
with floats as the shortest repr that reads back to the same double):

- ``rasters``: the top-down channels of every scene (OpenCV's polygon filling);
- ``regressors``: regressors A and B of both room types on the committed rasters;
- ``geometry``: every metric but accuracy of every scene, kinematic manipulation, both
  free-space samplings (the numba kernels, numpy's trigonometry and BLAS);
- ``qnet``: the shipped HAISOR Q-networks' Q-values of every scene's first state;
- ``generator``: rooms of the ATISS- and Sync2Gen-style generators (their networks' sampling);
- ``episodes``: the moves and returns of short ``haisor``, ``sa`` and ``continuous`` episodes
  (all of the above together, through a search, an annealing chain and an actor-critic);
- ``physics`` (``physics=True``): the SAPIEN trial of every openable part of one scene.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, is_dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np
import torch

from haisor_bench.assets import AssetLibrary
from haisor_bench.scene import Scene, load_scene

PARTS = ("rasters", "regressors", "geometry", "qnet", "generator", "episodes")
EPISODE_AGENTS = {"haisor": {"iterations": 4, "rollout": 4}, "sa": {"iterations": 300, "cooling_every": 30},
                  "continuous": {}}
EPISODE_STEPS = 12
GENERATORS = ("atiss", "sync2gen")
GENERATOR_ROOMS = 2


def digest(value: Any) -> str:
    """SHA-256 of ``value``'s exact bits: arrays by dtype, shape and bytes, everything else
    as canonical JSON (dataclasses as dicts, floats as their exact repr)."""
    h = hashlib.sha256()
    _feed(h, value)
    return h.hexdigest()


def _feed(h, value: Any) -> None:
    if isinstance(value, torch.Tensor):
        value = value.detach().numpy()
    if isinstance(value, np.ndarray):
        array = np.ascontiguousarray(value)
        h.update(f"{array.dtype.newbyteorder('<').str}{array.shape}".encode())
        h.update(array.astype(array.dtype.newbyteorder("<"), copy=False).tobytes())
    elif isinstance(value, (list, tuple)):
        h.update(b"[")
        for item in value:
            _feed(h, item)
        h.update(b"]")
    elif isinstance(value, dict):
        h.update(b"{")
        for key in sorted(value):
            h.update(json.dumps(str(key)).encode())
            _feed(h, value[key])
        h.update(b"}")
    elif is_dataclass(value) and not isinstance(value, type):
        _feed(h, asdict(value))
    elif isinstance(value, (np.floating, np.integer, np.bool_)):
        _feed(h, value.item())
    else:
        h.update(json.dumps(value).encode())


class FingerprintInputs:
    """The committed inputs: ``scenes/*.json`` and ``rasters.npz`` (``rasters_ROOM`` arrays of
    (N, 22, 64, 64) uint8) in ``folder``."""

    def __init__(self, folder: Path, library: AssetLibrary):
        self.folder = Path(folder)
        self.library = library
        self.scenes: list[Scene] = [load_scene(p, library.ids) for p in sorted(self.folder.glob("scenes/*.json"))]
        with np.load(self.folder / "rasters.npz") as data:
            self.rasters = {key.removeprefix("rasters_"): data[key] for key in data.files}


def fingerprint(inputs: FingerprintInputs, parts: tuple[str, ...] = PARTS,
                physics: bool = False) -> dict[str, str]:
    """One SHA-256 per part (``PARTS``, and ``physics`` when asked)."""
    makers: dict[str, Callable[[FingerprintInputs], Any]] = {
        "rasters": _rasters, "regressors": _regressors, "geometry": _geometry, "qnet": _qnet,
        "generator": _generator, "episodes": _episodes, "physics": _physics}
    unknown = [p for p in parts if p not in makers]
    if unknown:
        raise ValueError(f"unknown fingerprint parts {unknown} (of {', '.join(makers)})")
    wanted = tuple(parts) + (("physics",) if physics and "physics" not in parts else ())
    return {part: digest(makers[part](inputs)) for part in wanted}


def _rasters(x: FingerprintInputs):
    from haisor_bench.geometry import Layout
    from haisor_bench.raster import rasterize_layout

    return [rasterize_layout(Layout(scene, x.library.parts), scene.room_type) for scene in x.scenes]


def _regressors(x: FingerprintInputs):
    from haisor_bench.metrics import Rationality

    return {f"{room}-{half}": Rationality(half).regressor(room).score_rasters(rasters)
            for room, rasters in sorted(x.rasters.items()) for half in ("A", "B")}


def _geometry(x: FingerprintInputs):
    from haisor_bench.metrics import compute_metrics

    return [compute_metrics(scene, "kinematic", sampling, x.library, accuracy=False)
            for scene in x.scenes for sampling in ("random", "center")]


def _qnet(x: FingerprintInputs):
    from haisor_bench.agents.haisor.agent import qnet_checkpoint
    from haisor_bench.agents.haisor.qnet import QEvaluator, load_qnet
    from haisor_bench.env import EnvConfig, SceneOptEnv

    out = []
    for scene in x.scenes:
        net, _ = load_qnet(qnet_checkpoint("haisor", scene.room_type))
        env = SceneOptEnv(scene, library=x.library, config=EnvConfig(manip="kinematic"))
        env.reset(seed=0)
        out.append(QEvaluator(net)([env]))
    return out


def _generator(x: FingerprintInputs):
    from haisor_bench.generators import make_source
    from haisor_bench.scene import scene_to_dict

    return [scene_to_dict(make_source(name, x.library).scene(room, 0, i)) for name in GENERATORS
            for room in ("bedroom", "livingroom") for i in range(GENERATOR_ROOMS)]


def _episodes(x: FingerprintInputs):
    from haisor_bench.agents.base import make_env, prepare
    from haisor_bench.agents.episode import run_episode
    from haisor_bench.agents.registry import load_agent
    from haisor_bench.agents.settings import make_agent
    from haisor_bench.env import EnvConfig

    out = []
    for name, settings in EPISODE_AGENTS.items():
        for scene in x.scenes:
            agent = make_agent(load_agent(name), settings, name)
            config = prepare(agent, (scene.room_type,), EnvConfig(manip="kinematic", steps=EPISODE_STEPS))
            env = make_env(agent, scene=scene, library=x.library, config=config)
            episode = run_episode(env, agent, seed=0)
            out.append({"agent": name, "scene": scene.id, "steps": episode.log()})
    return out


def _physics(x: FingerprintInputs):
    from haisor_bench.sim import physics_trials

    scene = next(s for s in x.scenes if s.room_type == "bedroom")
    return physics_trials(scene, x.library)
