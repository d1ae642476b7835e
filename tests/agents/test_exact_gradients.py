"""The estimators against the closed forms of the linear-Gaussian task (exact answers).

Under ``u = W x + sigma eps`` on :class:`LinearQuadraticTask` (no clipping)
the expected return J(W) and the episodic Fisher F(W) are exact
(:mod:`pushpath.tasks.lqr`); autograd of J gives grad J. Each Monte Carlo
estimate must match within ``Z`` standard errors computed from the sample
itself, and the standard errors must be small against the quantity (else
the test would have no power).
"""

from __future__ import annotations

import dataclasses

import pytest
import torch

from pushpath.agents import LinearGaussianPolicy, enac_natural_gradient, reinforce_gradient, rollout
from pushpath.tasks.lqr import LinearQuadraticTask, episodic_fisher, expected_return

DTYPE = torch.float64
Z = 4.0  # tolerance in standard errors
SIGMA, GAMMA, END_FACTOR = 0.4, 0.8, 10.0  # the study's gamma and r_end factor
K = torch.tensor([1.0, 0.01], dtype=DTYPE)  # the study's visual-haptic weights
GAIN = torch.tensor([[0.4, -0.3, 0.2], [-0.2, 0.5, -0.4]], dtype=DTYPE)  # W (A, S)
EPISODES = 100_000


@pytest.fixture(scope="module")
def task():
    base = LinearQuadraticTask.default(horizon=12, initial_std=0.2, action_limit=float("inf"))
    return dataclasses.replace(base, initial_mean=torch.tensor([0.6, -0.4, 0.3], dtype=DTYPE))


@pytest.fixture(scope="module")
def exact(task):
    gain = GAIN.clone().requires_grad_(True)
    value = expected_return(task, gain, SIGMA, K, GAMMA, END_FACTOR)
    (gradient,) = torch.autograd.grad(value, gain)
    fisher = episodic_fisher(task, GAIN, SIGMA)
    return {
        "J": value.detach(),
        "grad": gradient.reshape(-1),
        "fisher": fisher,
        "natural": torch.linalg.solve(fisher, gradient.reshape(-1)),
    }


@pytest.fixture(scope="module")
def episodes(task):
    generator = torch.Generator().manual_seed(1234)
    shape = (1, EPISODES)
    initial = torch.randn(*shape, 3, generator=generator, dtype=DTYPE)
    actions = torch.randn(*shape, task.horizon, 2, generator=generator, dtype=DTYPE)
    policy = LinearGaussianPolicy(3, 2, SIGMA)
    params = GAIN.reshape(1, -1)
    return rollout(task, policy, params, initial, actions, K.unsqueeze(0), GAMMA, END_FACTOR)


def standard_errors(samples: torch.Tensor) -> torch.Tensor:
    return samples.std(dim=0) / samples.shape[0] ** 0.5


def test_monte_carlo_return_matches_the_closed_form(episodes, exact):
    returns = episodes.returns[0]
    error = (returns.mean() - exact["J"]).abs()
    assert error < Z * standard_errors(returns.unsqueeze(-1))[0]


def test_reinforce_gradient_estimator_is_unbiased(episodes, exact):
    # a constant baseline (here the exact J) leaves the estimator unbiased and cuts its variance
    samples = reinforce_gradient(episodes.returns, episodes.eligibility, exact["J"].reshape(1))[0]
    mean, se = samples.mean(dim=0), standard_errors(samples)
    assert (mean - exact["grad"]).abs().max() / se.max() < Z, (mean, exact["grad"], se)
    assert se.max() < 0.05 * exact["grad"].abs().max()  # the test has power


def test_estimated_fisher_matches_the_analytic_one(episodes, exact):
    psi = episodes.eligibility[0]
    products = (psi.unsqueeze(-1) * psi.unsqueeze(-2)).reshape(EPISODES, -1)
    mean, se = products.mean(dim=0), standard_errors(products)
    truth = exact["fisher"].reshape(-1)
    assert ((mean - truth).abs() / se).max() < Z
    assert se.max() < 0.02 * truth.abs().max()


