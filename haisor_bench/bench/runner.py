"""Running an agent on a task: one episode per scene, results appended as they finish.

A run directory holds ``config.json`` (everything needed to repeat the run),
``results.jsonl`` (one row per scene × agent, the input scene's row included, appended as
each scene finishes), ``report.md`` (the paper's Table 1 layout), ``images/`` (before and
after pictures), ``scenes/`` (the optimised scenes) and ``actions/`` (every step taken).
"""

from __future__ import annotations

import hashlib
import json
import multiprocessing
import os
import platform
import sys
import time
import zlib
from dataclasses import dataclass
from datetime import datetime, timezone
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from tqdm import tqdm

from haisor_bench import __version__
from haisor_bench.agents import agent_name, load_agent
from haisor_bench.assets import AssetLibrary
from haisor_bench.bench.report import write_report
from haisor_bench.bench.tasks import Task
from haisor_bench.env import EnvConfig, SceneOptEnv
from haisor_bench.errors import InputError
from haisor_bench.generators import make_source
from haisor_bench.metrics import Rationality, compute_metrics, native_bfloat16
from haisor_bench.metrics.rationality import file_sha256
from haisor_bench.raster import render_scenes
from haisor_bench.scene import save_scene
from haisor_bench.scene.io import write_text_atomic

METRIC_FIELDS = ("accuracy", "collision", "n_wall", "n_obj", "free_space", "movable_manipulation",
                 "n_movable")


@dataclass(frozen=True)
class RunSpec:
    task: Task
    agent: str
    out: Path
    assets: str | None = None
    images: bool = True
    checkpoints: str | None = None  # folder of the rationality checkpoints (default: shipped)


def episode_seed(task_seed: int, room: str, index: int) -> int:
    """The seed of one scene's episode, the same whichever worker runs it."""
    return zlib.crc32(f"{task_seed}/{room}/{index}".encode())


class _Context:
    """What a worker builds once: the library, the scene source and the agent class."""

    def __init__(self, spec: RunSpec):
        self.spec = spec
        self.library = AssetLibrary(spec.assets)
        self.source = make_source(spec.task.generator, self.library)
        self.agent_cls = load_agent(spec.agent)
        self.agent_name = agent_name(self.agent_cls, spec.agent)
        folder = Path(spec.checkpoints) if spec.checkpoints else None
        self.reward_rationality = Rationality("A", folder, bfloat16=native_bfloat16())  # the reward (Eq. 5)
        self.accuracy = Rationality("B", folder)  # the metric: never the model the agent was rewarded by
        for room in spec.task.rooms:  # a missing checkpoint stops the run before it starts
            self.accuracy.regressor(room)
            if spec.task.reward.rationality:
                self.reward_rationality.regressor(room)

    def checkpoints(self) -> dict[str, str]:
        """SHA-256 of every checkpoint the run uses, by file name."""
        used = [self.accuracy] + ([self.reward_rationality] if self.spec.task.reward.rationality else [])
        return {path.name: file_sha256(path) for r in used for path in r.paths(self.spec.task.rooms).values()}


_WORKER: _Context | None = None  # one per worker process, set by its initializer


def _init_worker(spec: RunSpec) -> None:
    global _WORKER
    _WORKER = _Context(spec)


def _job(job: tuple[str, int]) -> list[dict]:
    return run_scene(_WORKER, *job)


def run_scene(ctx: _Context, room: str, index: int) -> list[dict]:
    """Evaluate one scene, let the agent optimise it, evaluate the result; write the
    pictures, the optimised scene and the action log; return the two result rows."""
    task = ctx.spec.task
    seed = episode_seed(task.seed, room, index)
    scene = ctx.source.scene(room, task.seed, index)

    def evaluate(s):
        return compute_metrics(s, manip=task.manip, free_space_sampling=task.free_space_sampling,
                               seed=seed, library=ctx.library, rationality=ctx.accuracy)

    before = evaluate(scene)
    env = SceneOptEnv(scene=scene, library=ctx.library,
                      config=EnvConfig(max_steps=task.steps, manipulation=task.manip,
                                       free_space_sampling=task.free_space_sampling),
                      reward=task.reward, rationality=ctx.reward_rationality)
    env.reset(seed=seed)
    agent = ctx.agent_cls()
    t0 = time.perf_counter()
    agent.reset(env, seed)
    log, total, stopped, illegal = [], 0.0, False, 0
    while True:
        action = int(agent.act(env))
        _, reward, terminated, truncated, info = env.step(action)
        total += reward
        illegal += info["illegal"]
        log.append({"step": env.steps, "action": action, "reward": reward,
                    "collision": info["collision"], "free_space": info["free_space"],
                    "illegal": info["illegal"]})
        if terminated or truncated:
            stopped = terminated
            break
    elapsed = time.perf_counter() - t0
    after_scene = env.scene
    after = evaluate(after_scene)
    out = ctx.spec.out
    save_scene(after_scene, out / "scenes" / f"{scene.id}.json")
    write_text_atomic(out / "actions" / f"{scene.id}.json", json.dumps(log) + "\n")
    if ctx.spec.images:
        render_scenes([scene, after_scene], ctx.library.parts, out / "images" / f"{scene.id}.png",
                      titles=[f"input · collision {before['collision']}",
                              f"{ctx.agent_name} · collision {after['collision']}"])
    common = {"task": task.name, "generator": task.generator, "room_type": room, "scene_index": index,
              "scene_id": scene.id, "seed": seed, "manip": task.manip}
    moves = len(log) - (1 if stopped else 0)
    return [
        {**common, "agent": "input", **{k: before[k] for k in METRIC_FIELDS}, "steps": 0,
         "wall_time_s": 0.0},
        {**common, "agent": ctx.agent_name, **{k: after[k] for k in METRIC_FIELDS}, "steps": moves,
         "illegal_actions": illegal, "return": total, "wall_time_s": elapsed},
    ]


