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


@pytest.fixture(scope="session")
def fixtures() -> Path:
    return FIXTURES


@pytest.fixture(scope="session")
def library():
    from haisor_bench.assets import AssetLibrary

    return AssetLibrary()
