"""Notebook 03's step: the fit's report functions, the reward-term scales, the run."""

from __future__ import annotations

import json
import math
from types import SimpleNamespace

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
import torch

from pushpath.config import ConfigFamily
from pushpath.results import Results
from pushpath.steps import rbfn
from pushpath.surrogate import RBFNPushTask
from pushpath.tasks import StudyReturn

from .conftest import TINY_GRID

pytestmark = pytest.mark.slow  # fits on the tiny density grid pushed in pybullet

TINY_FIT = [
    "rbfn.centre_counts=[8]",
    "rbfn.betas=[1.0]",
    "rbfn.ridges=[1.0e-4]",
    "rbfn.interpolator_smoothings=[0.0]",
    "rbfn.surface_depths_mm=[4.0,14.0]",
    "rbfn.surface_step_deg=30.0",
    "rbfn.term_episodes=64",
]


class ConstantTask:
    """H = 3 steps that always reward [2, -3] (visual, haptic): terms by hand."""

    horizon = 3
    action_low = torch.zeros(2, dtype=torch.float64)
    action_high = torch.ones(2, dtype=torch.float64)

    def reset(self, noise):
        return torch.zeros_like(noise)

    def step(self, states, actions):
        reward = torch.tensor([2.0, -3.0], dtype=torch.float64).expand(len(states), 2)
        return states, reward


def test_random_policy_terms_by_hand():
    rewards = rbfn.random_policy_step_rewards(ConstantTask(), episodes=4, seed=0)
    terms = rbfn.terms_frame(StudyReturn([1.0, 0.01], 0.5, 10.0), rewards)
    # weights of steps 1..3: gamma^2, gamma^1, 0 (the last step enters through r_end)
    assert terms.visual_steps.tolist() == [2.0 * 0.75] * 4
    assert terms.haptic_steps.tolist() == pytest.approx([0.01 * -3.0 * 0.75] * 4)
    assert terms.end.tolist() == [20.0] * 4


def test_term_scales_in_rad_are_the_deg_visual_terms_times_pi_over_180():
    rewards = torch.tensor([[[2.0, -3.0], [4.0, -1.0]], [[6.0, -5.0], [8.0, 0.0]]])  # (2, H=2, 2)
    returns = {
        "deg": StudyReturn([1.0, 0.01], 0.5, 10.0),
        "rad": StudyReturn([math.pi / 180, 0.01], 0.5, 10.0 * math.pi / 180),
    }
    scales = rbfn.term_scales(returns, {"random": rewards}).set_index(["unit", "term"])
    for term in ("visual_steps", "end"):
        assert scales.loc[("rad", term), "mean"] == pytest.approx(
            scales.loc[("deg", term), "mean"] * math.pi / 180
        )
    assert scales.loc[("rad", "haptic_steps"), "std"] == scales.loc[("deg", "haptic_steps"), "std"]
    # end = 10 r_stepV(x_H): episodes end at 4 and 8 deg
    assert scales.loc[("deg", "end"), "mean"] == 60.0
    assert scales.loc[("deg", "end"), "std"] == pytest.approx(np.std([40.0, 80.0], ddof=1))


def test_haptic_over_visual_is_a_ratio_of_mean_magnitudes():
    terms = pd.DataFrame(
        {"visual_steps": [1.0, -3.0], "haptic_steps": [-2.0, -4.0], "end": [4.0, 0.0]}
    )
    assert rbfn.haptic_over_visual(terms) == 3.0 / (2.0 + 2.0)


def test_cv_curves_keep_each_approximators_best_ridge():
    table = pd.DataFrame({"ridge": [1e-4, 1e-2, 1e-4], "n_centres": [8, 8, 16], "cv_rmse": 1.0})
    search = SimpleNamespace(table=table, best=SimpleNamespace(ridge=1e-4))
    curves = rbfn.cv_curves(SimpleNamespace(searches={"visual": search, "pk1": search}))
    assert curves.approximator.tolist() == ["visual", "visual", "pk1", "pk1"]
    assert curves.n_centres.tolist() == [8, 16, 8, 16]


def test_ratio_and_scale_lines_follow_the_configured_goal_and_range():
    comparison = pd.DataFrame(
        {"output": ["yaw_deg", "yaw_deg", "pk1"], "rbfn_vs_best": [1.05, 1.05, 1.2]}
    )
    result = rbfn.RBFNResult(
        {"n_valid": 17, "n_rows": 18, "pk_ref": [2012.04, 2139.8, 2135.44]},
        *[None] * 3,
        comparison,
        pd.DataFrame({"theta_deg": [0.0, 15.0], "alpha_deg": [5.0, -5.0], "r_stepV": [1.0, 2.5]}),
        None,
        None,
        1.10,
        (0.1, 10.0),
        {"haptic_over_visual_random": 0.05},
    )
    assert rbfn.rmse_ratios(comparison).to_dict() == {"yaw_deg": 1.05, "pk1": 1.2}
    assert result.ratio_lines() == [
        "yaw_deg: RBFN RMSE / best baseline RMSE = 1.05 (within 10% of the best)",
        "pk1: RBFN RMSE / best baseline RMSE = 1.20 (NOT within 10% of the best)",
    ]
    assert result.best_push_line().startswith("best straight push for the desired rotation: ")
    assert "theta=15, alpha=-5 deg -> r_stepV=2.50 deg" in result.best_push_line()
    assert result.data_line() == "17 valid of 18 pushes; pK' = [2012.  2139.8 2135.4]"
    assert result.scale_lines()[1] == "NOT comparable: one term dominates"