def test_enac_natural_gradient_matches_inverse_fisher_times_gradient(episodes, exact):
    psi, returns = episodes.eligibility, episodes.returns
    full = enac_natural_gradient(psi, returns, ridge=1e-9).natural_gradient[0]
    chunks = 20  # standard error of the full-batch estimate from 20 disjoint sub-batches
    parts = enac_natural_gradient(
        psi.reshape(chunks, -1, psi.shape[-1]), returns.reshape(chunks, -1), ridge=1e-9
    ).natural_gradient
    se = parts.std(dim=0) / chunks**0.5
    assert ((full - exact["natural"]).abs() / se).max() < Z, (full, exact["natural"], se)
    assert se.max() < 0.05 * exact["natural"].abs().max()


def test_enac_solution_is_the_least_squares_fit_of_returns(episodes):
    """(g_n, b) fit R_i ~ psi_i^T w + b: the slide's Q with sums is exact least squares."""
    psi, returns = episodes.eligibility[:, :200], episodes.returns[:, :200]
    result = enac_natural_gradient(psi, returns, ridge=0.0)
    design = torch.cat([psi[0], torch.ones(200, 1, dtype=DTYPE)], dim=1)
    solution = torch.linalg.lstsq(design, returns[0].unsqueeze(-1)).solution[:, 0]
    torch.testing.assert_close(result.natural_gradient[0], solution[:-1], rtol=1e-8, atol=1e-10)
    torch.testing.assert_close(result.baseline[0], solution[-1], rtol=1e-8, atol=1e-10)


def test_enac_ridge_is_ridge_regression_with_a_free_baseline(episodes):
    psi, returns, ridge = episodes.eligibility[:, :15], episodes.returns[:, :15], 0.3
    result = enac_natural_gradient(psi, returns, ridge=ridge)  # m = 15 < P + 1: needs the ridge
    m, p = psi.shape[1], psi.shape[2]
    design = torch.cat([psi[0], torch.ones(m, 1, dtype=DTYPE)], dim=1)
    penalty = torch.diag(torch.cat([torch.full((p,), m * ridge), torch.zeros(1)]).to(DTYPE))
    solution = torch.linalg.solve(design.T @ design + penalty, design.T @ returns[0])
    torch.testing.assert_close(result.natural_gradient[0], solution[:-1])
    torch.testing.assert_close(result.baseline[0], solution[-1])


def test_running_mean_baseline_shrinks_the_gradient_by_one_minus_h_n_over_n(episodes, exact):
    """Algorithm 1's b_j includes episode j: E[(r_j - b_j) e_j] = (1 - 1/j) grad J.

    Averaged over episodes 1..N at fixed parameters, the expected estimate is
    (1 - H_N / N) grad J, H_N the harmonic number (:mod:`pushpath.agents.reinforce`).
    """
    n = 10
    returns = episodes.returns[0].reshape(-1, n)  # replicas x N episodes, the same parameters
    eligibility = episodes.eligibility[0].reshape(-1, n, episodes.eligibility.shape[-1])
    baseline = returns.cumsum(dim=1) / torch.arange(1, n + 1, dtype=DTYPE)  # b_j after episode j
    per_episode = [
        reinforce_gradient(returns[:, j : j + 1], eligibility[:, j : j + 1], baseline[:, j])[:, 0]
        for j in range(n)
    ]
    replica_mean = torch.stack(per_episode, dim=1).mean(dim=1)  # (replicas, P)
    grad = exact["grad"]
    shrink = replica_mean @ grad / (grad @ grad)  # (replicas,): projection on the true gradient
    expected = 1.0 - sum(1.0 / j for j in range(1, n + 1)) / n  # 1 - H_10 / 10 = 0.7071
    se = float(standard_errors(shrink.unsqueeze(-1))[0])
    assert abs(float(shrink.mean()) - expected) < Z * se, (float(shrink.mean()), expected, se)
    assert 1.0 - expected > 2 * Z * se  # the test has power: an unbiased estimate would fail it
