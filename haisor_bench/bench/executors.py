"""Executors: where independent jobs run. One protocol, three engines.

An executor maps ``fn(state, job)`` over jobs. ``state`` is what a worker builds once with
``setup(setup_arg)`` (the asset library, a scene source, loaded checkpoints, SAPIEN) and
keeps for all its jobs. ``setup``, ``fn`` and their arguments must be importable
module-level objects (they travel to other processes by reference).

For work that must return to the same worker, ``actors(n, setup, setup_arg)`` gives ``n``
addressed workers (``haisor_bench.actors``).

- ``serial``: in this process, in order.
- ``process``: ``workers`` processes on this machine, forked from a fork server that has
  loaded what every benchmark worker needs (``haisor_bench.bench.warm``), so that they
  start ready (``haisor_bench.forkserver``: a command line with local workers starts it
  before anything else); no state or threads are shared with the parent. Actors are spawned.
- ``ray``: one long-lived actor per worker on a Ray cluster (``address``; a local instance
  without one). Ray is an optional extra (``pip install -c constraints.txt -e '.[ray]'``), imported only here
  and only when this engine is made.

The benchmark runner and the trainings that make data in parallel take an executor; the
results of a job never depend on which executor ran it.
"""

from __future__ import annotations

import multiprocessing
import pickle
import socket
import sys
from collections.abc import Callable, Iterable, Iterator
from typing import Any, Protocol

from haisor_bench import forkserver
from haisor_bench.actors import ActorGroup, Job, LocalActors, Setup
from haisor_bench.errors import InputError
from haisor_bench.registry import Registry

Log = Callable[[str], None]


class Executor(Protocol):
    workers: int

    def map(self, fn: Job, jobs: Iterable, setup: Setup, setup_arg: Any = None,
            ordered: bool = True, log: Log | None = None) -> Iterator:
        """``fn(state, job)`` for every job, ``state = setup(setup_arg)`` once per worker;
        results in job order, or as they finish when ``ordered`` is false. ``log`` hears of
        what the caller should know and need not act on (a lost worker's jobs run again)."""
        ...

    def actors(self, n: int, setup: Setup, setup_arg: Any = None) -> ActorGroup:
        """``n`` long-lived workers, each with its own ``setup(setup_arg)``."""
        ...


class SerialExecutor:
    """Every job in this process, one after another."""

    workers = 1

    def __init__(self, workers: int = 1, address: str | None = None):
        if address is not None:
            raise InputError("the serial executor runs here: an address needs --backend ray")

    def map(self, fn: Job, jobs: Iterable, setup: Setup, setup_arg: Any = None, ordered: bool = True,
            log: Log | None = None) -> Iterator:
        state = setup(setup_arg)
        for job in jobs:
            yield fn(state, job)

    def actors(self, n: int, setup: Setup, setup_arg: Any = None) -> ActorGroup:
        return LocalActors(n, setup, setup_arg)


_STATE: dict[str, Any] = {}  # the worker state of a process executor's worker process


def _init_process(setup: Setup, setup_arg: Any) -> None:
    # A pool replaces a worker whose initializer raises, forever: keep the error and raise
    # it from the first job instead, in the caller.
    try:
        _STATE["state"] = setup(setup_arg)
    except Exception as exc:  # noqa: BLE001
        _STATE["error"] = exc


def _run_in_process(call: tuple[Job, Any]) -> Any:
    if "error" in _STATE:
        raise _STATE["error"]
    fn, job = call
    return fn(_STATE["state"], job)


def _send(connection, message: Any) -> None:
    """Plain pickle, not the pipe's own: with torch imported, that one passes every tensor
    as a shared-memory file descriptor, which stays open as long as the tensor lives, and a
    replay buffer of received observations runs out of descriptors."""
    connection.send_bytes(pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL))


def _recv(connection) -> Any:
    return pickle.loads(connection.recv_bytes())


def _actor_process(connection, setup: Setup, setup_arg: Any) -> None:
    """A process actor's loop: build the state, then answer ``(fn, arg)`` calls until
    ``None``. An exception travels back and is raised in the caller."""
    try:
        state = setup(setup_arg)
        _send(connection, ("ok", None))
    except BaseException as exc:  # noqa: BLE001 - reported to the caller
        _send(connection, ("error", exc))
        return
    while (message := _recv(connection)) is not None:
        fn, arg = message
        try:
            _send(connection, ("ok", fn(state, arg)))
        except BaseException as exc:  # noqa: BLE001
            _send(connection, ("error", exc))


