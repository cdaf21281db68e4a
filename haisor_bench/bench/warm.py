"""What every benchmark worker needs before its first scene, loaded once in the process
executor's fork server, so that workers forked from it start ready: the modules (torch,
SAPIEN, the project), the bundled library's models and their files, and the compiled
geometry kernels (loaded from numba's cache by one small room's metrics).

Nothing here runs a torch operation or builds a SAPIEN scene: a forked child inherits the
parent's memory but not its threads, and torch's and PhysX's thread pools must start in
the worker. Importing this module does the work (``multiprocessing``'s fork server
preloads modules by name)."""

from __future__ import annotations

import sapien  # noqa: F401  (its import is a second of a worker's start)

from haisor_bench.assets import AssetLibrary
from haisor_bench.bench import runner  # noqa: F401  (every module a scene needs)
from haisor_bench.generators import DesignerGenerator
from haisor_bench.geometry import Layout, kinematic_trials
from haisor_bench.metrics import compute_metrics


def warm() -> None:
    """Load what workers share; whatever fails here a worker loads (and reports) itself."""
    try:
        _load()
    except Exception:  # noqa: BLE001,S110 - a warm-up is an optimisation, never an error
        pass


def _load() -> None:
    library = AssetLibrary.bundled()
    for model_id in sorted(library.ids):
        library.model(model_id)  # its geometry too
    scene = DesignerGenerator(library).scene("livingroom", 0, 0)
    compute_metrics(scene, manip="none", accuracy=False, library=library)
    kinematic_trials(Layout(scene, library.parts))


warm()
