"""The offline optimiser: CEM finds a known optimum, beats straight pushes, is deterministic."""

from __future__ import annotations

import dataclasses
import itertools

import pytest
import torch

from pushpath.metrics import cem_optimum, sequence_returns, straight_push_returns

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
