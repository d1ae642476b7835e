"""grad log pi of every policy against torch autograd and central finite differences."""

from __future__ import annotations

import math

import pytest
import torch

from pushpath.agents import (
    LinearGaussianPolicy,
    MLPGaussianPolicy,
    RBFGaussianPolicy,
    rbf_centres,
)

DTYPE = torch.float64
LOW = torch.tensor([-1.0, -0.5, 0.0], dtype=DTYPE)
HIGH = torch.tensor([1.0, 0.5, 10.0], dtype=DTYPE)


def policies():
    return {
        "linear": LinearGaussianPolicy(3, 2, sigma=0.3),
        "rbf": RBFGaussianPolicy(LOW, HIGH, n_features=10, action_dim=2, sigma=0.2),
        "mlp": MLPGaussianPolicy(LOW, HIGH, hidden_units=8, action_dim=2, sigma=0.4),
    }


def sample(policy, learners=3, episodes=4, seed=0):
    generator = torch.Generator().manual_seed(seed)
    params = torch.randn(learners, policy.n_params, generator=generator, dtype=DTYPE)
    states = LOW + (HIGH - LOW) * torch.rand(
        learners, episodes, 3, generator=generator, dtype=DTYPE
    )
    actions = torch.randn(learners, episodes, 2, generator=generator, dtype=DTYPE)
    return params, states, actions


@pytest.mark.parametrize("name", ["linear", "rbf", "mlp"])
def test_grad_log_prob_matches_autograd(name):
    policy = policies()[name]
    params, states, actions = sample(policy)
    expected = torch.zeros(*actions.shape[:2], policy.n_params, dtype=DTYPE)
    for learner in range(params.shape[0]):
        for episode in range(actions.shape[1]):

            def log_prob(theta, learner=learner, episode=episode):
                return policy.log_prob(
                    theta.unsqueeze(0),
                    states[learner : learner + 1, episode : episode + 1],
                    actions[learner : learner + 1, episode : episode + 1],
                )[0, 0]

            expected[learner, episode] = torch.func.grad(log_prob)(params[learner])
    got = policy.grad_log_prob(params, states, actions)
    torch.testing.assert_close(got, expected, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("name", ["linear", "rbf", "mlp"])
def test_grad_log_prob_matches_finite_differences(name):
    policy = policies()[name]
    params, states, actions = sample(policy, seed=1)
    step = 1e-6
    got = policy.grad_log_prob(params, states, actions)
    for p in range(policy.n_params):
        shift = torch.zeros_like(params)
        shift[:, p] = step
        difference = policy.log_prob(params + shift, states, actions) - policy.log_prob(
            params - shift, states, actions
        )
        torch.testing.assert_close(got[..., p], difference / (2 * step), rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("name", ["linear", "rbf", "mlp"])
def test_act_samples_around_the_mean_and_scores_the_unclipped_sample(name):
    policy = policies()[name]
    params, states, eps = sample(policy, seed=2)
    actions, score = policy.act(params, states, eps)
    torch.testing.assert_close(actions, policy.mean(params, states) + policy.sigma * eps)
    torch.testing.assert_close(score, policy.grad_log_prob(params, states, actions))


def test_log_prob_is_the_gaussian_density():
    policy = policies()["mlp"]
    params, states, actions = sample(policy, seed=3)
    mean = policy.mean(params, states)
    density = torch.distributions.Normal(mean, policy.sigma).log_prob(actions).sum(-1)
    torch.testing.assert_close(policy.log_prob(params, states, actions), density)


def test_rbf_features_are_normalised_and_centred_in_the_box():
    policy = policies()["rbf"]
    _, states, _ = sample(policy)
    features = policy.features(states)
    torch.testing.assert_close(features.sum(-1), torch.ones(features.shape[:-1], dtype=DTYPE))
    far = policy.features(torch.full((1, 1, 3), 1e6, dtype=DTYPE))  # no 0/0 far outside
    assert torch.isfinite(far).all()
    centres, width = rbf_centres(10, 3)
    assert centres.shape == (10, 3) and centres.abs().max() < 1.0
    assert 0.5 < width < 1.0 and math.isclose(width, policy.width)


def test_mlp_initialisation_follows_torch_linear_bounds():
    policy = policies()["mlp"]
    params = policy.initial_params(torch.Generator().manual_seed(0)).unsqueeze(0)
    w1, b1, w2, b2 = policy.unpack(params)
    assert w1.abs().max() <= 1 / math.sqrt(3) and b1.abs().max() <= 1 / math.sqrt(3)
    assert w2.abs().max() <= 1 / math.sqrt(8) and b2.abs().max() <= 1 / math.sqrt(8)
    assert policy.n_params == 8 * 3 + 8 + 2 * 8 + 2
