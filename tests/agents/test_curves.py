"""Learning curves, finals, divergence reporting and paths of notebooks 04 and 05."""

from __future__ import annotations

import types

import matplotlib
import numpy as np
import pandas as pd
import pytest
import torch
from scipy import stats

from pushpath.agents import Learners, mean_path, train_enac, train_reinforce
from pushpath.agents.curves import (
    first_and_last,
    mean_curves,
    path_frame,
    policy_diagnostics,
    smoothed,
    summarise,
    t_interval,
    train_reporting_divergence,
)
from pushpath.agents.plots import plot_curves, plot_paths

from .conftest import agent_config

matplotlib.use("Agg")


def synthetic_log(values: dict[tuple[str, int], list[float]]) -> pd.DataFrame:
    """A tidy log: ``(condition, seed) -> returns by episode``; visual outcome = return / 10."""
    rows = []
    for learner, ((condition, seed), returns) in enumerate(values.items()):
        for episode, value in enumerate(returns, start=1):
            rows.append(
                {
                    "condition": condition,
                    "seed": seed,
                    "learner": learner,
                    "episode": episode,
                    "return": value,
                    "visual_outcome": value / 10,
                }
            )
    return pd.DataFrame(rows)


def test_t_interval_is_students():
    values = np.array([1.0, 2.0, 4.0, 7.0])
    mean, low, high = t_interval(values, 0.95)
    half = stats.t.ppf(0.975, 3) * values.std(ddof=1) / 2.0
    assert mean == pytest.approx(3.5)
    assert (low, high) == pytest.approx((3.5 - half, 3.5 + half))
    assert np.isnan(t_interval(np.array([1.0]))[1])


def test_moving_average_stays_within_each_learner():
    log = synthetic_log({("a", 0): [0.0, 2.0, 4.0, 6.0], ("a", 1): [100.0, 100.0, 100.0, 100.0]})
    shuffled = log.sample(frac=1.0, random_state=0)
    smooth = smoothed(shuffled, "return", window=2).sort_index()
    assert smooth.tolist() == [0.0, 1.0, 3.0, 5.0, 100.0, 100.0, 100.0, 100.0]


def test_learning_curves_mean_and_band_over_seeds():
    log = synthetic_log(
        {
            ("visual", 0): [1.0, 3.0],
            ("visual", 1): [3.0, 5.0],
            ("visual", 2): [5.0, 10.0],
            ("visual_haptic", 0): [0.0, 0.0],
        }
    )
    curves = mean_curves(log, window=1)
    row = curves[
        (curves.condition == "visual") & (curves.metric == "return") & (curves.episode == 2)
    ].iloc[0]
    mean, low, high = t_interval(np.array([3.0, 5.0, 10.0]))
    assert (row["mean"], row.low, row.high, row.n_seeds) == pytest.approx((mean, low, high, 3))
    alone = curves[(curves.condition == "visual_haptic") & (curves.metric == "visual_outcome")]
    assert alone["mean"].tolist() == [0.0, 0.0] and alone.low.isna().all()
    smooth = mean_curves(log, values=["return"], window=2)
    last = smooth[(smooth.condition == "visual") & (smooth.episode == 2)].iloc[0]
    assert last["mean"] == pytest.approx(np.mean([2.0, 4.0, 7.5]))


def test_first_and_last_and_summary():
    log = synthetic_log({("v", 0): [0.0, 0.0, 1.0, 3.0], ("v", 1): [2.0, 2.0, 1.0, 1.0]})
    table = first_and_last(log, values=["return"], window=2)
    assert table["first"].tolist() == [0.0, 2.0]
    assert table["last"].tolist() == [2.0, 1.0]
    summary = summarise(table).iloc[0]
    assert summary.fraction_improved == 0.5
    assert summary.last_mean == pytest.approx(1.5)
    assert (summary.last_low, summary.last_high) == pytest.approx(t_interval([2.0, 1.0])[1:])


