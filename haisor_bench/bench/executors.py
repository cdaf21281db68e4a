"""Executors: where independent jobs run. One protocol, three engines.

An executor maps ``fn(state, job)`` over jobs. ``state`` is what a worker builds once with
``setup(setup_arg)`` (the asset library, a scene source, loaded checkpoints, SAPIEN) and
keeps for all its jobs. ``setup``, ``fn`` and their arguments must be importable
module-level objects (they travel to other processes by reference).

- ``serial``: in this process, in order.
- ``process``: ``workers`` fresh interpreters on this machine (spawned: no state or threads
  shared with the parent).
- ``ray``: one long-lived actor per worker on a Ray cluster (``address``; a local instance
  without one). Ray is an optional extra (``pip install -e '.[ray]'``), imported only here
  and only when this engine is made.

The benchmark runner and the trainings that make data in parallel take an executor; the
results of a job never depend on which executor ran it.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Iterable, Iterator
from typing import Any, Protocol

from haisor_bench.errors import InputError
from haisor_bench.registry import Registry

Setup = Callable[[Any], Any]
Job = Callable[[Any, Any], Any]


class Executor(Protocol):
    workers: int

    def map(self, fn: Job, jobs: Iterable, setup: Setup, setup_arg: Any = None,
            ordered: bool = True) -> Iterator:
        """``fn(state, job)`` for every job, ``state = setup(setup_arg)`` once per worker;
        results in job order, or as they finish when ``ordered`` is false."""
        ...


class SerialExecutor:
    """Every job in this process, one after another."""

    workers = 1

    def __init__(self, workers: int = 1, address: str | None = None):
        if address is not None:
            raise InputError("the serial executor runs here: an address needs --backend ray")

    def map(self, fn: Job, jobs: Iterable, setup: Setup, setup_arg: Any = None, ordered: bool = True) -> Iterator:
        state = setup(setup_arg)
        for job in jobs:
            yield fn(state, job)


_STATE: dict[str, Any] = {}  # the worker state of a process executor's worker process


def _init_process(setup: Setup, setup_arg: Any) -> None:
    _STATE["state"] = setup(setup_arg)


def _run_in_process(call: tuple[Job, Any]) -> Any:
    fn, job = call
    return fn(_STATE["state"], job)


class ProcessExecutor:
    """``workers`` spawned processes on this machine."""

    def __init__(self, workers: int = 2, address: str | None = None):
        if address is not None:
            raise InputError("the process executor runs on this machine: an address needs --backend ray")
        self.workers = workers

    def map(self, fn: Job, jobs: Iterable, setup: Setup, setup_arg: Any = None, ordered: bool = True) -> Iterator:
        pool = multiprocessing.get_context("spawn").Pool(self.workers, _init_process, (setup, setup_arg))
        try:
            calls = ((fn, job) for job in jobs)
            yield from (pool.imap if ordered else pool.imap_unordered)(_run_in_process, calls)
        finally:
            pool.terminate()
            pool.join()


class RayExecutor:
    """One actor per worker on a Ray cluster; a local Ray instance when ``address`` is
    None."""

    def __init__(self, workers: int = 2, address: str | None = None):
        try:
            import ray
        except ImportError:
            raise InputError("--backend ray needs Ray: pip install -e '.[ray]'") from None
        self._ray = ray
        self.workers = workers
        self.address = address

    def map(self, fn: Job, jobs: Iterable, setup: Setup, setup_arg: Any = None, ordered: bool = True) -> Iterator:
        ray = self._ray
        if not ray.is_initialized():
            ray.init(address=self.address, include_dashboard=False, log_to_driver=False)
        worker = ray.remote(num_cpus=1)(_RayWorker)
        actors = [worker.remote(setup, setup_arg) for _ in range(self.workers)]
        pool = ray.util.ActorPool(actors)
        submit = (lambda actor, job: actor.run.remote(fn, job))
        try:
            yield from (pool.map if ordered else pool.map_unordered)(submit, list(jobs))
        finally:
            for actor in actors:
                ray.kill(actor)


class _RayWorker:
    def __init__(self, setup: Setup, setup_arg: Any):
        self.state = setup(setup_arg)

    def run(self, fn: Job, job: Any) -> Any:
        return fn(self.state, job)


EXECUTORS: Registry[type] = Registry("executor")
EXECUTORS.add("serial", SerialExecutor)
EXECUTORS.add("process", ProcessExecutor)
EXECUTORS.add("ray", RayExecutor)

BACKENDS = ("local", "ray")


def make_executor(backend: str = "local", workers: int = 1, address: str | None = None) -> Executor:
    """The executor of a command line's ``--backend`` and ``--workers``: ``local`` is
    serial for one worker and processes for more; ``ray`` is Ray actors."""
    if workers < 1:
        raise InputError(f"--workers must be at least 1, not {workers}")
    if backend == "local":
        name = "serial" if workers == 1 else "process"
    elif backend in EXECUTORS:
        name = backend
    else:
        raise InputError(f"unknown backend {backend!r} (one of {', '.join(BACKENDS)})")
    return EXECUTORS.get(name)(workers, address)
