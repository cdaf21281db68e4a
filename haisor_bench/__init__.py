"""haisor-bench: a benchmark suite for human-aware indoor scene optimization.

Data flows one way through the subpackages:
``scene`` → ``assets`` → ``geometry`` → ``raster`` → ``sim`` → ``metrics`` → ``env``
→ ``agents`` → ``generators`` → ``bench`` → ``cli``. Lower layers never import higher ones.

Importing the package registers the Gymnasium environment ``haisor_bench/SceneOpt-v0``
(by name only: nothing else is imported until it is made).
"""

import gymnasium

__version__ = "0.1.0"

if "haisor_bench/SceneOpt-v0" not in gymnasium.registry:
    gymnasium.register("haisor_bench/SceneOpt-v0", entry_point="haisor_bench.bench.gym_entry:make_scene_opt")
