import sys
import warnings

# SAPIEN falls back to its own Vulkan loader when the system has none; physics needs neither.
warnings.filterwarnings("ignore", message="Failed to find system libvulkan")

from haisor_bench import forkserver  # noqa: E402

if forkserver.asks_for_local_workers(sys.argv[1:]):
    forkserver.start()  # warms while the commands import

from haisor_bench.cli import main  # noqa: E402

sys.exit(main())