def run_benchmark(spec: RunSpec, workers: int = 1, backend: str = "local", resume: bool = False,
                  show_progress: bool = True, command: list[str] | None = None) -> Path:
    """Run ``spec`` and return the run directory."""
    out = spec.out
    results = out / "results.jsonl"
    ctx = _Context(spec)  # fails here, with one message, on a bad agent, generator or library
    config = _config(spec, ctx, command)
    done: set[tuple[str, int]] = set()
    if results.exists() and results.stat().st_size:
        if not resume:
            raise InputError(f"{out}: holds results of a run already; --resume continues it, "
                             "or choose another --out")
        previous = json.loads((out / "config.json").read_text(encoding="utf-8"))
        if previous.get("task") != config["task"] or previous.get("agent") != config["agent"]:
            raise InputError(f"{out}: --resume with another task or agent than the run there")
        rows = _read_rows(results)
        done = {(r["room_type"], r["scene_index"]) for r in rows if r["agent"] != "input"}
        # Keep complete scenes only: a kill may have cut the last line or a scene's rows.
        kept = [r for r in rows if (r["room_type"], r["scene_index"]) in done]
        write_text_atomic(results, "".join(json.dumps(r) + "\n" for r in kept))
    out.mkdir(parents=True, exist_ok=True)
    if not done:
        write_text_atomic(out / "config.json", json.dumps(config, indent=2) + "\n")
    jobs = [(room, i) for room in spec.task.rooms for i in range(spec.task.scenes) if (room, i) not in done]
    bar = tqdm(total=len(jobs), unit="scene", desc=f"{spec.agent} on {spec.task.name}",
               disable=not show_progress, file=sys.stderr, dynamic_ncols=True)
    with open(results, "a", encoding="utf-8") as fh:
        for rows in _execute(ctx, jobs, workers, backend):
            for row in rows:
                fh.write(json.dumps(row) + "\n")
            fh.flush()
            os.fsync(fh.fileno())
            bar.update(1)
    bar.close()
    write_report(_read_rows(results), out / "report.md", title=f"{spec.agent} on {spec.task.name}")
    return out


def _execute(ctx: _Context, jobs, workers: int, backend: str):
    spec = ctx.spec
    if backend not in ("local", "ray"):
        raise InputError(f"unknown backend {backend!r} (local or ray)")
    if backend == "local" and workers <= 1:
        for job in jobs:
            yield run_scene(ctx, *job)
        return
    if backend == "ray":
        try:
            from ray.util.multiprocessing import Pool
        except ImportError:
            raise InputError("--backend ray needs ray installed (pip install 'ray[default]'); "
                             "--backend local runs on this machine") from None
        pool = Pool(processes=workers, initializer=_init_worker, initargs=(spec,))
    else:
        # Fresh interpreters: no state shared with the parent (and none of its threads).
        pool = multiprocessing.get_context("spawn").Pool(workers, _init_worker, (spec,))
    try:
        yield from pool.imap_unordered(_job, jobs)
    finally:
        pool.terminate()
        pool.join()


def _read_rows(path: Path) -> list[dict]:
    rows = []
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.strip():
            try:
                rows.append(json.loads(line))
            except json.JSONDecodeError:
                break  # a line cut short by a killed run
    return rows


def _config(spec: RunSpec, ctx: _Context, command) -> dict:
    library = ctx.library
    return {
        "task": spec.task.to_dict(),
        "agent": spec.agent,
        "assets": str(library.directory),
        "asset_library_sha256": library_fingerprint(library.directory),
        "command": command or [],
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "versions": _versions(),
        "checkpoints": ctx.checkpoints(),
    }


def library_fingerprint(directory: Path) -> str:
    """SHA-256 of every model's URDF and annotation files."""
    digest = hashlib.sha256()
    for path in sorted(directory.glob("*/*")):
        if path.suffix in (".urdf", ".json", ".txt"):
            digest.update(str(path.relative_to(directory)).encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()


def _versions() -> dict:
    out = {"haisor_bench": __version__, "python": platform.python_version()}
    for package in ("numpy", "torch", "sapien", "mani-skill", "gymnasium", "torch-geometric", "numba"):
        try:
            out[package] = version(package)
        except PackageNotFoundError:
            out[package] = None
    return out
