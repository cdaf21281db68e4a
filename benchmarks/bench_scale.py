"""Throughput of the benchmark runner from 1 to N workers, on local processes and on Ray,
and how soon a worker is ready.

Every configuration runs the same suite into a fresh run directory: the heuristic on
ATISS bedrooms, scored with the SAPIEN humanoid (the reference fidelity), no pictures.
Scenes per minute count the whole run, the workers' start-up (library, checkpoints,
SAPIEN) included; the start of a Ray cluster is timed apart, as a cluster is started once
for many runs. Every configuration's rows must equal the one-worker run's (wall times
aside), as the runner promises. Each worker computes with one thread
(``OMP_NUM_THREADS=1``, as Ray gives its one-CPU actors), so N workers ask for N cores.

Ray runs twice: on a local instance, and on clusters of 1, 2 and 3 worker nodes started
as separate ``ray start`` processes on the loopback address (``ray_cluster.py``; on one
machine the nodes share its cores, so more nodes than cores cannot go faster).

Ready: the seconds from a process pool's start until each worker has built its run
context (library, scene source, agent, regressors), each in a fresh interpreter: in a
command's first pool made at once (the fork server warms first: modules, library,
kernels), in a first pool made as ``python -m haisor_bench run --workers N`` makes it (the
fork server started before the command's imports, so that it warms while the command imports
and builds its own run context), and in a command's second pool.

    python -m benchmarks.bench_scale [--workers 2] [--scenes 24] [--nodes 3] [--no-ray] [--ready-only]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before torch loads, here and in the spawned workers

from haisor_bench import forkserver  # noqa: E402

if __name__ == "__main__" and "--as-run" in sys.argv:
    forkserver.start()  # before the imports below, as `python -m haisor_bench` does for a command with workers

from haisor_bench.bench import RunSpec, Task, make_executor, run_benchmark  # noqa: E402
from haisor_bench.bench.runner import RunContext  # noqa: E402
from haisor_bench.env import EnvConfig  # noqa: E402

VOLATILE = ("wall_time_s",)


def rows(run_dir: Path) -> list[dict]:
    out = [json.loads(line) for line in (run_dir / "results.jsonl").read_text().splitlines()]
    for row in out:
        for key in VOLATILE:
            row.pop(key, None)
    return sorted(out, key=lambda r: (r["scene_index"], r["agent"]))


def first_difference(reference: list[dict], got: list[dict]) -> str:
    for want, row in zip(reference, got):
        for key in sorted(set(want) | set(row)):
            if want.get(key) != row.get(key):
                return f"scene {row['scene_index']} {row['agent']} {key}: {want.get(key)!r} vs {row.get(key)!r}"
    return f"{len(reference)} rows vs {len(got)}"


def timed_run(task: Task, backend: str, workers: int, out: Path) -> float:
    executor = make_executor(backend, workers)
    t0 = time.perf_counter()
    run_benchmark(RunSpec(task=task, agent="heuristic", out=out, images=False), executor, show_progress=False)
    return time.perf_counter() - t0


def ready_setup(arg) -> float:
    """A worker's run context, built as the runner builds it; the seconds since ``start``."""
    spec, start = arg
    RunContext(spec)
    return time.time() - start


def ready_after(state: float, job: int) -> float:
    return state


def ready_times(task: Task, workers: int, out: Path, as_run: bool) -> list[list[float]]:
    """Seconds to ready of each worker of a process pool, for two pools in a row; with
    ``as_run``, the driver first builds its run context, as ``run_benchmark`` does (and
    its fork server was started before its imports: see the module's top)."""
    executor = make_executor("local", workers)
    spec = RunSpec(task=task, agent="heuristic", out=out, images=False)
    if as_run:
        RunContext(spec)
    return [sorted(set(executor.map(ready_after, range(4 * workers), ready_setup, (spec, time.time()))))
            for _ in range(2)]


