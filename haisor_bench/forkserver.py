"""The process executor's fork server, started as early as a command line allows.

Workers forked from the fork server start ready because the server has loaded what every
worker needs (``haisor_bench.bench.warm``: modules, library, kernels), which takes
seconds. ``python -m haisor_bench`` starts it before importing its commands when the
command line asks for local workers (``--workers N``, N > 1, without ``--backend ray``),
so that it warms while the command imports and prepares; the process executor starts it
otherwise. Nothing of the project is imported here: that is what takes the seconds.
"""

from __future__ import annotations

import multiprocessing
from multiprocessing import forkserver

WARM = "haisor_bench.bench.warm"  # the module the fork server imports before forking workers


def start() -> None:
    """Start this process's fork server, warming, unless it runs already."""
    multiprocessing.get_context("forkserver").set_forkserver_preload([WARM])
    forkserver.ensure_running()


def asks_for_local_workers(argv: list[str]) -> bool:
    """Whether a command line gives ``--workers`` above 1 on this machine's processes."""
    options: dict[str, str] = {}
    for k, word in enumerate(argv):
        name, eq, value = word.partition("=")
        if name in ("--workers", "--backend"):
            options[name] = value if eq else (argv[k + 1] if k + 1 < len(argv) else "")
    try:
        workers = int(options.get("--workers", "1"))
    except ValueError:
        return False  # the parser says what is wrong with it
    return workers > 1 and options.get("--backend", "local") != "ray"
