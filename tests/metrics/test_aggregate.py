"""Agarwal et al. (2021) aggregates: IQM and probability of improvement, by hand and seeded."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from pushpath.metrics import (
    aggregate_table,
    improvement_table,
    iqm,
    iqm_ci,
    iqm_table,
    probability_of_improvement,
    probability_of_improvement_ci,
)


def test_iqm_of_known_arrays():
    assert iqm(np.arange(8.0)) == 3.5  # mean of 2, 3, 4, 5
    assert iqm(np.array([1.0, 2, 3, 4, 5, 6, 7, 1000])) == 4.5  # the outlier is cut
    assert list(iqm(np.array([np.arange(8.0), np.arange(8.0) + 1]), axis=1)) == [3.5, 4.5]


def test_iqm_ci_is_seeded_and_matches_scipy():
    values = np.random.default_rng(0).uniform(0, 1, 30)
    estimate, low, high = iqm_ci(values, n_resamples=999, seed=4)
    assert estimate == stats.trim_mean(values, 0.25) and low < estimate < high
    direct = stats.bootstrap(
        (values,),
        lambda x, axis: stats.trim_mean(x, 0.25, axis=axis),
        n_resamples=999,
        method="percentile",
        rng=np.random.default_rng(4),
    ).confidence_interval
    assert (low, high) == (direct.low, direct.high)
    assert iqm_ci(values, n_resamples=999, seed=4) == (estimate, low, high)
    assert iqm_ci(np.full(5, 0.5)) == (0.5, 0.5, 0.5)  # degenerate: zero width


@pytest.mark.parametrize("paired", [False, True])
def test_probability_of_improvement_one_half_zero(paired):
    low, high = np.array([0.1, 0.2, 0.3]), np.array([0.5, 0.6, 0.7])
    assert probability_of_improvement(high, low, paired) == 1.0
    assert probability_of_improvement(low, low.copy(), paired) == 0.5
    assert probability_of_improvement(low, high, paired) == 0.0
    assert probability_of_improvement_ci(high, low, paired, n_resamples=99) == (1.0, 1.0, 1.0)


def test_probability_of_improvement_paired_and_unpaired_by_hand():
    x, y = np.array([1.0, 2, 3]), np.array([0.0, 2, 4])
    # pairs: (1 > 0) + 0.5 (2 = 2) + (3 < 4) -> 1.5 / 3
    assert probability_of_improvement(x, y, paired=True) == 0.5
    # all 9 pairs: x=1 beats 0; x=2 beats 0, ties 2; x=3 beats 0 and 2 -> 4.5 / 9
    assert probability_of_improvement(x, y) == 0.5
    assert probability_of_improvement(np.array([1.0, 3]), np.array([2.0])) == 0.5
    # = Mann-Whitney's U / (n_x n_y)
    a, b = np.random.default_rng(1).integers(0, 5, (2, 12))
    assert probability_of_improvement(a, b) == stats.mannwhitneyu(a, b).statistic / 144


def learned_table() -> pd.DataFrame:
    rng = np.random.default_rng(5)
    rows = []
    for agent, shift in (("nac", 0.3), ("reinforce", 0.0)):
        for seed in range(10):
            base = rng.uniform(0, 0.6)
            for condition, extra in (("visual", 0.0), ("visual_haptic", 0.05)):
                final = base + shift + extra
                for criterion in ("task_outcome", "return"):
                    rows.append(
                        dict(agent=agent, condition=condition, seed=seed, criterion=criterion)
                        | dict(final_outcome=final, auc_outcome=final / 2)
                    )
    return pd.DataFrame(rows)


def test_tables_per_group_and_per_claim():
    learned = learned_table()
    iqms = iqm_table(learned, n_resamples=199)
    assert len(iqms) == 2 * 2 * 2 and set(iqms.n) == {10}  # one row per learner, not criterion
    nac = learned[(learned.agent == "nac") & (learned.condition == "visual")].drop_duplicates(
        "seed"
    )
    row = iqms[
        (iqms.agent == "nac") & (iqms.condition == "visual") & (iqms.measure == "final_outcome")
    ]
    assert row.estimate.item() == pytest.approx(stats.trim_mean(nac.final_outcome, 0.25))
    improvements = improvement_table(learned, n_resamples=199)
    assert list(improvements.claim.unique()) == [
        "NAC faster than REINFORCE",
        "visual-haptic faster than visual-only",
    ]
    haptic = improvements[improvements.paired]
    # every seed's visual-haptic outcome is 0.05 above its visual one: paired, P = 1
    assert (haptic.estimate == 1.0).all() and (haptic.low == 1.0).all()
    assert list(haptic.n_a) == [10] * 4
    table = aggregate_table(learned, n_resamples=199)
    assert list(table.statistic.unique()) == ["IQM", "P(a > b)"]
    assert len(table) == len(iqms) + len(improvements)
    pd.testing.assert_frame_equal(table, aggregate_table(learned, n_resamples=199))


def test_measures_that_differ_between_criteria_are_an_error():
    learned = learned_table()
    learned.loc[learned.criterion == "return", "final_outcome"] += 1.0
    with pytest.raises(ValueError, match="differ between criteria"):
        iqm_table(learned, n_resamples=99)