class _ProcessActors:
    """Actors as spawned processes, one pipe each."""

    def __init__(self, n: int, setup: Setup, setup_arg: Any):
        context = multiprocessing.get_context("spawn")
        self.size, self.connections, self.processes = n, [], []
        for _ in range(n):
            parent, child = context.Pipe()
            process = context.Process(target=_actor_process, args=(child, setup, setup_arg), daemon=True)
            process.start()
            child.close()
            self.connections.append(parent)
            self.processes.append(process)
        try:
            self._gather()
        except BaseException:
            self.close()
            raise

    def call(self, fn: Job, args: list) -> list:
        for connection, arg in zip(self.connections, args):
            _send(connection, (fn, arg))
        return self._gather()

    def _gather(self) -> list:
        replies = [_recv(connection) for connection in self.connections]  # all, so no reply is left behind
        for status, value in replies:
            if status == "error":
                raise value
        return [value for _, value in replies]

    def close(self) -> None:
        for connection in self.connections:
            try:
                _send(connection, None)
            except OSError:
                pass  # the process has gone already
        for process in self.processes:
            process.join(timeout=10)
            if process.is_alive():
                process.terminate()
        self.connections, self.processes = [], []


class ProcessExecutor:
    """``workers`` processes on this machine, forked from a warmed fork server (started
    here, so that it warms while the caller prepares its run)."""

    def __init__(self, workers: int = 2, address: str | None = None):
        if address is not None:
            raise InputError("the process executor runs on this machine: an address needs --backend ray")
        self.workers = workers
        self._context = multiprocessing.get_context("forkserver")
        forkserver.start()  # a no-op when the command line started it

    def map(self, fn: Job, jobs: Iterable, setup: Setup, setup_arg: Any = None, ordered: bool = True,
            log: Log | None = None) -> Iterator:
        pool = self._context.Pool(self.workers, _init_process, (setup, setup_arg))
        try:
            calls = ((fn, job) for job in jobs)
            yield from (pool.imap if ordered else pool.imap_unordered)(_run_in_process, calls)
        finally:
            pool.terminate()
            pool.join()

    def actors(self, n: int, setup: Setup, setup_arg: Any = None) -> ActorGroup:
        return _ProcessActors(n, setup, setup_arg)