def cold_ready_times(workers: int, as_run: bool) -> list[list[float]]:
    """``ready_times`` in a fresh interpreter: its fork server starts cold."""
    command = [sys.executable, "-m", "benchmarks.bench_scale", "--ready-in-this-process", "--workers", str(workers)]
    done = subprocess.run(command + ["--as-run"] * as_run, capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def ray_on_nodes(task: Task, nodes: int, out: Path) -> tuple[float, float]:
    """(cluster start, run) seconds of the task on a loopback cluster of ``nodes`` worker nodes."""
    import ray

    from benchmarks.ray_cluster import loopback_cluster

    t0 = time.perf_counter()
    with loopback_cluster(nodes) as (address, _, env):
        started = time.perf_counter() - t0
        saved = dict(os.environ)
        os.environ.update(env)  # the driver joins with the cluster's token
        try:
            executor = make_executor("ray", nodes, address)
            t1 = time.perf_counter()
            run_benchmark(RunSpec(task=task, agent="heuristic", out=out, images=False), executor, show_progress=False)
            return started, time.perf_counter() - t1
        finally:
            ray.shutdown()
            os.environ.clear()
            os.environ.update(saved)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 2, help="the largest worker count")
    parser.add_argument("--scenes", type=int, default=24, help="ATISS bedrooms per configuration")
    parser.add_argument("--nodes", type=int, default=3, help="the most Ray worker nodes on loopback")
    parser.add_argument("--no-ray", action="store_true", help="local processes only")
    parser.add_argument("--ready-only", action="store_true", help="only how soon workers are ready")
    parser.add_argument("--ready-in-this-process", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--as-run", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    task = Task(name="scale", generator="atiss", rooms=("bedroom",), scenes=args.scenes,
                env=EnvConfig(manip="physics"))
    if args.ready_in_this_process:
        with tempfile.TemporaryDirectory() as tmp:
            print(json.dumps(ready_times(task, args.workers, Path(tmp) / "ready", args.as_run)))
        return
    (first, second), (as_run, _) = (cold_ready_times(args.workers, prepared) for prepared in (False, True))
    print(f"workers ready: {', '.join(f'{t:.2f}' for t in first)} s after a command's first pool starts at once "
          f"(its fork server warming), {', '.join(f'{t:.2f}' for t in as_run)} s after the first pool of a command "
          f"made as `run --workers N` makes it, {', '.join(f'{t:.2f}' for t in second)} s in its next "
          "(target <= 3 s)", flush=True)
    if args.ready_only:
        return
    backends = ["local"]
    if not args.no_ray:
        import ray

        t0 = time.perf_counter()
        ray.init(include_dashboard=False, log_to_driver=False)
        print(f"local Ray instance started in {time.perf_counter() - t0:.1f} s")
        backends.append("ray")
    print(f"{args.scenes} ATISS bedrooms, heuristic, physics manipulation; {os.cpu_count()} cores, "
          f"{platform.processor() or platform.machine()}")
    print("the local process pools below start from a warm fork server, as every run of a suite after its first "
          "does")
    print(f"{'backend':8} {'workers':>7} {'seconds':>8} {'scenes/min':>10} {'speed-up':>8}  rows")
    with tempfile.TemporaryDirectory() as tmp:
        ready_times(task, args.workers, Path(tmp) / "ready", as_run=False)  # warms this process's fork server
        reference, serial_time = None, None
        for backend in backends:
            for workers in range(1, args.workers + 1):
                out = Path(tmp) / f"{backend}-{workers}"
                seconds = timed_run(task, backend, workers, out)
                got = rows(out)
                reference = reference or got
                serial_time = serial_time or seconds
                same = "equal" if got == reference else f"DIFFERENT: {first_difference(reference, got)}"
                print(f"{backend:8} {workers:>7} {seconds:>8.1f} {60 * args.scenes / seconds:>10.2f} "
                      f"{serial_time / seconds:>7.2f}×  {same}")
        if not args.no_ray:
            import ray

            ray.shutdown()  # the nodes' driver joins each cluster afresh
            for nodes in range(1, args.nodes + 1):
                out = Path(tmp) / f"nodes-{nodes}"
                started, seconds = ray_on_nodes(task, nodes, out)
                got = rows(out)
                same = "equal" if got == reference else f"DIFFERENT: {first_difference(reference, got)}"
                print(f"{'nodes':8} {nodes:>7} {seconds:>8.1f} {60 * args.scenes / seconds:>10.2f} "
                      f"{serial_time / seconds:>7.2f}×  {same}   (cluster started in {started:.0f} s)")


if __name__ == "__main__":
    main()
