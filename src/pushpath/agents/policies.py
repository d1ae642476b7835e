"""Gaussian policies with fixed sigma, batched over independent learners.

Every policy is ``pi(u | x) = N(u; mu_theta(x), sigma^2 I)``. Shapes: ``L``
learners, ``E`` episodes each, ``S`` state size, ``A`` action size, ``P``
parameters per learner. Parameters are ``(L, P)`` (one flat vector per
learner); states ``(L, E, S)``; actions ``(L, E, A)``.

Sampling is ``u = mu + sigma * eps``; the task clips ``u`` to its action box,
but the score is taken for the *unclipped* sample ``u`` (the clip is part of
the environment, not of the policy), so ``grad log pi = J_mu^T (u - mu) /
sigma^2 = J_mu^T eps / sigma``. On the push tasks actions are the direction
angles ``(theta, alpha)`` of the next push increment in **radians**, so sigma
is in radians too (0.4 rad = 23 deg for REINFORCE, 0.2 rad = 11 deg for eNAC).

- :class:`LinearGaussianPolicy`: ``mu = W x`` on the raw state (identity
  features); the policy of the closed forms in :mod:`pushpath.tasks.lqr`.
- :class:`RBFGaussianPolicy`: eNAC's policy, ``mu = W phi(x)`` with ``phi`` the
  normalised Gaussian RBF features of the normalised state.
- :class:`MLPGaussianPolicy`: REINFORCE's policy, ``mu`` a tanh MLP S-8-A of
  the normalised state.

Each has a closed-form, batched ``grad_log_prob`` (checked against autograd
and finite differences in ``tests/agents``); ``log_prob`` is plain torch, so
autograd works through it.
"""

from __future__ import annotations

import math

import torch

from ..tasks import DTYPE

PRIMES = (2, 3, 5, 7, 11, 13, 17, 19, 23, 29)


def normalise(states: torch.Tensor, low: torch.Tensor, high: torch.Tensor) -> torch.Tensor:
    """States mapped from the box ``[low, high]`` to ``[-1, 1]`` (affine, not clipped)."""
    return 2.0 * (states - low) / (high - low) - 1.0


