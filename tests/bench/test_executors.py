"""Executors: one protocol, the same results on every engine."""

import os
import resource

import pytest
import torch

from haisor_bench.bench.executors import EXECUTORS, ProcessExecutor, SerialExecutor, make_executor
from haisor_bench.errors import InputError


def offset_setup(offset):
    return {"offset": offset, "calls": 0}


def add_offset(state, job):
    state["calls"] += 1
    return job + state["offset"]


def counter(start):
    return {"count": start}


def bump(state, by):
    state["count"] += by
    return state["count"]


def refuse(state, job):
    raise InputError(f"job {job} is bad")


def cannot_start(arg):
    raise InputError("no library here")


def what_was_loaded(state, job):
    import sys

    from haisor_bench.assets import AssetLibrary

    library = AssetLibrary.bundled()
    return {"sapien": "sapien" in sys.modules, "models": len(library._models), "library": len(library.ids),
            "threads": torch.get_num_threads() >= 1}


def tensors(state, count):
    return [torch.zeros(4) for _ in range(count)]


@pytest.mark.parametrize("engine", [SerialExecutor, ProcessExecutor])
def test_actors_keep_their_own_state_and_answer_in_worker_order(engine):
    group = engine().actors(2, counter, 10)
    try:
        assert group.size == 2
        assert group.call(bump, [1, 5]) == [11, 15]
        assert group.call(bump, [1, 1]) == [12, 16]  # the same workers, their state kept
        with pytest.raises(InputError, match="job 0 is bad"):
            group.call(refuse, [0, 1])
        assert group.call(bump, [0, 0]) == [12, 16]  # a failed call leaves the workers serving
    finally:
        group.close()


def test_tensors_a_process_actor_sends_hold_no_file_descriptor():
    """A training keeps every observation its environments' workers send; passed as shared
    memory, each tensor would hold a descriptor open, and a thousand outlive a low limit."""
    group = ProcessExecutor(1).actors(1, counter, 0)
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    low = len(os.listdir("/proc/self/fd")) + 200
    try:
        resource.setrlimit(resource.RLIMIT_NOFILE, (min(low, hard), hard))
        kept = [group.call(tensors, [200])[0] for _ in range(5)]
    finally:
        resource.setrlimit(resource.RLIMIT_NOFILE, (soft, hard))
        group.close()
    assert sum(map(len, kept)) == 1000 and not any(t.is_shared() for batch in kept for t in batch)


def test_process_workers_that_cannot_start_raise_the_setup_error_instead_of_hanging():
    with pytest.raises(InputError, match="no library here"):
        ProcessExecutor(2).actors(2, cannot_start)
    with pytest.raises(InputError, match="no library here"):
        list(ProcessExecutor(2).map(add_offset, range(4), setup=cannot_start))


def test_serial_and_process_give_the_same_results_in_order_or_as_they_finish():
    jobs = list(range(12))
    serial = list(SerialExecutor().map(add_offset, jobs, setup=offset_setup, setup_arg=100))
    assert serial == [j + 100 for j in jobs]
    processes = ProcessExecutor(2)
    assert list(processes.map(add_offset, jobs, setup=offset_setup, setup_arg=100)) == serial
    assert sorted(processes.map(add_offset, jobs, setup=offset_setup, setup_arg=100, ordered=False)) == serial


def test_process_workers_are_forked_from_a_server_that_loaded_what_they_need():
    (loaded,) = ProcessExecutor(2).map(what_was_loaded, [0], setup=offset_setup, setup_arg=0)
    assert loaded["sapien"] and loaded["models"] == loaded["library"] > 0 and loaded["threads"]


def test_the_command_line_backends():
    assert isinstance(make_executor("local", 1), SerialExecutor)
    assert isinstance(make_executor("local", 3), ProcessExecutor) and make_executor("local", 3).workers == 3
    assert set(EXECUTORS) == {"serial", "process", "ray"}
    with pytest.raises(InputError, match="at least 1"):
        make_executor("local", 0)
    with pytest.raises(InputError, match="unknown backend"):
        make_executor("slurm", 2)
    with pytest.raises(InputError, match="needs --backend ray"):
        make_executor("local", 2, address="10.0.0.1:6379")


def test_the_core_never_imports_ray():
    import subprocess
    import sys

    code = ("import sys, haisor_bench.cli, haisor_bench.bench, haisor_bench.env; "
            "print('ray' in sys.modules)")
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True).stdout.strip() == "False"


def test_an_unreachable_ray_address_is_one_line_at_once():
    pytest.importorskip("ray")
    with pytest.raises(InputError, match="no Ray cluster answers there"):
        list(make_executor("ray", 1, address="127.0.0.1:1").map(add_offset, [1], setup=offset_setup, setup_arg=0))


@pytest.mark.slow
def test_ray_actors_give_the_same_results():
    pytest.importorskip("ray")
    jobs = list(range(8))
    ray = make_executor("ray", 2)
    assert list(ray.map(add_offset, jobs, setup=offset_setup, setup_arg=7)) == [j + 7 for j in jobs]
    group = ray.actors(2, counter, 10)
    try:
        assert group.call(bump, [1, 5]) == [11, 15] and group.call(bump, [1, 1]) == [12, 16]
        with pytest.raises(InputError, match="job 0 is bad"):
            group.call(refuse, [0, 1])
    finally:
        group.close()
    with pytest.raises(InputError, match="no library here"):
        ray.actors(1, cannot_start)


def test_the_command_lines_that_start_the_fork_server_before_their_imports():
    from haisor_bench.forkserver import asks_for_local_workers

    assert asks_for_local_workers(["run", "--task", "table1", "--workers", "2"])
    assert asks_for_local_workers(["train", "haisor", "--workers=3", "--room", "bedroom"])
    assert not asks_for_local_workers(["run", "--workers", "2", "--backend", "ray"])
    assert not asks_for_local_workers(["run", "--backend=ray", "--workers=2"])
    assert not asks_for_local_workers(["run", "--workers", "1"])
    assert not asks_for_local_workers(["run", "--agent", "haisor"])
    assert not asks_for_local_workers(["run", "--workers", "two"])  # the parser's to refuse
    assert not asks_for_local_workers(["run", "--workers"])
