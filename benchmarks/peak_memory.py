"""Wall time and peak resident memory of a command and every process it starts.

Samples the resident set of the command's process tree (the run, its fork server and its
workers) every ``--every`` seconds and prints the peak of their sum, each process's peak,
and the wall time; the command's own output goes through unchanged. Pages that forked
workers still share with their fork server count in each, so the sum is an upper bound.
What the README states as a suite's peak memory is measured this way.

    python -m benchmarks.peak_memory [--every 1] -- python -m haisor_bench run --task table1 --workers 2
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time

import psutil


def tree(root: psutil.Process) -> list[psutil.Process]:
    try:
        return [root, *root.children(recursive=True)]
    except psutil.NoSuchProcess:
        return []


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--every", type=float, default=1.0, help="seconds between samples")
    parser.add_argument("command", nargs=argparse.REMAINDER, help="the command, after --")
    args = parser.parse_args()
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        parser.error("give the command to measure after --")
    t0 = time.perf_counter()
    child = subprocess.Popen(command)
    root = psutil.Process(child.pid)
    peak_total, peaks = 0, {}
    while child.poll() is None:
        total = 0
        for proc in tree(root):
            try:
                rss = proc.memory_info().rss
                name = " ".join(proc.cmdline()[:4])[:80]
            except psutil.Error:
                continue
            total += rss
            key = (proc.pid, name)
            peaks[key] = max(peaks.get(key, 0), rss)
        peak_total = max(peak_total, total)
        time.sleep(args.every)
    elapsed = time.perf_counter() - t0
    print(f"exit {child.returncode}; wall {elapsed / 60:.1f} min; peak resident memory of the process tree "
          f"{peak_total / 2**30:.2f} GiB (sampled every {args.every:g} s; shared pages counted in each process)",
          file=sys.stderr)
    for (pid, name), rss in sorted(peaks.items(), key=lambda kv: -kv[1])[:8]:
        print(f"  {rss / 2**20:7.0f} MiB  pid {pid}  {name}", file=sys.stderr)
    sys.exit(child.returncode)


if __name__ == "__main__":
    main()
