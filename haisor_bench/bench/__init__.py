"""Benchmark runs: tasks, the runner, results and reports."""

from haisor_bench.bench.report import summarize, table1, write_report
from haisor_bench.bench.runner import RunSpec, episode_seed, run_benchmark
from haisor_bench.bench.tasks import Task, available_tasks, load_task, override, task_from_dict

__all__ = ["RunSpec", "Task", "available_tasks", "episode_seed", "load_task", "override", "run_benchmark",
           "summarize", "table1", "task_from_dict", "write_report"]
