"""haisor-bench: a benchmark suite for human-aware indoor scene optimization.

Data flows one way through the subpackages:
``scene`` → ``assets`` → ``geometry`` → ``raster`` → ``sim`` → ``metrics`` → ``env``
→ ``agents`` → ``generators`` → ``bench`` → ``cli``. Lower layers never import higher ones.
"""

__version__ = "0.1.0"
