import sys
import warnings

# SAPIEN falls back to its own Vulkan loader when the system has none; physics needs neither.
warnings.filterwarnings("ignore", message="Failed to find system libvulkan")

from haisor_bench.cli import main  # noqa: E402

sys.exit(main())
