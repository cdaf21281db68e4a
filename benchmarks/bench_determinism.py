"""Whether the exact outputs depend on the processor's kernels: the fingerprint of
``haisor_bench.bench.fingerprint`` (rasters, regressors, geometry, Q-networks, generator,
short ``haisor`` and ``sa`` episodes, the physics trial) in fresh interpreters under every
lever that makes a library choose other kernels on this machine, each against the run with
none, and against the committed fingerprint (``tests/data/fingerprint/expected.json``).

A lever that changes a part shows that part's bits depend on the kernels (as they would on
another processor); a fingerprint equal under every lever and to the committed one is the
evidence that the rows repeat. Prints one line per lever: the parts that differ and the
time against the run with none.

    python -m benchmarks.bench_determinism [--levers NAME ...] [--no-physics]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
INPUTS = ROOT / "tests" / "data" / "fingerprint"

LEVERS: dict[str, dict[str, str]] = {
    "none": {},
    "one thread": {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
                   "HAISOR_FINGERPRINT_TORCH_THREADS": "1"},
    "torch kernels without SIMD": {"ATEN_CPU_CAPABILITY": "default"},
    "oneDNN at SSE4.1": {"ONEDNN_MAX_CPU_ISA": "SSE41"},
    "MKL at SSE4.2": {"MKL_ENABLE_INSTRUCTIONS": "SSE4_2", "MKL_CBWR": "SSE4_2"},
    "numpy without AVX": {"NPY_DISABLE_CPU_FEATURES": "AVX512_SKX AVX512F AVX2 FMA3 F16C AVX"},
    "OpenBLAS as Sandy Bridge": {"OPENBLAS_CORETYPE": "Sandybridge"},
    "OpenBLAS as Prescott": {"OPENBLAS_CORETYPE": "Prescott"},
    "numba for a generic x86-64": {"NUMBA_CPU_NAME": "generic"},
    "OpenCV without AVX": {"OPENCV_CPU_DISABLE": "AVX512_SKX,AVX2,FMA3,AVX,SSE4_2,SSE4_1,POPCNT,SSSE3"},
}

_CHILD = """
import json, os, sys, time
import torch
from pathlib import Path
if os.environ.get("HAISOR_FINGERPRINT_TORCH_THREADS"):
    torch.set_num_threads(int(os.environ["HAISOR_FINGERPRINT_TORCH_THREADS"]))
from haisor_bench.assets import AssetLibrary
from haisor_bench.bench.fingerprint import PARTS, FingerprintInputs, fingerprint
t = time.perf_counter()
out = fingerprint(FingerprintInputs(Path(sys.argv[1]), AssetLibrary.bundled()), PARTS, physics=sys.argv[2] == "1")
print(json.dumps({"hashes": out, "seconds": time.perf_counter() - t}))
"""


def run(env_extra: dict[str, str], physics: bool, cache: Path) -> dict:
    env = {**os.environ, **env_extra, "NUMBA_CACHE_DIR": str(cache)}
    done = subprocess.run([sys.executable, "-c", _CHILD, str(INPUTS), "1" if physics else "0"], env=env,
                          capture_output=True, text=True, cwd=ROOT)
    if done.returncode != 0:
        return {"error": done.stderr.strip().splitlines()[-1] if done.stderr.strip() else f"exit {done.returncode}"}
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--levers", nargs="*", default=list(LEVERS), choices=list(LEVERS))
    parser.add_argument("--no-physics", action="store_true", help="leave the SAPIEN trial out")
    parser.add_argument("--write", action="store_true",
                        help="write the run with no lever as the committed fingerprint (after a change that "
                             "changes outputs on purpose; the published reports are then made again)")
    args = parser.parse_args()
    import tempfile

    path = INPUTS / "expected.json"
    expected = json.loads(path.read_text()) if path.is_file() else {}
    levers = ["none"] + [name for name in args.levers if name != "none"]
    with tempfile.TemporaryDirectory() as cache:
        results = {}
        for name in levers:
            # Each lever compiles its own numba kernels (numba caches by processor name).
            results[name] = run(LEVERS[name], not args.no_physics, Path(cache) / name.replace(" ", "-"))
            base = results["none"]
            r = results[name]
            if "error" in r:
                print(f"{name:28s} failed: {r['error']}", flush=True)
                continue
            differ = [p for p in r["hashes"] if r["hashes"][p] != base.get("hashes", {}).get(p)]
            print(f"{name:28s} differs from none in: {', '.join(differ) or 'nothing'}; "
                  f"{r['seconds']:.1f} s ({r['seconds'] / base['seconds']:.2f}x)", flush=True)
    base = results["none"]["hashes"]
    stale = [p for p in base if p in expected and expected[p] != base[p]]
    print(f"against the committed fingerprint: {', '.join(stale) + ' differ' if stale else 'equal'}")
    for part, value in base.items():
        print(f"  {part:11s} {value}")
    if args.write:
        path.write_text(json.dumps(base, indent=2) + "\n")
        print(f"wrote {path.relative_to(ROOT)}")
    print(f"{time.strftime('%Y-%m-%d')}, {processor()}")


def processor() -> str:
    try:
        return next(line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                    if line.startswith("model name"))
    except (OSError, StopIteration):
        import platform

        return platform.processor() or platform.machine()


if __name__ == "__main__":
    main()
