r"""The statistics of a ranking study (the paper's Table 2): participants rank the same m
results (the input and the optimisers') of a scene set, one ranking per criterion.

A ranking is a permutation: ``ranks[i, j]`` is the place (1 the best) participant ``i`` gave
result ``j``. The paper reports rank scores, from m − 1 for the best to 0 for the worst.
"""

from __future__ import annotations

import numpy as np
from scipy.stats import chi2

from haisor_bench.errors import InputError


def checked_ranks(ranks) -> np.ndarray:
    """(n, m) int ranks, each row a permutation of 1 … m; anything else is bad input."""
    ranks = np.asarray(ranks)
    if ranks.ndim != 2 or ranks.shape[1] < 2 or not np.issubdtype(ranks.dtype, np.integer):
        raise InputError(f"rankings must be an (answers, results) table of integers, not shape {ranks.shape}")
    if not (np.sort(ranks, axis=1) == np.arange(1, ranks.shape[1] + 1)).all():
        raise InputError(f"every ranking must order the {ranks.shape[1]} results 1 … {ranks.shape[1]}, each once")
    return ranks


def rank_scores(ranks) -> np.ndarray:
    """(n, m) the paper's score of every ranked result: m − rank (m − 1 the best, 0 the worst)."""
    ranks = checked_ranks(ranks)
    return ranks.shape[1] - ranks


def kendalls_w(ranks) -> float:
    r"""Kendall's coefficient of concordance of n participants ranking the same m results:

    .. math::
        W = \frac{12 S}{n^2 (m^3 - m)}, \qquad S = \sum_j (R_j - \bar R)^2

    with :math:`R_j` the sum of result j's ranks and :math:`\bar R = n (m + 1) / 2` (no ties:
    every ranking is a permutation). 1: all agree; 0: no agreement."""
    ranks = checked_ranks(ranks)
    n, m = ranks.shape
    totals = ranks.sum(axis=0)
    s = float(((totals - n * (m + 1) / 2) ** 2).sum())
    return 12.0 * s / (n ** 2 * (m ** 3 - m))


def friedman(ranks) -> tuple[float, float]:
    r"""Friedman's test that the m results are ranked alike, over n rankings (blocks):
    :math:`\chi^2 = \frac{12}{n m (m + 1)} \sum_j R_j^2 - 3 n (m + 1) = n (m - 1) W`, with m − 1
    degrees of freedom; returns (χ², p)."""
    ranks = checked_ranks(ranks)
    n, m = ranks.shape
    statistic = 12.0 / (n * m * (m + 1)) * float((ranks.sum(axis=0) ** 2).sum()) - 3.0 * n * (m + 1)
    return statistic, float(chi2.sf(statistic, m - 1))
