import contextlib
import io
import os
import subprocess
import sys
from pathlib import Path

import pytest

FIXTURES = Path(__file__).parent / "fixtures"
REPO = Path(__file__).resolve().parent.parent


def run_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """Run ``python -m haisor_bench`` in a fresh interpreter, as a user would."""
    return subprocess.run([sys.executable, "-m", "haisor_bench", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd or REPO)


def cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """``run_cli`` in this interpreter: the same ``main``, exit status and output, without a
    fresh interpreter's imports (seconds a call). Tests of the process itself use ``run_cli``."""
    from haisor_bench.cli import main

    out, err = io.StringIO(), io.StringIO()
    here = os.getcwd()
    os.chdir(cwd or REPO)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main([str(a) for a in args])
    finally:
        os.chdir(here)
    return subprocess.CompletedProcess(["python", "-m", "haisor_bench", *map(str, args)], code, out.getvalue(),
                                       err.getvalue())


@pytest.fixture(scope="session")
def fixtures() -> Path:
    return FIXTURES


@pytest.fixture(scope="session")
def library():
    from haisor_bench.assets import AssetLibrary

    return AssetLibrary()


def make_scene(floor, objects, room_type="bedroom", scene_id="test"):
    """A scene from (category, asset, (x, z), yaw, size) tuples, or (…, y) with a height
    above the floor as a sixth item."""
    from haisor_bench.scene import Object, Room, Scene

    objs = []
    for k, spec in enumerate(objects):
        category, asset, (x, z), yaw, size, *rest = spec
        y = rest[0] if rest else 0.0
        objs.append(Object(f"{category}_{k}", category, (float(x), float(y), float(z)), float(yaw),
                           tuple(map(float, size)), asset))
    return Scene(scene_id, room_type, Room(tuple(map(tuple, floor))), tuple(objs))


RECT = [(0, 0), (4, 0), (4, 3), (0, 3)]
L_SHAPE = [(0, 0), (5, 0), (5, 2), (2, 2), (2, 4), (0, 4)]
