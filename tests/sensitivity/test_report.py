"""The report: the tuned step's choice, the claims' verdicts (not testable, not reproduced,
supported; Holm over the whole family) and the haptic ratio, on rows with known answers."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from pushpath.sensitivity.report import (
    IncompleteRoundError,
    baseline_rows,
    best_steps,
    claim_tests,
    collect,
    haptic_ratios,
    summarise,
)

FAST = {"n_resamples": 199}


def rows(
    learner,
    condition,
    episodes,
    *,
    step=0.0,
    budget=1000,
    round="tuned",
    weight=np.nan,
    reference="initial",
):
    """One learner row per seed; an episode count at the budget is 'never learned'."""
    episodes = np.asarray(episodes, float)
    return pd.DataFrame(
        {
            "criterion": "task_outcome",
            "round": round,
            "learner": learner,
            "step": step,
            "condition": condition,
            "haptic_weight": weight,
            "haptic_reference": reference,
            "alpha_factor": 57.29577951308232 ** (step / 2),
            "learning_rate": 0.005,
            "seed": np.arange(len(episodes)),
            "episodes_before_learned": episodes,
            "learned": episodes < budget,
            "budget": budget,
            "diverged": False,
        }
    )


def test_the_best_step_is_an_uncensored_median_then_the_smallest_then_the_larger_share():
    frame = pd.concat(
        [
            rows("reinforce", "visual", [100] * 10, step=-1.0, round="curves"),
            rows("reinforce", "visual", [100] * 9 + [1000], step=1.0, round="curves"),  # 90%
            rows(
                "reinforce", "visual", [20] * 5 + [1000] * 5, step=0.0, round="curves"
            ),  # censored
            rows("reinforce", "visual", [300] * 10, step=2.0, round="curves"),
        ]
    )
    (row,) = best_steps(summarise(frame, **FAST)).itertuples()
    # median 100 at -1 (all learned) and +1 (90%); the censored median 560 at 0 is last
    assert row.step == -1.0
    tie = frame[frame.step != -1.0]
    assert best_steps(summarise(tie, **FAST)).step.item() == 1.0


def test_the_tuned_step_is_chosen_at_the_common_horizon():
    """REINFORCE learning only after eNAC's budget (1000) must not win: the tests cannot see it."""
    frame = pd.concat(
        [
            rows("reinforce", "visual", [1200] * 10, step=0.0, budget=2000, round="curves"),
            rows(
                "reinforce", "visual", [600] * 6 + [2000] * 4, step=1.0, budget=2000, round="curves"
            ),
            rows("nac_standard", "visual", [100] * 10, step=0.0, round="curves"),
        ]
    )
    summary = summarise(frame, **FAST).set_index(["learner", "step"])
    assert summary.loc[("reinforce", 0.0), "learned"] == 0.0  # censored at 1000, not 2000
    assert (summary.budget == 1000).all()
    best = best_steps(summary.reset_index()).set_index("learner")
    assert best.loc["reinforce", "step"] == 1.0


def test_the_good_range_is_the_run_of_steps_around_the_best_and_says_when_it_hits_the_edge():
    shares = {-2.0: 10, -1.0: 0, 0.0: 10, 1.0: 10, 2.0: 0}  # learned of 10, per step
    frame = pd.concat(
        [
            rows("reinforce", "visual", [100] * n + [1000] * (10 - n), step=step, round="curves")
            for step, n in shares.items()
        ]
    )
    (row,) = best_steps(summarise(frame, **FAST)).itertuples()
    assert row.step == 0.0
    assert row.width_decades == pytest.approx(np.log10(57.29577951308232**0.5))  # 0..1, not -2..1
    assert not row.width_at_edge
    edge = frame[frame.step != 2.0]
    assert best_steps(summarise(edge, **FAST)).width_at_edge.item()


def test_a_claim_is_not_testable_where_an_arm_learns_in_under_half_the_seeds():
    tuned = pd.concat(
        [
            rows("reinforce", c, [100 + i for i in range(20)], budget=2000)
            for c in ("visual", "visual_haptic")
        ]
        + [
            rows("nac_standard", "visual", [1000] * 20),
            rows("nac_standard", "visual_haptic", [50] * 8 + [1000] * 12),
        ]
    )
    table = claim_tests(tuned, tuned.iloc[:0], **FAST).set_index("condition")
    assert table.loc["visual", "verdict"] == "not testable: eNAC, alpha g_n never learns"
    assert table.loc["visual_haptic", "verdict"].startswith(
        "not testable: eNAC, alpha g_n learns in 40%"
    )
    assert table.p.isna().all() and table.p_holm.isna().all()  # no test where none is run


