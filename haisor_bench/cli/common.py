"""Helpers shared by the subcommands."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from tqdm import tqdm


def add_assets_option(parser) -> None:
    parser.add_argument("--assets", type=Path, default=None, metavar="DIR",
                        help="asset library folder (default: the bundled library)")


def add_checkpoints_option(parser) -> None:
    parser.add_argument("--checkpoints", type=Path, default=None, metavar="DIR",
                        help="folder of the rationality checkpoints (default: assets/checkpoints)")


def print_json(data) -> None:
    json.dump(_rounded(data), sys.stdout, indent=2)
    sys.stdout.write("\n")


def progress(items, desc: str, min_items: int = 0, total: int | None = None):
    """A progress bar on stderr for long loops (quiet for short ones); ``total`` for
    iterators without a length."""
    total = len(items) if total is None else total
    return tqdm(items, desc=desc, unit="it", file=sys.stderr, total=total, disable=total < min_items,
                dynamic_ncols=True)


def _rounded(value, digits: int = 6):
    if isinstance(value, float):
        return round(value, digits) + 0.0
    if isinstance(value, dict):
        return {k: _rounded(v, digits) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_rounded(v, digits) for v in value]
    return value
