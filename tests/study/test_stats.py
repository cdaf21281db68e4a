"""The study's statistics against a hand computation: three participants ranking four results."""

import numpy as np
import pytest
from scipy.stats import friedmanchisquare

from haisor_bench.errors import InputError
from haisor_bench.study.stats import friedman, kendalls_w, rank_scores

RANKS = [[1, 2, 3, 4], [1, 3, 2, 4], [2, 1, 3, 4]]
"""Rank sums R = (4, 6, 8, 12), mean 7.5, S = 12.25 + 2.25 + 0.25 + 20.25 = 35."""


def test_kendalls_w_and_friedman_are_the_hand_computed_ones():
    assert kendalls_w(RANKS) == pytest.approx(12 * 35 / (3 ** 2 * (4 ** 3 - 4)))  # 7/9
    statistic, p = friedman(RANKS)
    assert statistic == pytest.approx(12 / (3 * 4 * 5) * (16 + 36 + 64 + 144) - 3 * 3 * 5)  # 7.0
    assert statistic == pytest.approx(3 * 3 * kendalls_w(RANKS))
    assert (statistic, p) == pytest.approx(friedmanchisquare(*np.array(RANKS).T))  # scipy's, without ties
    assert p == pytest.approx(0.0719, abs=1e-4)


def test_agreement_runs_from_none_to_all_and_scores_are_the_papers():
    assert kendalls_w([[1, 2, 3], [1, 2, 3]]) == pytest.approx(1.0)
    assert kendalls_w([[1, 2], [2, 1]]) == pytest.approx(0.0)
    assert rank_scores(RANKS).tolist() == [[3, 2, 1, 0], [3, 1, 2, 0], [2, 3, 1, 0]]


@pytest.mark.parametrize("bad", [[[1, 1, 3]], [[1, 2, 4]], [[1.0, 2.0]], [1, 2, 3], [[1]]])
def test_a_ranking_that_is_not_a_permutation_is_refused(bad):
    with pytest.raises(InputError):
        kendalls_w(bad)