def test_verdicts_say_supported_or_not_reproduced_with_holm_over_every_test():
    fast, slow = [20 + i for i in range(30)], [400 + i for i in range(30)]
    tuned = pd.concat(
        [
            rows("reinforce", "visual", slow, budget=2000),
            rows("reinforce", "visual_haptic", fast, budget=2000),
            rows("nac_standard", "visual", fast),
            rows("nac_standard", "visual_haptic", slow),
        ]
    )
    haptic = pd.concat(
        [rows("reinforce", "visual_haptic", fast, round="haptic", weight=w) for w in (0.0, 0.01)]
    )  # w = 0 is the control: outside the family
    table = claim_tests(tuned, haptic, **FAST)
    claim_1 = table[table.claim.str.startswith("1")].set_index("condition").verdict
    claim_2 = table[table.claim.str.startswith("2")].set_index("haptic_weight").verdict
    assert claim_1["visual"] == "supported"  # NAC 20-49 vs REINFORCE 400-429
    assert claim_1["visual_haptic"] == "not reproduced"  # the other way round
    assert claim_2[0.01] == "supported"  # VH 20-49 vs V 400-429, paired
    assert claim_2[0.0] == "control: no haptic term"
    m = table.p_holm.notna().sum()
    assert m == 3 and table.p.notna().sum() == 4
    tested = table[table.p_holm.notna()]
    assert (tested.p_holm >= tested.p).all() and tested.p_holm.max() <= 1.0
    assert tested.p_holm.min() == pytest.approx(min(1.0, m * tested.p.min()))


def test_the_haptic_ratio_is_one_for_identical_runs_and_halves_with_half_the_episodes():
    v = [100 + 10 * i for i in range(30)]
    tuned = rows("reinforce", "visual", v, budget=2000)
    haptic = pd.concat(
        [
            rows("reinforce", "visual_haptic", v, round="haptic", weight=0.0, budget=2000),
            rows(
                "reinforce",
                "visual_haptic",
                [e / 2 for e in v],
                round="haptic",
                weight=0.5,
                budget=2000,
            ),
        ]
    )
    ratios = haptic_ratios(tuned, haptic, **FAST).set_index("haptic_weight")
    assert ratios.loc[0.0, "ratio"] == 1.0 and ratios.loc[0.0, "ratio_low"] == 1.0
    assert ratios.loc[0.5, "ratio"] == pytest.approx(0.5)
    assert ratios.loc[0.5, "ratio_high"] < 1.0  # every pair halves: the CI excludes no effect
    assert not ratios.censored.any()
    never = rows("reinforce", "visual_haptic", [2000] * 30, round="haptic", weight=0.1, budget=2000)
    assert haptic_ratios(tuned, never, **FAST).censored.item()


def test_an_unfinished_round_names_its_jobs(tmp_path):
    (tmp_path / "plan.json").write_text(
        json.dumps({"jobs": [{}, {}], "settings": {}, "overrides": []})
    )
    (tmp_path / "0").mkdir()
    (tmp_path / "0" / "job.json").write_text("{}")
    with pytest.raises(IncompleteRoundError, match=r"job\(s\) 1 of 2 did not finish"):
        collect(tmp_path)


def test_the_baselines_beside_the_tuned_learners_are_ppo_and_cmaes_visual_at_the_horizon():
    pipeline = pd.concat(
        [
            rows("x", "visual", [100, 200, 1500], budget=2000).assign(agent=agent)
            for agent in ("ppo", "cmaes", "reinforce")
        ]
        + [rows("x", "visual_haptic", [100] * 3).assign(agent="ppo")]
    )
    table = baseline_rows(pipeline, horizon=1000, **FAST)
    assert sorted(table.learner) == ["cmaes", "ppo"] and set(table.condition) == {"visual"}
    # censored at the common horizon: the run at 1500 of 2000 has not learned by 1000
    assert (table.learned == 2 / 3).all() and (table.budget == 1000).all()
    assert (table.median_episodes == 200).all()
