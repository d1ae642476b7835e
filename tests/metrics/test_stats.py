"""Statistics of the claims: hand-computed small cases, scipy itself, Holm, verdicts."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from pushpath.metrics import (
    ALL_CLAIMS,
    CLAIMS,
    Verdict,
    claim_family,
    claim_rows,
    compare,
    comparison_table,
    holm,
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


def test_holm_by_hand():
    # sorted: 0.005, 0.01, 0.03, 0.04 -> x4, x3, x2, x1 = 0.02, 0.03, 0.06, 0.04 -> running max
    assert holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])
    # a test without a p (no run learned) is not in the family: m = 4, not 5
    adjusted = holm([0.01, np.nan, 0.04, 0.03, 0.005])
    assert np.isnan(adjusted[1])
    assert adjusted[[0, 2, 3, 4]] == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert list(holm([0.6, 0.7])) == [1.0, 1.0]  # capped at 1, monotone
    assert list(holm([0.02])) == [0.02] and len(holm([])) == 0


def results_frame(groups: dict[tuple[str, str], list[int]], budget: int, **columns) -> pd.DataFrame:
    """Learner rows; an episode count at or above the budget is censored there."""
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
                    **columns,
                )
            )
    return pd.DataFrame(rows)


FAST = list(range(100, 250, 10))  # 15 seeds
SLOW = list(range(400, 550, 10))


def test_the_family_is_every_stratum_paired_for_conditions_and_holm_corrected():
    results = results_frame(
        {
            ("nac", "visual"): FAST,
            ("nac", "visual_haptic"): FAST,
            ("reinforce", "visual"): SLOW,
            ("reinforce", "visual_haptic"): SLOW,
        },
        budget=1000,
    )
    table = claim_family(results, n_resamples=999)
    assert list(zip(table.claim, table.stratum, strict=True)) == [
        ("NAC faster than REINFORCE", "condition=visual"),
        ("NAC faster than REINFORCE", "condition=visual_haptic"),
        ("visual-haptic faster than visual-only", "agent=nac"),
        ("visual-haptic faster than visual-only", "agent=reinforce"),
    ]  # no pooled stratum; PPO and CMA-ES claims skipped: no such learners
    assert list(table.paired) == [False, False, True, True]
    assert list(table.test) == ["log-rank", "log-rank", "sign test", "sign test"]
    assert list(table.p_holm) == pytest.approx(holm(table.p))
    nac = table.iloc[0]
    assert (nac.median_a, nac.median_b, nac.median_difference) == (170, 470, -300)
    assert nac.rank_biserial == 1.0 and nac.statistic > 0
    assert nac.p == pytest.approx(
        stats.logrank(stats.CensoredData(FAST), stats.CensoredData(SLOW)).pvalue
    )
    assert list(table.verdict) == ["supported", "supported", "inconclusive", "inconclusive"]
    # identical conditions: every pair ties, the exact sign test has nothing to count (p = 1)
    haptic = table.iloc[2]
    assert (haptic.n_pairs, haptic.wins_a, haptic.wins_b, haptic.ties) == (15, 0, 0, 15)
    assert (haptic.p, haptic.reason, haptic.median_difference) == (
        1.0,
        "no significant difference",
        0,
    )


def test_each_criterion_is_its_own_family():
    task = results_frame({("nac", "visual"): FAST, ("reinforce", "visual"): SLOW}, 1000)
    returns = results_frame({("nac", "visual"): SLOW, ("reinforce", "visual"): FAST}, 1000)
    results = pd.concat([task.assign(criterion="task_outcome"), returns.assign(criterion="return")])
    table = claim_family(results, n_resamples=99)
    assert list(table.criterion) == ["task_outcome", "return"]
    assert list(table.p_holm) == pytest.approx(table.p)  # a family of one test each
    assert list(table.verdict) == ["supported", "not reproduced"]


def test_opposite_and_untestable_verdicts():
    opposite = results_frame({("nac", "visual"): SLOW, ("reinforce", "visual"): FAST}, 1000)
    row = comparison_table(opposite, n_resamples=999).iloc[0]
    assert row["verdict"].startswith("not reproduced (log-rank p=")
    never = results_frame(
        {("nac", "visual"): [1000] * 5, ("reinforce", "visual"): [2000] * 5}, budget=1000
    )
    never.loc[never["agent"] == "reinforce", "budget"] = 2000
    never["episodes_before_learned"] = never["budget"]
    row = comparison_table(never, n_resamples=999).iloc[0]
    assert row["horizon"] == 1000  # REINFORCE's longer budget does not make it 'slower'
    assert np.isnan(row["p"]) and np.isnan(row["p_holm"])
    assert row["verdict"] == (
        "not testable: nac [condition=visual] never learns (within 1000 episodes; learned 0% vs 0%)"
    )


def test_a_claim_is_tested_only_where_both_groups_learn_in_half_their_runs():
    # NAC learns in every run, REINFORCE in 7 of 15: no test, outside the Holm family
    rare = results_frame(
        {
            ("nac", "visual"): FAST,
            ("reinforce", "visual"): SLOW[:7] + [1000] * 8,
            ("nac", "visual_haptic"): FAST,
            ("reinforce", "visual_haptic"): SLOW,
        },
        1000,
    )
    table = claim_family(rare, [CLAIMS[0]], n_resamples=99).set_index("stratum")
    visual, haptic = table.loc["condition=visual"], table.loc["condition=visual_haptic"]
    assert (visual.verdict, visual.reason) == (
        "not testable",
        "reinforce [condition=visual] learns in 47% of runs (under half)",
    )
    assert np.isnan(visual.p) and np.isnan(visual.p_holm)
    assert haptic.p_holm == haptic.p  # a family of one test
    # one more learned run (8 of 15, over half) and it is tested, in a family of two
    more = results_frame(
        {("nac", "visual"): FAST, ("reinforce", "visual"): SLOW[:8] + [1000] * 7}, 1000
    )
    row = claim_family(
        pd.concat([more, rare[rare.condition == "visual_haptic"]]), [CLAIMS[0]], n_resamples=99
    ).iloc[0]
    assert row.verdict == "supported" and row.p_holm == pytest.approx(min(1.0, 2 * row.p))


def test_a_run_learned_after_the_common_horizon_counts_as_censored():
    # REINFORCE learns at 1500 (within its own 2000) in every seed, NAC at 900 in 3 of 10:
    # at the common horizon of 1000 REINFORCE never learned, NAC is faster
    results = pd.concat(
        [
            results_frame({("nac", "visual"): [900] * 3 + [1000] * 7}, 1000),
            results_frame({("reinforce", "visual"): [1500] * 10}, 2000),
        ]
    )
    row = claim_family(results, n_resamples=99).iloc[0]
    assert (row.verdict, row.reason) == (
        "not testable",
        "nac [condition=visual] learns in 30% of runs (under half)",
    )
    nac, reinforce = (results[results.agent == a] for a in ("nac", "reinforce"))
    row = pd.Series(compare(nac, reinforce, n_resamples=99))  # the test it would have run
    assert (row.horizon, row.learned_a, row.learned_b) == (1000, 0.3, 0.0)
    assert (row.median_a, row.median_b) == (1000, 1000)
    assert row.median_censored_a and row.median_censored_b
    # log-rank by hand: one event time (900), 20 at risk, 3 events, all in a (10 at risk):
    # O - E = 3 - 1.5, V = 3 (1/2)(1/2)(20 - 3)/(20 - 1)
    z = 1.5 / np.sqrt(3 * 0.25 * 17 / 19)
    assert row.statistic == pytest.approx(z)
    assert row.p == pytest.approx(2 * stats.norm.sf(z))  # 0.067


NUMBERS = {
    "claim": "NAC faster than REINFORCE",
    "a": "nac",
    "b": "reinforce",
    "test": "log-rank",
    "statistic": 2.5,
    "p": 0.004,
    "p_holm": 0.0123,
    "effect": 0.5,
    "median_a": 218.5,
    "median_b": 1000.0,
    "learned_a": 1.0,
    "learned_b": 0.75,
    "median_censored_a": False,
    "median_censored_b": False,
    "horizon": 1000,
}


def test_a_verdict_is_a_typed_object_rendered_only_for_display():
    supported = verdict(NUMBERS)
    assert (supported.claim, supported.outcome, supported.reason) == (
        "NAC faster than REINFORCE",
        "supported",
        "",
    )
    assert (supported.test, supported.p, supported.p_holm, supported.effect) == (
        "log-rank",
        0.004,
        0.0123,
        0.5,
    )
    assert supported.label() == "supported"
    assert supported.text() == (
        "supported (log-rank p=0.004, Holm p=0.0123, nac median 218 vs reinforce median 1000, "
        "effect +0.50, learned 100% vs 75%)"
    )
    opposite = verdict({**NUMBERS, "statistic": -2.5})
    assert (opposite.outcome, opposite.label()) == ("not reproduced", "not reproduced")
    # Holm decides, not the raw p
    flat = verdict({**NUMBERS, "p": 0.01, "p_holm": 0.06})
    assert flat.label() == "inconclusive: no significant difference"
    assert flat.text().startswith("inconclusive: no significant difference (log-rank p=0.01,")
    rare = verdict({**NUMBERS, "learned_b": 0.25, "p": np.nan, "p_holm": np.nan})
    assert rare.label() == "not testable: reinforce learns in 25% of runs (under half)"
    never = verdict({**NUMBERS, "learned_a": 0.0, "stratum": "condition=visual"})
    assert never.label() == "not testable: nac [condition=visual] never learns"
    assert never.text() == (
        "not testable: nac [condition=visual] never learns (within 1000 episodes; "
        "learned 0% vs 75%)"
    )


def test_claim_rows_carry_verdicts_and_the_table_their_text():
    results = results_frame({("nac", "visual"): FAST, ("reinforce", "visual"): SLOW}, budget=1000)
    rows = claim_rows(results, n_resamples=99)
    table = comparison_table(results, n_resamples=99)
    assert [row["verdict"].text() for row in rows] == list(table["verdict"])
    assert all(isinstance(row["verdict"], Verdict) for row in rows)
    assert list(claim_family(results, n_resamples=99).verdict) == [
        r["verdict"].outcome for r in rows
    ]


def test_the_family_is_deterministic_and_seeded():
    rng = np.random.default_rng(1)
    groups = {
        (agent, condition): list(rng.integers(50, 1200, 12))
        for agent in ("nac", "reinforce", "ppo", "cmaes")
        for condition in ("visual", "visual_haptic")
    }
    results = results_frame(groups, budget=1000)
    first = claim_family(results, ALL_CLAIMS, seed=3, n_resamples=199)
    pd.testing.assert_frame_equal(first, claim_family(results, ALL_CLAIMS, seed=3, n_resamples=199))
    assert len(first) == 10  # 2 + 4 + 2 + 2 tests: one family
    other = claim_family(results, ALL_CLAIMS, seed=4, n_resamples=199)
    assert list(other.p) == list(first.p)  # the tests draw nothing
    assert not np.array_equal(other.ci_low_a, first.ci_low_a)  # the bootstrap is seeded
