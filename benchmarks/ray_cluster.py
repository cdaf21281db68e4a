"""A Ray cluster of separate node processes on the loopback address, as ``ray start``
makes one on real machines: a head without CPUs (the driver's node) and worker nodes of
one CPU each, every node in its own session so that killing its group kills the node.
Used by ``bench_scale`` (1, 2 and 3 nodes) and the node-loss test."""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import tempfile
import time
from contextlib import contextmanager


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _node(args: list[str], env: dict) -> subprocess.Popen:
    return subprocess.Popen([shutil.which("ray"), "start", "--block", "--disable-usage-stats",
                             "--node-ip-address", "127.0.0.1", *args], env=env, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def _alive_nodes(address: str, env: dict) -> int:
    out = subprocess.run([shutil.which("ray"), "status", "--address", address], env=env, capture_output=True,
                         text=True)
    return out.stdout.count("node_") if out.returncode == 0 else 0


@contextmanager
def loopback_cluster(workers: int, timeout: float = 300.0):
    """Yields ``(address, nodes, env)``: the head's address, the worker nodes' processes
    (``kill(node)`` takes one down) and the environment to run drivers in (it holds the
    cluster's token)."""
    folder = tempfile.mkdtemp(prefix="ray-", dir="/tmp")  # short: Ray's socket paths must fit 107 bytes
    # Ray 2.61 authenticates every node and driver by one token: the user's (a driver in this
    # process keeps the token it read first).
    token = subprocess.run([shutil.which("ray"), "get-auth-token", "--generate"], capture_output=True, text=True,
                           check=True).stdout.strip().splitlines()[-1]
    env = {**os.environ, "RAY_TMPDIR": folder, "OMP_NUM_THREADS": "1", "RAY_AUTH_MODE": "token",
           "RAY_AUTH_TOKEN": token}
    address = f"127.0.0.1:{free_port()}"
    head = _node(["--head", "--port", address.rpartition(":")[2], "--num-cpus", "0",
                  "--include-dashboard", "false"], env)
    nodes = []
    try:
        deadline = time.monotonic() + timeout
        while _alive_nodes(address, env) < 1:
            if time.monotonic() > deadline or head.poll() is not None:
                raise RuntimeError(f"the Ray head at {address} did not start")
            time.sleep(1.0)
        for k in range(workers):  # one at a time: nodes starting together on one host race for ports
            nodes.append(_node(["--address", address, "--num-cpus", "1"], env))
            while _alive_nodes(address, env) < k + 2:
                if time.monotonic() > deadline or nodes[-1].poll() is not None:
                    raise RuntimeError(f"Ray worker node {k + 1} did not join {address}")
                time.sleep(1.0)
        yield address, nodes, env
    finally:
        for process in [*nodes, head]:
            kill(process)
        shutil.rmtree(folder, ignore_errors=True)


def kill(node: subprocess.Popen) -> None:
    """SIGKILL a node's whole process group (its raylet, its workers)."""
    try:
        os.killpg(node.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    node.wait()
