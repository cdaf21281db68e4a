"""What every benchmark worker needs before its first scene, loaded once in the process
executor's fork server, so that workers forked from it start ready: the modules (torch,
SAPIEN, the project), the bundled library's models and their files, and the compiled
geometry kernels (loaded from numba's cache by one small room's metrics).

Nothing here runs a torch operation or builds a SAPIEN scene: a forked child inherits the
parent's memory but not its threads, and torch's and PhysX's thread pools must start in
the worker. Importing this module does the work (``multiprocessing``'s fork server
preloads modules by name)."""

from __future__ import annotations

import warnings

# The fork server is a fresh interpreter: as in ``python -m haisor_bench``, SAPIEN's fallback
# to its own Vulkan loader is no news (physics needs none).
warnings.filterwarnings("ignore", message="Failed to find system libvulkan")

import sapien  # noqa: E402,F401  (its import is a second of a worker's start)

from haisor_bench.assets import AssetLibrary  # noqa: E402
from haisor_bench.bench import runner  # noqa: E402,F401  (every module a scene needs)
from haisor_bench.generators import DesignerGenerator  # noqa: E402
from haisor_bench.geometry import Layout, kinematic_trials  # noqa: E402
from haisor_bench.metrics import compute_metrics  # noqa: E402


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