class GaussianPolicy:
    """Base class: fixed-sigma Gaussian around ``mean(params, states)``.

    Subclasses define ``_forward(params, states) -> (mean, cache)`` and
    ``_backward(params, cache, delta) -> (L, E, P)``, the vector-Jacobian
    product ``J_mu^T delta`` of the mean.
    """

    sigma: float
    action_dim: int
    n_params: int

    def mean(self, params: torch.Tensor, states: torch.Tensor) -> torch.Tensor:
        """Policy mean ``(L, E, A)`` of states ``(L, E, S)``."""
        return self._forward(params, states)[0]

    def log_prob(
        self, params: torch.Tensor, states: torch.Tensor, actions: torch.Tensor
    ) -> torch.Tensor:
        """``log pi(u | x)`` ``(L, E)``."""
        diff = actions - self.mean(params, states)
        norm = self.action_dim * math.log(self.sigma * math.sqrt(2.0 * math.pi))
        return -0.5 * (diff**2).sum(-1) / self.sigma**2 - norm

    def grad_log_prob(
        self, params: torch.Tensor, states: torch.Tensor, actions: torch.Tensor
    ) -> torch.Tensor:
        """``grad_theta log pi(u | x)`` ``(L, E, P)``, closed form."""
        mean, cache = self._forward(params, states)
        return self._backward(params, cache, (actions - mean) / self.sigma**2)

    def act(
        self, params: torch.Tensor, states: torch.Tensor, eps: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Unclipped actions ``u = mu + sigma eps`` ``(L, E, A)`` and their scores ``(L, E, P)``.

        One forward pass for both; ``eps`` ``(L, E, A)`` is standard normal.
        """
        mean, cache = self._forward(params, states)
        # (u - mu) / sigma^2 = eps / sigma: the score of the unclipped sample
        return mean + self.sigma * eps, self._backward(params, cache, eps / self.sigma)

    def initial_params(self, generator: torch.Generator) -> torch.Tensor:
        """One learner's starting parameters ``(P,)`` (may draw from ``generator``)."""
        return torch.zeros(self.n_params, dtype=DTYPE)

    def _forward(self, params, states):  # pragma: no cover - abstract
        raise NotImplementedError

    def _backward(self, params, cache, delta):  # pragma: no cover - abstract
        raise NotImplementedError


class LinearFeaturePolicy(GaussianPolicy):
    """``mu = W phi(x)``, ``W`` ``(A, F)`` stored row-major as ``params[l]`` ``(A*F,)``.

    Starts at ``W = 0`` (mean action 0: the straight push on the push tasks).
    """

    def __init__(self, n_features: int, action_dim: int, sigma: float):
        self.n_features, self.action_dim, self.sigma = n_features, action_dim, float(sigma)
        self.n_params = action_dim * n_features

    def features(self, states: torch.Tensor) -> torch.Tensor:
        """Features ``(L, E, F)`` of states ``(L, E, S)``."""
        raise NotImplementedError

    def _forward(self, params, states):
        phi = self.features(states)
        weights = params.view(params.shape[0], self.action_dim, self.n_features)
        return phi @ weights.transpose(1, 2), phi  # (L, E, F) @ (L, F, A)

    def _backward(self, params, phi, delta):
        score = delta.unsqueeze(-1) * phi.unsqueeze(-2)  # (L, E, A, F): delta phi^T
        return score.reshape(*phi.shape[:-1], self.n_params)


class LinearGaussianPolicy(LinearFeaturePolicy):
    """``u = W x + sigma eps`` on the raw (unnormalised) state: ``P = A * S``."""

    def __init__(self, state_dim: int, action_dim: int, sigma: float):
        super().__init__(state_dim, action_dim, sigma)

    def features(self, states: torch.Tensor) -> torch.Tensor:
        return states


def halton_points(n: int, dim: int) -> torch.Tensor:
    """The first ``n`` points ``(n, dim)`` of the Halton sequence in ``(0, 1)^dim`` (index 1..n)."""
    points = torch.zeros(n, dim, dtype=DTYPE)
    for d in range(dim):
        base = PRIMES[d]
        for i in range(n):
            index, fraction, value = i + 1, 1.0 / base, 0.0
            while index > 0:
                value += fraction * (index % base)
                index //= base
                fraction /= base
            points[i, d] = value
    return points


def rbf_centres(n_features: int, state_dim: int) -> tuple[torch.Tensor, float]:
    """Fixed RBF centres ``(F, S)`` in the normalised state box, and their common width.

    Centres: the first F Halton points (bases 2, 3, 5, ...) mapped to
    ``[-1, 1]^S``: deterministic, spread evenly over the box without a grid
    (10 is no cube). Width: the mean nearest-neighbour distance between the
    centres, so that neighbouring features overlap (exp(-1/2) at a
    neighbour).
    """
    centres = 2.0 * halton_points(n_features, state_dim) - 1.0
    if n_features == 1:
        return centres, 1.0
    distances = torch.cdist(centres, centres)
    distances.fill_diagonal_(torch.inf)
    return centres, float(distances.min(dim=1).values.mean())


class RBFGaussianPolicy(LinearFeaturePolicy):
    """eNAC's policy: ``mu = W phi(x)``, ``phi`` normalised Gaussian RBFs (sum 1).

    ``phi_j(x) = g_j / sum_i g_i`` with ``g_j = exp(-||z - c_j||^2 / (2 w^2))``,
    ``z`` the state normalised from ``[state_low, state_high]`` to ``[-1, 1]``,
    centres ``c_j`` and width ``w`` from :func:`rbf_centres`. Normalised
    features sum to one, so ``mu`` is a convex blend of the columns of ``W``
    (it can represent a constant action: no separate bias). Computed as a
    softmax, so states far outside the box do not underflow to 0/0.
    """

    def __init__(
        self,
        state_low: torch.Tensor,
        state_high: torch.Tensor,
        n_features: int,
        action_dim: int,
        sigma: float,
    ):
        super().__init__(n_features, action_dim, sigma)
        self.state_low, self.state_high = state_low.to(DTYPE), state_high.to(DTYPE)
        self.centres, self.width = rbf_centres(n_features, state_low.shape[0])
        # -||z - c||^2 / (2 w^2) = z.c / w^2 - ||c||^2 / (2 w^2) - ||z||^2 / (2 w^2); the last
        # term is the same for every feature and cancels in the normalisation, so the logits
        # are affine in z, and z is affine in x: logits = x M + d.
        scale = 2.0 / (self.state_high - self.state_low)  # z = scale * x + shift
        shift = -1.0 - scale * self.state_low
        per_z = (self.centres / self.width**2).T  # (S, F)
        self._logit_weights = (scale.unsqueeze(1) * per_z).contiguous()
        self._logit_bias = shift @ per_z - (self.centres**2).sum(-1) / (2.0 * self.width**2)
        self._ones = torch.ones(n_features, dtype=DTYPE)

    def features(self, states: torch.Tensor) -> torch.Tensor:
        logits = states @ self._logit_weights + self._logit_bias  # (L, E, F)
        weights = (logits - logits.amax(-1, keepdim=True)).exp()  # a softmax, without overflow
        return weights / (weights @ self._ones).unsqueeze(-1)  # "@ ones": a fast row sum


class MLPGaussianPolicy(GaussianPolicy):
    """REINFORCE's policy: ``mu = W2 tanh(W1 z + b1) + b2``, ``z`` the normalised state.

    Parameter layout per learner: ``[W1 (Hd, S), b1 (Hd), W2 (A, Hd), b2 (A)]``
    flattened row-major (P = 50 for 3-8-2). Initialised like
    ``torch.nn.Linear``: every entry uniform in ``+-1/sqrt(fan_in)``, drawn
    from the learner's generator.
    """

    def __init__(
        self,
        state_low: torch.Tensor,
        state_high: torch.Tensor,
        hidden_units: int,
        action_dim: int,
        sigma: float,
    ):
        self.state_low, self.state_high = state_low.to(DTYPE), state_high.to(DTYPE)
        self.state_dim, self.hidden_units = state_low.shape[0], hidden_units
        self.action_dim, self.sigma = action_dim, float(sigma)
        s, h, a = self.state_dim, hidden_units, action_dim
        self.sizes = (h * s, h, a * h, a)
        self.n_params = sum(self.sizes)

    def unpack(self, params: torch.Tensor) -> tuple[torch.Tensor, ...]:
        """``W1 (L, Hd, S), b1 (L, Hd), W2 (L, A, Hd), b2 (L, A)`` views of ``params (L, P)``."""
        w1, b1, w2, b2 = torch.split(params, self.sizes, dim=-1)
        n, s, h, a = params.shape[0], self.state_dim, self.hidden_units, self.action_dim
        return w1.view(n, h, s), b1, w2.view(n, a, h), b2

    def _forward(self, params, states):
        w1, b1, w2, b2 = self.unpack(params)
        z = normalise(states, self.state_low, self.state_high)
        hidden = torch.tanh(z @ w1.transpose(1, 2) + b1.unsqueeze(1))  # (L, E, Hd)
        mean = hidden @ w2.transpose(1, 2) + b2.unsqueeze(1)  # (L, E, A)
        return mean, (z, hidden)

    def _backward(self, params, cache, delta):
        z, hidden = cache
        _, _, w2, _ = self.unpack(params)
        grad_w2 = delta.unsqueeze(-1) * hidden.unsqueeze(-2)  # (L, E, A, Hd)
        grad_pre = (delta @ w2) * (1.0 - hidden**2)  # (L, E, Hd); tanh' = 1 - h^2
        grad_w1 = grad_pre.unsqueeze(-1) * z.unsqueeze(-2)  # (L, E, Hd, S)
        lead = delta.shape[:-1]
        return torch.cat(
            [grad_w1.reshape(*lead, -1), grad_pre, grad_w2.reshape(*lead, -1), delta], dim=-1
        )

    def initial_params(self, generator: torch.Generator) -> torch.Tensor:
        fan_ins = (self.state_dim, self.state_dim, self.hidden_units, self.hidden_units)
        blocks = zip(self.sizes, fan_ins, strict=True)
        bounds = torch.cat([torch.full((size,), 1.0 / math.sqrt(fan)) for size, fan in blocks])
        bounds = bounds.to(DTYPE)
        uniform = torch.rand(self.n_params, generator=generator, dtype=DTYPE)
        return (2.0 * uniform - 1.0) * bounds
