r"""The statistics of a ranking study (the paper's Table 2): participants rank the same m
results (the input and the optimisers') of a scene set, one ranking per criterion.

A ranking is a permutation: ``ranks[i, j]`` is the place (1 the best) participant ``i`` gave
result ``j``. The paper reports rank scores, from m − 1 for the best to 0 for the worst.
"""

from __future__ import annotations

import numpy as np
from scipy.stats import chi2, norm, rankdata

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


EXACT_PAIRS = 500
"""Up to this many non-zero differences the signed-rank p is exact; beyond, its normal
approximation (the exact sum takes O(n³) steps)."""


def signed_rank(differences) -> float | None:
    r"""Two-sided p of Wilcoxon's signed-rank test that paired differences centre on 0.

    Zero differences are dropped (Wilcoxon's way) and tied ones share their mid-rank. The
    statistic is :math:`W = \min(W^+, W^-)`, the smaller sum of the ranks of one sign; p is
    :math:`2 P(W^+ \le W)` under the exact distribution of :math:`W^+` over the :math:`2^n`
    signs of those very ranks (so exact with ties too, as a rank score's many ties need), or
    for more than ``EXACT_PAIRS`` differences its normal approximation with mean
    :math:`n (n + 1) / 4` and variance :math:`n (n + 1) (2 n + 1) / 24 - \sum_t (t^3 - t) / 48`.
    None when no difference is non-zero."""
    d = np.asarray(differences, dtype=float)
    d = d[d != 0]
    n = len(d)
    if n == 0:
        return None
    ranks = rankdata(np.abs(d))
    w_plus = float(ranks[d > 0].sum())
    w = min(w_plus, float(ranks.sum()) - w_plus)
    if n <= EXACT_PAIRS:
        doubled = np.rint(2 * ranks).astype(int)  # mid-ranks are halves
        chances = np.zeros(int(doubled.sum()) + 1)
        chances[0] = 1.0
        for r in doubled:  # each rank joins the sum or not, with chance 1/2
            with_it = np.zeros_like(chances)
            with_it[r:] = chances[:-r]
            chances = (chances + with_it) / 2
        p = 2.0 * float(chances[: int(round(2 * w)) + 1].sum())
    else:
        _, ties = np.unique(ranks, return_counts=True)
        variance = n * (n + 1) * (2 * n + 1) / 24 - float((ties ** 3 - ties).sum()) / 48
        p = 2.0 * float(norm.cdf((w - n * (n + 1) / 4) / np.sqrt(variance)))
    return min(1.0, p)
