"""'Episodes before learned': hand-made logs with known answers, censoring, R_init."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest
import torch

from pushpath.agents import Learners, evaluate, train_enac
from pushpath.metrics import (
    RESULT_COLUMNS,
    cem_optimum,
    episodes_before_learned,
    first_kept,
    first_learned,
    learned_by_setting,
    normalised_curves,
    normalised_outcomes,
    outcome_curves,
    reference_returns,
    task_outcome_learned,
    trailing_mean,
    visual_outcome_optimum,
    visual_outcome_summary,
)


def make_log(runs: dict[tuple[str, str, int], list[float]]) -> pd.DataFrame:
    rows = []
    for learner, ((agent, condition, seed), returns) in enumerate(runs.items()):
        for episode, value in enumerate(returns, start=1):
            rows.append(
                dict(
                    agent=agent,
                    condition=condition,
                    seed=seed,
                    learner=learner,
                    episode=episode,
                    update=episode,
                    visual_outcome=value / 20.0,
                    **{"return": value},
                )
            )
    return pd.DataFrame(rows)


def references(keys, r_init=0.0, r_opt=10.0) -> pd.DataFrame:
    return pd.DataFrame(
        [dict(agent=a, condition=c, seed=s, r_init=r_init, r_opt=r_opt) for a, c, s in keys]
    )


def test_trailing_mean_uses_full_windows_only():
    values = np.array([1.0, 2.0, 3.0, 4.0])
    np.testing.assert_allclose(trailing_mean(values, 3), [np.nan, np.nan, 2.0, 3.0])
    assert np.isnan(trailing_mean(values, 5)).all()


def test_first_learned_by_hand():
    # normalised 0, .5, .9, 1, 1 -> trailing means (w=2): -, .25, .7, .95, 1 -> episode 4
    assert first_learned(np.array([0.0, 0.5, 0.9, 1.0, 1.0]), 0.9, 2) == 4
    assert first_learned(np.array([0.0, 0.5, 0.9, 1.0, 1.0]), 0.9, 1) == 3
    assert first_learned(np.array([0.0, 0.5, 0.5]), 0.9, 2) is None


def test_episodes_before_learned_with_a_censored_run():
    runs = {
        ("nac", "visual", 0): [0, 5, 9, 10, 10, 10],  # normalised = R / 10: learned at 4 (w=2)
        ("nac", "visual", 1): [0, 2, 3, 4, 5, 6],  # never: censored at the budget, 6
        ("reinforce", "visual", 0): [10, 10, 0, 0, 0, 0],  # learned at 2, then forgotten
    }
    log = make_log(runs)
    result = episodes_before_learned(log, references(runs), threshold=0.9, window=2)
    assert list(result.columns) == list(RESULT_COLUMNS)
    assert len(result) == 3  # the censored run is kept
    by = result.set_index(["agent", "seed"])
    assert by.loc[("nac", 0), "episodes_before_learned"] == 4 and by.loc[("nac", 0), "learned"]
    assert by.loc[("nac", 1), "episodes_before_learned"] == 6
    assert not by.loc[("nac", 1), "learned"] and by.loc[("nac", 1), "budget"] == 6
    assert by.loc[("reinforce", 0), "episodes_before_learned"] == 2
    assert by.loc[("nac", 1), "final_normalised"] == pytest.approx(0.55)
    assert by.loc[("nac", 0), "final_visual_outcome"] == pytest.approx(0.5)
    assert by.loc[("nac", 0), "initial_visual_outcome"] == pytest.approx(0.125)


def test_every_setting_gets_its_own_answer_from_one_pass():
    runs = {
        ("nac", "visual", 0): [0, 5, 9, 10, 10, 10],  # normalised R / 10
        ("nac", "visual", 1): [0, 8, 8, 9, 0, 0],
    }
    settings = [(0.9, 1), (0.9, 2), (0.8, 1), (0.75, 3)]
    tables = learned_by_setting(make_log(runs), references(runs), settings)
    assert list(tables) == settings
    episodes = {s: t.set_index("seed").episodes_before_learned.tolist() for s, t in tables.items()}
    # by hand: seed 0 reaches .9 at 3 (w=1), its 2-mean at 4, .8 at 3, its 3-mean (.8) at 4;
    # seed 1: .9 at 4 (w=1), 2-means .4 .8 .85 .45 0 never reach .9 (censored at 6),
    # .8 at 2, 3-means .53 .83 .57 .3 first reach .75 at 4
    assert episodes == {(0.9, 1): [3, 4], (0.9, 2): [4, 6], (0.8, 1): [3, 2], (0.75, 3): [4, 4]}
    final = {s: t.final_normalised.round(4).tolist() for s, t in tables.items()}
    assert final[(0.9, 2)] == [1.0, 0.0] and final[(0.75, 3)] == [1.0, 0.3]


def test_normalisation_uses_each_learners_references():
    runs = {("nac", "visual", 0): [5, 5, 5], ("nac", "visual_haptic", 0): [5, 5, 5]}
    refs = pd.DataFrame(
        [
            dict(agent="nac", condition="visual", seed=0, r_init=0.0, r_opt=5.0),
            dict(agent="nac", condition="visual_haptic", seed=0, r_init=0.0, r_opt=10.0),
        ]
    )
    result = episodes_before_learned(make_log(runs), refs, 0.9, 1).set_index("condition")
    assert result.loc["visual", "learned"] and not result.loc["visual_haptic", "learned"]
    assert result.loc["visual_haptic", "final_normalised"] == pytest.approx(0.5)


def test_missing_or_degenerate_references_raise():
    runs = {("nac", "visual", 0): [1, 2, 3]}
    with pytest.raises(ValueError, match="no R_init"):
        episodes_before_learned(make_log(runs), references([("nac", "visual", 9)]), 0.9, 1)
    with pytest.raises(ValueError, match="already optimal"):
        episodes_before_learned(make_log(runs), references(runs, 1.0, 1.0), 0.9, 1)


def test_learning_curves_and_visual_summary():
    runs = {("nac", "visual", s): [0, 5, 10, 10] for s in range(3)}
    log = make_log(runs)
    curves = normalised_curves(log, references(runs), window=2)
    assert len(curves) == 4 and (curves["n_seeds"] == 3).all()
    np.testing.assert_allclose(curves["normalised_median"], [0, 0.5, 1, 1])
    np.testing.assert_allclose(curves["normalised_ma_median"], [np.nan, 0.25, 0.75, 1])
    summary = visual_outcome_summary(log, window=2)
    np.testing.assert_allclose(summary["change"], [0.5 - 0.125] * 3)


def test_reference_returns_on_a_trained_batch(cfg, lqr, rewards):
    """R_init is the Monte Carlo return of the initial policy; the ceiling is below R_opt."""
    agent = dataclasses.replace(load_nac(), max_episodes=50)
    learners = Learners.grid([1, 2], rewards)
    result = train_enac(lqr, agent, learners)
    metrics = dataclasses.replace(cfg.metrics, eval_episodes=200, cem_iterations=50)
    optima = {r.name: cem_optimum(lqr, r.k, agent.gamma, r.end_factor, metrics) for r in rewards}
    refs = reference_returns(result, lqr, optima, agent.gamma, metrics)
    expected = evaluate(
        lqr,
        result.policy,
        result.initial_params,
        learners.reward_weights,
        agent.gamma,
        learners.end_factor,
        200,
        metrics.eval_seed,
    )
    np.testing.assert_allclose(refs["r_init"], expected.numpy())
    assert list(refs["condition"]) == list(learners.conditions)
    assert (refs["r_opt"] > refs["r_init"]).all()
    assert (refs["r_ceiling"] < refs["r_opt"]).all() and (refs["attainable"] < 1).all()
    table = episodes_before_learned(result.log, refs, 0.9, 10)
    assert len(table) == 4 and (table["budget"] == 50).all()
    assert torch.isfinite(torch.tensor(table["final_normalised"].to_numpy())).all()


def load_nac():
    from pushpath.config import load_config

    return load_config(["agent=nac"]).agent


def evaluations_of(values_by_seed, agent="nac", condition="visual", every=25):
    """An evaluations frame: seed -> visual outcomes at episodes 0, every, ..."""
    rows = [
        {
            "agent": agent,
            "condition": condition,
            "seed": seed,
            "episode": i * every,
            "visual_outcome": v,
        }
        for seed, values in values_by_seed.items()
        for i, v in enumerate(values)
    ]
    return pd.DataFrame(rows)


def test_task_outcome_learned_needs_the_threshold_kept_for_eval_keep_evaluations():
    # optimum 10, initial 0: normalised = value / 10
    evaluations = evaluations_of(
        {
            0: [0, 9.5, 5, 9.2, 9.6, 9.9, 9.0],  # 25 is not kept; 75 is (75, 100, 125)
            1: [0, 2, 4, 6, 8, 9.5, 9.5],  # reached at 125, only one later evaluation: censored
            2: [2, 10, 10, 10, 10, 10, 10],  # initial 2: normalised (v - 2) / 8, learned at 25
        }
    )
    table = task_outcome_learned(evaluations, 10.0, threshold=0.9, keep=2).set_index("seed")
    assert table.loc[0, "episodes_before_learned"] == 75 and table.loc[0, "learned"]
    assert table.loc[1, "episodes_before_learned"] == 150 and not table.loc[1, "learned"]
    assert table.loc[2, "episodes_before_learned"] == 25
    assert table.loc[0, "final_outcome"] == pytest.approx(0.9)
    assert table.loc[1, "auc_outcome"] == pytest.approx(np.mean([0, 2, 4, 6, 8, 9.5, 9.5]) / 10)
    assert table.loc[2, "initial_visual_outcome"] == 2.0
    assert (table.budget == 150).all() and (table.optimum_visual_outcome == 10.0).all()


def test_task_outcome_reads_final_and_auc_at_the_horizon():
    evaluations = evaluations_of({0: [0, 5, 10, 10, 10]})
    table = task_outcome_learned(evaluations, 10.0, threshold=0.9, keep=0, horizon=50)
    assert table.final_outcome.item() == 1.0 and table.auc_outcome.item() == pytest.approx(0.5)
    assert table.episodes_before_learned.item() == 50 and table.budget.item() == 100


def test_first_kept_with_keep_zero_is_the_first_hit():
    assert first_kept(np.array([0.1, 0.95, 0.2]), 0.9, 0) == 1
    assert first_kept(np.array([0.1, 0.95, 0.2]), 0.9, 1) is None
    assert first_kept(np.array([0.95]), 0.9, 1) is None


def test_a_learner_at_the_optimum_from_the_start_is_refused():
    with pytest.raises(ValueError, match="already at the optimum"):
        normalised_outcomes(evaluations_of({0: [10.0, 10.0]}), 10.0)


def test_a_learner_without_an_initial_evaluation_is_refused():
    evaluations = evaluations_of({0: [1.0, 2.0]}).assign(episode=[25, 50])
    with pytest.raises(ValueError, match="episode 0"):
        normalised_outcomes(evaluations, 10.0)


def test_outcome_curves_give_the_median_over_seeds():
    curves = outcome_curves(evaluations_of({0: [0, 2], 1: [0, 4], 2: [0, 9]}), 10.0)
    last = curves[curves.episode == 25].iloc[0]
    assert last.n_seeds == 3 and last.normalised_median == pytest.approx(0.4)
    assert last.visual_outcome_median == 4.0


@pytest.mark.slow
def test_the_visual_outcome_optimum_is_the_best_end_rotation(rbfn_task, cfg):
    optimum = visual_outcome_optimum(rbfn_task, cfg.metrics)
    assert optimum.nominal_return == pytest.approx(optimum.visual_outcome, abs=1e-12)
    assert optimum.visual_outcome >= float(
        rbfn_task.step_rewards(rbfn_task.reset(torch.zeros(1, 3, dtype=torch.float64)))[0, 0]
    )