@pytest.fixture(scope="module")
def fitted(density_run, tmp_path_factory):
    _, density_out, _ = density_run
    family = ConfigFamily([*TINY_GRID, *TINY_FIT, "reward.k=[1.0,0.05]"])
    root = tmp_path_factory.mktemp("rbfn")
    out = Results(root, density_out.root)
    return family, out, rbfn.run(family, out)


def test_run_writes_surrogate_tables_data_and_metrics(fitted):
    _, out, result = fitted
    root = out.root
    assert (root / "surrogate" / "rbfn.pt").is_file()
    comparison = pd.read_csv(root / "tables" / "rbfn_vs_baselines.csv")
    assert set(comparison.method) == {
        "rbfn",
        "scipy RBFInterpolator (smoothing 0)",
        "scikit-learn GP",
    }
    yaw = pd.read_csv(root / "data" / "rbfn_surface_yaw.csv")
    assert sorted(yaw.theta_deg.unique()) == [-60.0, -30.0, 0.0, 30.0, 60.0]
    assert yaw.groupby("depth_mm").extrapolated.first().to_dict() == {4.0: False, 14.0: True}
    assert (root / "data" / "rbfn_surface_pk1.csv").is_file()
    metrics = json.loads((root / "metrics" / "rbfn.json").read_text())
    assert metrics == result.metrics
    assert metrics["rbfn_vs_best_max"] == comparison.rbfn_vs_best.max()
    assert set(result.hyper) == {"visual", "pk1", "pk2", "pk4"}


def test_reward_k_override_reaches_the_return_terms(fitted):
    family, _, result = fitted
    cfg = family.cfg
    task = RBFNPushTask.from_config(result.surrogate, cfg)
    rewards = rbfn.random_policy_step_rewards(task, cfg.rbfn.term_episodes, cfg.seed)
    study_k = [1.0, 0.01]  # the default unit: deg, r_stepV unscaled
    at_study_k = rbfn.terms_frame(
        StudyReturn(study_k, cfg.agent.gamma, cfg.reward.end_factor), rewards
    )
    assert len(result.terms) == 64
    assert result.terms.haptic_steps.to_numpy() == pytest.approx(
        5.0 * at_study_k.haptic_steps.to_numpy(), rel=1e-12
    )
    pd.testing.assert_series_equal(result.terms.visual_steps, at_study_k.visual_steps)


def test_the_term_scales_cover_both_units_and_policies(fitted):
    _, out, result = fitted
    scales = pd.read_csv(out.root / "tables" / "rbfn_return_term_scales.csv")
    assert set(scales.unit) == {"rad", "deg"} and set(scales.policy) == {"random", "task optimum"}
    pd.testing.assert_frame_equal(scales, result.scales, check_dtype=False)


def test_figures_redraw_from_the_written_files(fitted):
    _, out, _ = fitted
    figures = rbfn.figures(out)
    assert set(figures) == {
        "rbfn_cv_curves",
        "rbfn_parity",
        "rbfn_surface_yaw",
        "rbfn_surface_pk1",
        "rbfn_reward_landscape_r_stepV",
        "rbfn_reward_landscape_r_stepH",
    }
    titles = [ax.get_title() for ax in figures["rbfn_surface_yaw"].axes if ax.get_title()]
    assert titles == ["depth = 4 mm", "depth = 14 mm (extrapolation)"]
    for fig in figures.values():
        plt.close(fig)


def test_an_agent_or_reward_change_reruns_the_step_but_not_the_fit(fitted, tmp_path, monkeypatch):
    """The fit reads neither the agent nor the reward: a run that changes them loads it from
    .cache/surrogate, with the same surrogate, report and comparison; an rbfn change refits."""
    family, out, result = fitted
    frame, meta = rbfn.load_dataset(out.input("data"), family.cfg)
    fits = []
    real_fit = rbfn.fit_surrogate
    monkeypatch.setattr(rbfn, "fit_surrogate", lambda *a, **k: fits.append(1) or real_fit(*a, **k))

    other = ConfigFamily([*family.overrides, "agent=nac", "reward=visual_haptic"])
    surrogate, report, comparison = rbfn.fit_and_compare(other, frame, meta)
    assert fits == []  # loaded: the fixture's run fitted the same data with the same rbfn
    pd.testing.assert_frame_equal(comparison, result.comparison)
    pd.testing.assert_frame_equal(report.scores, result.report.scores)
    x = torch.tensor([[10.0, -5.0, 8.0]], dtype=torch.float64)
    assert torch.equal(surrogate.visual(x), result.surrogate.visual(x))

    refit = ConfigFamily([*family.overrides, "rbfn.ridges=[1.0e-3]"])
    rbfn.fit_and_compare(refit, frame, meta)
    assert fits == [1]
