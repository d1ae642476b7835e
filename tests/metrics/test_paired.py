"""The paired comparison of reward conditions: pair order under censoring, the exact sign
test, the jointly resampled median difference."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from pushpath.metrics import (
    claim_family,
    pair_by_seed,
    pair_order,
    paired_median_difference_ci,
    sign_test,
)


def test_pair_order_with_censoring():
    # both learned: the smaller wins, equal ties; one censored: the learned one wins;
    # both censored: a tie, whatever the (horizon) values
    a = np.array([100, 300, 200, 500, 1000, 1000])
    la = np.array([True, True, True, True, False, False])
    b = np.array([200, 100, 200, 1000, 300, 1000])
    lb = np.array([True, True, True, False, True, False])
    assert list(pair_order(a, la, b, lb)) == [1, -1, 0, 1, -1, 0]


def test_sign_test_nine_of_ten_by_hand_and_ties_dropped():
    # 9 pairs a faster, 1 b faster: two-sided exact p = 2 (C(10,0) + C(10,1)) / 2^10 = 22/1024
    a, b = np.r_[np.full(9, 100.0), 300.0], np.r_[np.full(9, 200.0), 200.0]
    result = sign_test(a, np.ones(10, bool), b, np.ones(10, bool))
    assert (result["wins_a"], result["wins_b"], result["ties"]) == (9, 1, 0)
    assert result["p"] == 22 / 1024 == stats.binomtest(9, 10).pvalue
    assert result["sign_effect"] == 0.8
    # three pairs censored in both and one equal pair: ties, dropped from the test
    a2, b2 = np.r_[a, 1000, 1000, 1000, 400], np.r_[b, 1000, 1000, 1000, 400]
    learned = np.r_[np.ones(10, bool), False, False, False, True]
    with_ties = sign_test(a2, learned, b2, learned)
    assert (with_ties["n_pairs"], with_ties["ties"]) == (14, 4)
    assert with_ties["p"] == 22 / 1024
    nothing = sign_test(
        np.full(3, 1000.0), np.zeros(3, bool), np.full(3, 1000.0), np.zeros(3, bool)
    )
    assert (nothing["p"], nothing["sign_effect"]) == (1.0, 0.0)


def test_paired_median_difference_resamples_seeds_jointly():
    rng = np.random.default_rng(2)
    b = rng.integers(100, 900, 20).astype(float)
    a = b - rng.integers(0, 60, 20)  # a a little faster in every pair
    median, low, high = paired_median_difference_ci(a, b, n_resamples=999, seed=7)
    assert median == np.median(a - b) and low <= median <= high <= 0
    direct = stats.bootstrap(
        (a - b,), np.median, n_resamples=999, method="percentile", rng=np.random.default_rng(7)
    ).confidence_interval
    assert (low, high) == (direct.low, direct.high)  # joint resampling = resampling the pairs
    assert paired_median_difference_ci(a, b, n_resamples=999, seed=7) == (median, low, high)
    assert paired_median_difference_ci(b + 5, b) == (5.0, 5.0, 5.0)  # degenerate: zero width


def test_pairs_are_matched_by_seed():
    a = pd.DataFrame({"seed": [3, 1, 2], "v": [30, 10, 20]})
    b = pd.DataFrame({"seed": [2, 4, 1], "v": [200, 400, 100]})
    pa, pb = pair_by_seed(a, b)
    assert list(pa.seed) == list(pb.seed) == [1, 2]
    assert list(pa.v) == [10, 20] and list(pb.v) == [100, 200]
    with pytest.raises(ValueError, match="more than once"):
        pair_by_seed(pd.concat([a, a]), b)


def test_the_condition_claim_is_tested_paired():
    # REINFORCE: visual-haptic faster in 9 of 10 seeds by 10 episodes, a huge seed-to-seed
    # spread (unpaired, nothing shows), two seeds censored in both (ties), one censored only
    # in visual (haptic wins)
    base = np.array([100, 400, 700, 1000, 1300, 1600, 1900, 250, 550, 850], float)
    visual = np.r_[base, 2000, 2000, 2000]
    haptic = np.r_[base - 10, 2000, 2000, 1200]
    haptic[9] = base[9] + 10  # the one seed where visual is faster
    rows = [
        dict(
            agent="reinforce",
            condition=c,
            seed=s,
            episodes_before_learned=e,
            learned=e < 2000,
            budget=2000,
        )
        for c, values in (("visual", visual), ("visual_haptic", haptic))
        for s, e in enumerate(values)
    ]
    row = claim_family(pd.DataFrame(rows), n_resamples=999).iloc[0]
    assert (row.test, row.paired, row.n_pairs) == ("sign test", True, 13)
    assert (row.wins_a, row.wins_b, row.ties) == (10, 1, 2)
    assert row.p == pytest.approx(stats.binomtest(10, 11).pvalue)  # 0.0117
    assert row.median_difference == -10
    assert row.verdict == "supported"  # a family of one: Holm p = p
    assert stats.mannwhitneyu(haptic, visual).pvalue > 0.5  # unpaired, the spread hides it