class RayExecutor:
    """One actor per worker on a Ray cluster; a local Ray instance when ``address`` is
    None."""

    def __init__(self, workers: int = 2, address: str | None = None):
        try:
            import ray
        except ImportError:
            raise InputError("--backend ray needs Ray: pip install -c constraints.txt -e '.[ray]'") from None
        self._ray = ray
        self.workers = workers
        self.address = address

    def _connect(self):
        """Ray, connected to the cluster (a local instance without an address); the
        worker actor class."""
        ray = self._ray
        if not ray.is_initialized():
            if self.address is not None:
                _check_reachable(self.address)
            try:
                ray.init(address=self.address, include_dashboard=False, log_to_driver=False)
            except ConnectionError as exc:
                raise InputError(f"--address {self.address}: no Ray cluster there ({exc})") from None
        return ray.remote(num_cpus=1)(_RayWorker)

    def _start(self, n: int, setup: Setup, setup_arg: Any) -> list:
        ray = self._ray
        worker = self._connect()
        actors = [worker.remote(setup, setup_arg) for _ in range(n)]
        try:
            ray.get([actor.ready.remote() for actor in actors])  # a failing setup raises here, once
        except ray.exceptions.RayTaskError as exc:
            self._stop(actors)
            raise exc.as_instanceof_cause() from None
        return actors

    def _stop(self, actors: list) -> None:
        for actor in actors:
            self._ray.kill(actor)

    def map(self, fn: Job, jobs: Iterable, setup: Setup, setup_arg: Any = None, ordered: bool = True,
            log: Log | None = None) -> Iterator:
        """As the protocol says. Workers take jobs as soon as each is ready (a cluster with
        room for fewer runs on fewer); a worker that is lost (its node killed or gone)
        takes no more, its job in flight runs again on another (``log`` says which), and a
        new worker is asked for in its place, joining once the cluster has room for it."""
        ray = self._ray
        lost = tuple(getattr(ray.exceptions, name) for name in ("RayActorError", "ActorUnavailableError",
                                                                "WorkerCrashedError", "NodeDiedError")
                     if hasattr(ray.exceptions, name))
        worker = self._connect()
        actors = [worker.remote(setup, setup_arg) for _ in range(self.workers)]
        todo = list(enumerate(jobs))[::-1]  # popped from the end: in order
        idle, running, joining = [], {}, {actor.ready.remote(): actor for actor in actors}
        finished, next_index = {}, 0
        try:
            while todo or running:  # (joining workers are waited for only while there is work)
                while idle and todo:
                    actor = idle.pop()
                    index, job = todo.pop()
                    running[actor.run.remote(fn, job)] = (actor, index, job)
                if not running and not joining:
                    raise RuntimeError("every Ray worker was lost; the jobs left did not run")
                (ref,), _ = ray.wait(list(running) + list(joining), num_returns=1)
                if ref in joining:
                    actor = joining.pop(ref)
                    try:
                        ray.get(ref)
                        idle.append(actor)
                    except ray.exceptions.RayTaskError as exc:  # its setup failed: the run's inputs are bad
                        raise exc.as_instanceof_cause() from None
                    except lost:
                        pass
                    continue
                actor, index, job = running.pop(ref)
                try:
                    value = ray.get(ref)
                except self._ray.exceptions.RayTaskError as exc:
                    raise exc.as_instanceof_cause() from None
                except lost as exc:
                    (log or _warn)(f"job {job!r} was running on a Ray worker that was lost "
                                   f"({type(exc).__name__}); it runs again on another")
                    todo.append((index, job))
                    replacement = worker.remote(setup, setup_arg)
                    actors.append(replacement)
                    joining[replacement.ready.remote()] = replacement
                    continue
                idle.append(actor)
                if not ordered:
                    yield value
                    continue
                finished[index] = value
                while next_index in finished:
                    yield finished.pop(next_index)
                    next_index += 1
        finally:
            self._stop(actors)

    def actors(self, n: int, setup: Setup, setup_arg: Any = None) -> ActorGroup:
        return _RayActors(self, self._start(n, setup, setup_arg))


def _warn(line: str) -> None:
    print(f"warning: {line}", file=sys.stderr)


def _check_reachable(address: str, timeout: float = 10.0) -> None:
    """Ray waits minutes for a cluster that is not there (its retries); say so at once."""
    if address in ("auto", "local"):
        return
    host, _, port = address.removeprefix("ray://").rpartition(":")
    try:
        with socket.create_connection((host or "127.0.0.1", int(port)), timeout=timeout):
            pass
    except (OSError, ValueError) as exc:
        raise InputError(f"--address {address}: no Ray cluster answers there ({exc})") from None


class _RayWorker:
    def __init__(self, setup: Setup, setup_arg: Any):
        # An actor whose constructor raises dies with Ray's own error; keep the setup's error
        # and raise it from ``ready``, where it reaches the caller as itself.
        self.error = None
        try:
            self.state = setup(setup_arg)
        except Exception as exc:  # noqa: BLE001
            self.error = exc

    def ready(self) -> bool:
        if self.error is not None:
            raise self.error
        return True

    def run(self, fn: Job, job: Any) -> Any:
        return fn(self.state, job)


class _RayActors:
    def __init__(self, executor: RayExecutor, actors: list):
        self.executor, self.handles, self.size = executor, actors, len(actors)

    def call(self, fn: Job, args: list) -> list:
        ray = self.executor._ray
        refs = [actor.run.remote(fn, arg) for actor, arg in zip(self.handles, args)]
        # All replies first, then the first error in worker order, as the process actors do:
        # ray.get of the list raises whichever error arrives first.
        ray.wait(refs, num_returns=len(refs))
        results = []
        for ref in refs:
            try:
                results.append(ray.get(ref))
            except ray.exceptions.RayTaskError as exc:
                raise exc.as_instanceof_cause() from None
        return results

    def close(self) -> None:
        self.executor._stop(self.handles)
        self.handles = []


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
