"""Statistics of the claims: hand-computed small cases, scipy itself, verdicts."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from pushpath.metrics import (
    Verdict,
    censor_at,
    claim_rows,
    claim_verdicts,
    comparison_table,
    log_rank,
    mann_whitney,
    median_ci,
    median_difference_ci,
    verdict,
)


def test_mann_whitney_by_hand():
    # a entirely below b: U_a = 0, r = +1; exact two-sided p = 2 / C(6, 3) = 0.1
    result = mann_whitney([1, 2, 3], [4, 5, 6])
    assert result["u"] == 0 and result["rank_biserial"] == 1.0
    assert result["p_two_sided"] == pytest.approx(0.1)
    assert result["p_one_sided"] == pytest.approx(0.05)
    # ties: pairs (1,2)<, (1,3)<, (2,2)=, (2,3)<: U_a = 0.5, r = P(a<b) - P(a>b) = 0.75
    assert mann_whitney([1, 2], [2, 3])["rank_biserial"] == pytest.approx(0.75)
    assert mann_whitney([4, 5, 6], [1, 2, 3])["rank_biserial"] == -1.0
    assert mann_whitney([7, 7], [7, 7, 7])["p_two_sided"] == 1.0  # all tied: no evidence


def test_mann_whitney_matches_scipy():
    rng = np.random.default_rng(3)
    a, b = rng.integers(50, 400, 30), rng.integers(100, 500, 30)
    ours = mann_whitney(a, b)
    theirs = stats.mannwhitneyu(a, b, alternative="two-sided")
    assert ours["u"] == theirs.statistic and ours["p_two_sided"] == theirs.pvalue
    pairs = np.sign(b[None, :] - a[:, None])  # +1 where a < b
    assert ours["rank_biserial"] == pytest.approx(pairs.mean())


def test_median_ci_is_seeded_and_matches_scipy():
    values = np.arange(1.0, 31.0)
    median, low, high = median_ci(values, seed=5)
    assert median == 15.5 and low < median < high
    assert median_ci(values, seed=5) == (median, low, high)
    direct = stats.bootstrap(
        (values,), np.median, method="percentile", n_resamples=9999, rng=np.random.default_rng(5)
    ).confidence_interval
    assert (low, high) == (direct.low, direct.high)
    assert median_ci(np.full(5, 1000.0)) == (1000.0, 1000.0, 1000.0)
    difference, dlow, dhigh = median_difference_ci(values, values + 100.0)
    assert difference == -100.0 and dlow <= -100.0 <= dhigh


def test_log_rank_matches_scipy_and_handles_no_events():
    a, la = np.array([10.0, 20, 30, 40]), np.array([True, True, True, False])
    b, lb = np.array([35.0, 40, 40, 40]), np.array([True, False, False, False])
    expected = stats.logrank(
        stats.CensoredData(uncensored=a[la], right=a[~la]),
        stats.CensoredData(uncensored=b[lb], right=b[~lb]),
    ).pvalue
    assert log_rank(a, la, b, lb) == pytest.approx(expected)
    assert np.isnan(log_rank(a, np.zeros(4, bool), b, np.zeros(4, bool)))


def test_censor_at_a_common_horizon():
    results = pd.DataFrame(
        dict(episodes_before_learned=[500, 1500, 2000], learned=[True, True, False], budget=2000)
    )
    out = censor_at(results, 1000)
    assert list(out["episodes_before_learned"]) == [500, 1000, 1000]
    assert list(out["learned"]) == [True, False, False]


def results_frame(groups: dict[tuple[str, str], list[int]], budget: int) -> pd.DataFrame:
    rows = []
    for (agent, condition), episodes in groups.items():
        for seed, e in enumerate(episodes):
            rows.append(
                dict(
                    agent=agent,
                    condition=condition,
                    seed=seed,
                    episodes_before_learned=min(e, budget),
                    learned=e < budget,
                    budget=budget,
                )
            )
    return pd.DataFrame(rows)


def test_comparison_table_and_verdicts():
    fast = list(range(100, 250, 10))  # 15 seeds
    slow = list(range(400, 550, 10))
    results = results_frame(
        {
            ("nac", "visual"): fast,
            ("nac", "visual_haptic"): fast,
            ("reinforce", "visual"): slow,
            ("reinforce", "visual_haptic"): slow,
        },
        budget=1000,
    )
    table = comparison_table(results, n_resamples=999)
    assert list(table["stratum"]) == [
        "condition=visual",
        "condition=visual_haptic",
        "all",
        "agent=nac",
        "agent=reinforce",
        "all",
    ]
    nac = table[(table["claim"] == "NAC faster than REINFORCE") & (table["stratum"] == "all")]
    row = nac.iloc[0]
    assert row["median_a"] == 170 and row["median_b"] == 470 and row["rank_biserial"] == 1.0
    assert row["verdict"].startswith("supported (p=")
    verdicts = claim_verdicts(table)
    assert verdicts["NAC faster than REINFORCE"].startswith("supported")
    assert verdicts["visual-haptic faster than visual-only"].startswith(
        "not supported: no significant difference"
    )


def test_opposite_and_inconclusive_verdicts():
    opposite = results_frame(
        {
            ("nac", "visual"): list(range(400, 550, 10)),
            ("reinforce", "visual"): list(range(100, 250, 10)),
        },
        budget=1000,
    )
    row = comparison_table(opposite, n_resamples=999).iloc[0]
    assert row["verdict"].startswith("not supported: the opposite is significant")
    never = results_frame(
        {("nac", "visual"): [1000] * 5, ("reinforce", "visual"): [2000] * 5}, budget=1000
    )
    never.loc[never["agent"] == "reinforce", "budget"] = 2000
    never["episodes_before_learned"] = never["budget"]
    row = comparison_table(never, n_resamples=999).iloc[0]
    assert row["horizon"] == 1000  # REINFORCE's longer budget does not make it 'slower'
    assert row["verdict"].startswith("inconclusive (no run learned")


NUMBERS = {
    "claim": "NAC faster than REINFORCE",
    "a": "nac",
    "b": "reinforce",
    "u": 12.0,
    "p_two_sided": 0.0123,
    "rank_biserial": 0.5,
    "median_a": 218.5,
    "median_b": 1000.0,
    "learned_a": 1.0,
    "learned_b": 0.25,
    "median_censored_a": False,
    "median_censored_b": True,
    "horizon": 1000,
}


def test_a_verdict_is_a_typed_object_rendered_only_for_display():
    supported = verdict(NUMBERS)
    assert (supported.claim, supported.outcome, supported.reason) == (
        "NAC faster than REINFORCE",
        "supported",
        "",
    )
    assert (supported.statistic, supported.p, supported.effect) == (12.0, 0.0123, 0.5)
    assert supported.label() == "supported"
    assert supported.text() == (
        "supported (p=0.0123, nac median 218 vs reinforce median 1000, r=+0.50, "
        "learned 100% vs 25%)"
    )
    opposite = verdict({**NUMBERS, "rank_biserial": -0.5})
    assert opposite.outcome == "not supported"
    assert opposite.label() == "not supported: the opposite is significant"
    flat = verdict({**NUMBERS, "p_two_sided": 0.5})
    assert flat.label() == "not supported: no significant difference"
    censored = verdict({**NUMBERS, "median_censored_a": True})
    assert (censored.outcome, censored.label()) == ("inconclusive", "inconclusive")
    assert censored.text().startswith("inconclusive (both medians censored at 1000: p=0.0123")
    never = verdict({**NUMBERS, "learned_a": 0.0, "learned_b": 0.0})
    assert never.text() == "inconclusive (no run learned in either group within 1000 episodes)"


def test_claim_rows_carry_verdicts_and_the_table_their_text():
    results = results_frame(
        {("nac", "visual"): list(range(100, 250, 10)), ("reinforce", "visual"): [1000] * 15},
        budget=1000,
    )
    rows = claim_rows(results, n_resamples=99)
    table = comparison_table(results, n_resamples=99)
    assert [row["verdict"].text() for row in rows] == list(table["verdict"])
    assert all(isinstance(row["verdict"], Verdict) for row in rows)
