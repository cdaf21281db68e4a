"""``assets build``: writes the bundled furniture library from its catalog."""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from haisor_bench.assets.builder.catalog import CATALOG
from haisor_bench.assets.builder.spec import write_model


def build_library(out_dir: Path, progress=None) -> list[str]:
    """Write every catalog model under ``out_dir`` (one folder per model id), replacing
    what was there. Models are written to a temporary folder first, so an interrupted
    build leaves the previous library intact. Returns the model ids."""
    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".build-", dir=out_dir.parent))
    try:
        ids = list(CATALOG)
        for model_id in ids if progress is None else progress(ids):
            write_model(CATALOG[model_id](model_id), staging / model_id)
        if out_dir.exists():
            shutil.rmtree(out_dir)
        staging.rename(out_dir)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return ids
