"""The offline optimiser: CEM finds a known optimum, beats straight pushes, is deterministic."""

from __future__ import annotations

import dataclasses
import itertools

import pandas as pd
import pytest
import torch

from pushpath.metrics import (
    cem_optimum,
    sequence_returns,
    straight_push_returns,
    study_returns,
    visual_outcome_optimum,
)

from ..counting import RewardRowCounter

GAMMA, END = 0.8, 10.0
NORMALISED_TOLERANCE = 0.01  # CEM's gap to the optimum, as a fraction of R_opt - R(straight push)
K = {"visual": [1.0, 0.0], "visual_haptic": [1.0, 0.01]}


@pytest.mark.parametrize("condition", ["visual", "visual_haptic"])
def test_cem_reaches_the_known_lqr_optimum(lqr, lqr_optimum, cfg, condition):
    k = K[condition]
    exact = lqr_optimum(lqr, k)
    assert exact.abs().max() < lqr.action_high[0]  # inside the box: the closed form holds
    best, _, _ = sequence_returns(lqr, exact[None], torch.tensor(k), GAMMA, END)
    zero, _, _ = sequence_returns(
        lqr, torch.zeros(1, lqr.horizon, 2, dtype=torch.float64), torch.tensor(k), GAMMA, END
    )
    optimum = cem_optimum(lqr, k, GAMMA, END, cfg.metrics)

    gap = (float(best) - optimum.nominal_return) / (float(best) - float(zero))
    assert 0.0 <= gap < NORMALISED_TOLERANCE  # measured: ~3e-3 with the default settings
    assert optimum.nominal_return <= float(best) + 1e-12  # nothing beats the exact optimum
    assert (optimum.actions.abs() <= lqr.action_high[0]).all()
    history = optimum.history
    assert list(history["iteration"]) == list(range(1, cfg.metrics.cem_iterations + 1))
    assert history["best_return"].is_monotonic_increasing
    assert history["best_return"].iloc[-1] == pytest.approx(optimum.nominal_return)


@pytest.mark.slow
def test_plain_cem_stalls_where_smoothed_cem_does_not(lqr, lqr_optimum, cfg):
    """Why cem_smoothing < 1: plain CEM collapses early on the badly conditioned return."""
    k = K["visual"]
    exact = lqr_optimum(lqr, k)
    best = float(sequence_returns(lqr, exact[None], torch.tensor(k), GAMMA, END)[0])
    plain = cem_optimum(lqr, k, GAMMA, END, dataclasses.replace(cfg.metrics, cem_smoothing=1.0))
    smoothed = cem_optimum(lqr, k, GAMMA, END, cfg.metrics)
    assert best - smoothed.nominal_return < 0.5 * (best - plain.nominal_return)


def test_cem_is_deterministic_for_a_seed(lqr, cfg):
    small = dataclasses.replace(cfg.metrics, cem_iterations=20, cem_population=32)
    a = cem_optimum(lqr, K["visual"], GAMMA, END, small)
    b = cem_optimum(lqr, K["visual"], GAMMA, END, small)
    c = cem_optimum(lqr, K["visual"], GAMMA, END, dataclasses.replace(small, cem_seed=1))
    assert torch.equal(a.actions, b.actions) and a.history.equals(b.history)
    assert not torch.equal(a.actions, c.actions)


@pytest.mark.parametrize("condition", ["visual", "visual_haptic"])
@pytest.mark.slow
def test_cem_beats_or_equals_the_best_straight_push_on_the_synthetic_surrogate(
    rbfn_task, cfg, condition
):
    k = K[condition]
    angles = torch.deg2rad(torch.arange(-60.0, 61.0, 15.0, dtype=torch.float64))
    grid = torch.tensor(
        list(itertools.product(angles.tolist(), angles.tolist())), dtype=torch.float64
    )
    straight = straight_push_returns(rbfn_task, grid, k, GAMMA, END)
    optimum = cem_optimum(rbfn_task, k, GAMMA, END, cfg.metrics)
    best_straight = float(straight.max())
    # measured: CEM beats it by ~0.14 (about 0.1%), bending alpha by a few degrees
    assert optimum.nominal_return >= best_straight - 1e-3 * abs(best_straight)
    assert optimum.nominal_return > best_straight  # strictly better here: report "beats"
    final = optimum.states[-1]
    assert float(final[2]) == pytest.approx(rbfn_task.p_max_mm, rel=1e-2)  # pushes all the way
    assert torch.isfinite(torch.tensor(optimum.expected_return))


@pytest.mark.parametrize("task_name", ["lqr", "rbfn_task"])
def test_returns_of_the_task_outcome_alone_ask_the_reward_model_at_the_last_state_only(
    request, task_name
):
    """k = 0: the return is end_factor r_stepV(x_H), the same numbers as the full rollout's,
    with the reward model asked for N rows, not N H."""
    task = request.getfixturevalue(task_name)
    generator = torch.Generator().manual_seed(5)
    n = 64
    actions = torch.randn(n, task.horizon, task.action_dim, generator=generator)
    actions = actions.to(torch.float64) * task.action_high
    noise = torch.randn(n, task.state_dim, generator=generator, dtype=torch.float64)
    zero = torch.zeros(2, dtype=torch.float64)
    full, _, rewards = sequence_returns(task, actions, zero, GAMMA, END, noise)
    counted = RewardRowCounter(task)
    fast = study_returns(counted, actions, zero, GAMMA, END, noise)
    assert counted.rows == n
    torch.testing.assert_close(fast, full, rtol=1e-15, atol=0)
    torch.testing.assert_close(fast, END * rewards[:, -1, 0], rtol=1e-15, atol=0)
    # k != 0: every step's reward counts, so every step is asked
    counted.rows = 0
    weighted = study_returns(counted, actions, torch.tensor(K["visual"]), GAMMA, END, noise)
    assert counted.rows == n * task.horizon
    expected, _, _ = sequence_returns(task, actions, torch.tensor(K["visual"]), GAMMA, END, noise)
    torch.testing.assert_close(weighted, expected, rtol=1e-15, atol=0)


def test_the_task_outcome_optimum_is_the_one_the_full_rollouts_find(rbfn_task, cfg):
    """visual_outcome_optimum's shortcut changes no number of its search (same history, same
    best sequence as CEM on a task without ``advance``)."""

    class WithoutAdvance:
        def __init__(self, task):
            self.task = task

        def __getattr__(self, name):
            if name == "advance":
                raise AttributeError(name)
            return getattr(self.task, name)

    small = dataclasses.replace(cfg.metrics, cem_iterations=15, cem_population=48)
    fast = visual_outcome_optimum(rbfn_task, small)
    full = visual_outcome_optimum(WithoutAdvance(rbfn_task), small)
    torch.testing.assert_close(fast.actions, full.actions, rtol=1e-15, atol=0)
    pd.testing.assert_frame_equal(fast.history, full.history, rtol=1e-15)
    assert fast.expected_return == pytest.approx(full.expected_return, rel=1e-15)