def test_diverging_learners_are_reported_and_the_others_unchanged(task):
    calm = types.SimpleNamespace(name="calm", k=[1.0, 0.0], end_factor=10.0, visual_unit="deg")
    wild = types.SimpleNamespace(name="wild", k=[1e6, 0.0], end_factor=10.0, visual_unit="deg")
    learners = Learners.grid([3, 4], [calm, wild])
    cfg = agent_config("reinforce", max_episodes=30, max_param_norm=50.0)
    result, diverged = train_reporting_divergence(train_reinforce, task, cfg, learners)
    assert sorted(diverged.seed) == [3, 4] and set(diverged.condition) == {"wild"}
    assert (diverged.episode >= 1).all() and (diverged.episode <= 30).all()
    assert diverged.reason.str.contains("parameter norm|return").all()
    assert result.learners.conditions == ("calm", "calm")
    alone = train_reinforce(task, cfg, learners.subset([0, 1]))
    pd.testing.assert_frame_equal(result.log, alone.log)


def test_all_diverged_gives_no_result(task, learners):
    cfg = agent_config("nac", max_episodes=30, max_param_norm=1e-3)
    result, diverged = train_reporting_divergence(train_enac, task, cfg, learners)
    assert result is None and len(diverged) == len(learners)
    assert (diverged.episode == 25).all()  # the update after the first batch passes the bound


def test_singular_fisher_is_reported(task, learners):
    cfg = agent_config("nac", max_episodes=10, ridge=0.0, batch_size=5)
    result, diverged = train_reporting_divergence(train_enac, task, cfg, learners)
    assert result is None
    assert set(diverged.error) == {"SingularFisherError"} and (diverged.episode == 1).all()


def test_paths_and_diagnostics(task, learners):
    cfg = agent_config("reinforce", max_episodes=5)
    result = train_reinforce(task, cfg, learners)
    paths = path_frame(task, result)
    assert len(paths) == len(learners) * (task.horizon + 1)
    assert paths[paths.step == 0].r_stepV.isna().all()
    assert paths[paths.step > 0].r_stepV.notna().all()
    first = paths[paths.learner == 1].sort_values("step")
    states = mean_path(task, result.policy, result.params).states[1, 0]
    np.testing.assert_allclose(first[["theta_deg", "alpha_deg", "length_mm"]], states)
    diagnostics = policy_diagnostics(task, result)
    assert len(diagnostics) == len(learners)
    assert diagnostics.saturated_units.between(0, 1).all()
    assert diagnostics.mean_outside_box.between(0, 1).all()
    assert (diagnostics.mean_beyond_2sigma <= diagnostics.mean_outside_box).all()
    norms = torch.linalg.vector_norm(result.params, dim=1).numpy()
    np.testing.assert_allclose(diagnostics.final_param_norm, norms)
    enac = train_enac(task, agent_config("nac", max_episodes=5), learners)
    assert policy_diagnostics(task, enac).saturated_units.isna().all()


def test_figures_draw(task, learners):
    log = synthetic_log({("v", 0): [0.0, 1.0, 2.0], ("v", 1): [1.0, 1.0, 3.0]})
    fig = plot_curves(mean_curves(log, window=2), {"return": "return", "visual_outcome": "visual"})
    assert len(fig.axes) == 2
    landscape = pd.DataFrame(
        {
            "theta_deg": [0.0, 10.0, 0.0, 10.0],
            "alpha_deg": [0.0, 0.0, 10.0, 10.0],
            "r_stepV": [0.0, 1.0, -1.0, 0.5],
        }
    )
    paths = pd.DataFrame(
        {
            "condition": "v",
            "learner": 0,
            "step": [0, 1],
            "theta_deg": [0.0, 5.0],
            "alpha_deg": [0.0, 5.0],
        }
    )
    fig = plot_paths(landscape, paths)
    assert len(fig.axes) == 2  # one panel and its colour bar


def test_figure_words_name_conditions_and_fields_without_underscores():
    from pushpath.agents.plots import facet_title, words

    assert words("visual_haptic") == "visual-haptic" and words("scale_free") == "scale free"
    assert words(0.0005) == "0.0005"
    assert facet_title("condition", "visual_haptic") == "visual-haptic reward"
    assert facet_title("batch_size", 15) == "batch size = 15"
