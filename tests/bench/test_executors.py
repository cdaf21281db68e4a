"""Executors: one protocol, the same results on every engine."""

import pytest

from haisor_bench.bench.executors import EXECUTORS, ProcessExecutor, SerialExecutor, make_executor
from haisor_bench.errors import InputError


def offset_setup(offset):
    return {"offset": offset, "calls": 0}


def add_offset(state, job):
    state["calls"] += 1
    return job + state["offset"]


def test_serial_and_process_give_the_same_results_in_order_or_as_they_finish():
    jobs = list(range(12))
    serial = list(SerialExecutor().map(add_offset, jobs, setup=offset_setup, setup_arg=100))
    assert serial == [j + 100 for j in jobs]
    processes = ProcessExecutor(2)
    assert list(processes.map(add_offset, jobs, setup=offset_setup, setup_arg=100)) == serial
    assert sorted(processes.map(add_offset, jobs, setup=offset_setup, setup_arg=100, ordered=False)) == serial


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


@pytest.mark.slow
def test_ray_actors_give_the_same_results():
    pytest.importorskip("ray")
    jobs = list(range(8))
    ray_results = list(make_executor("ray", 2).map(add_offset, jobs, setup=offset_setup, setup_arg=7))
    assert ray_results == [j + 7 for j in jobs]
