"""A linear-Gaussian test task with quadratic rewards, and its exact answers.

The learners are tested on this task because everything they estimate has a
closed form here. It follows :class:`pushpath.tasks.BatchedTask`:

    x_0     = m_0 + s_0 * noise                     noise ~ N(0, I)     (B, S)
    x_{t+1} = A x_t + B u_t                         (no process noise)
    r_stepV(x) = -(x - c)^T Q_V (x - c)             visual: reach the target c
    r_stepH(x) = -x^T Q_H x                         haptic: stay near the start (x = 0)

Step rewards are of the next state, as on the push task, and the episode
return is the study's (:class:`pushpath.tasks.StudyReturn`). The task clips
actions to ``[action_low, action_high]``; the closed forms below hold only
without clipping (``action_limit=inf`` in :meth:`LinearQuadraticTask.default`,
as the exact tests use). The push-like default clips to +-60 deg in rad, as
the push tasks do, so that a learner cannot run away with unbounded quadratic
costs. ``state_low/high`` is a nominal box that policies use to normalise
their input; states are not clipped to it.

Under the linear-Gaussian policy ``u = W x + sigma eps`` (``W`` of shape
``(A, S)``, parameters ``vec(W)`` row-major), the state stays Gaussian with

    mu_{t+1}    = (A + B W) mu_t
    Sigma_{t+1} = (A + B W) Sigma_t (A + B W)^T + sigma^2 B B^T,

so ``E[r_stepV(x_t)] = -(tr(Q_V Sigma_t) + (mu_t - c)^T Q_V (mu_t - c))`` and the
expected return is exact and differentiable in ``W`` (:func:`expected_return`).
The episodic Fisher matrix of the summed score ``sum_t psi_t`` is
(:func:`episodic_fisher`; cross terms vanish because ``eps_t`` is independent
of everything before it)

    F = sum_{t=0}^{H-1} I_A kron E[x_t x_t^T] / sigma^2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch

from .protocol import DTYPE
from .returns import StudyReturn


@dataclass(frozen=True)
class LinearQuadraticTask:
    """Linear dynamics, Gaussian start, quadratic step rewards; batched (B first), float64."""

    dynamics: torch.Tensor  # A (S, S)
    control: torch.Tensor  # B (S, A)
    initial_mean: torch.Tensor  # m_0 (S,)
    initial_std: torch.Tensor  # s_0 (S,)
    visual_target: torch.Tensor  # c (S,)
    visual_weight: torch.Tensor  # Q_V (S, S), symmetric PSD
    haptic_weight: torch.Tensor  # Q_H (S, S), symmetric PSD
    horizon: int
    state_low: torch.Tensor  # (S,) nominal box for policy input normalisation
    state_high: torch.Tensor
    action_low: torch.Tensor  # (A,)
    action_high: torch.Tensor

    @property
    def state_dim(self) -> int:
        return self.dynamics.shape[0]

    @property
    def action_dim(self) -> int:
        return self.control.shape[1]

    @classmethod
    def default(
        cls, horizon: int = 12, initial_std: float = 0.05, action_limit: float = math.pi / 3
    ) -> LinearQuadraticTask:
        """The push-shaped default: S = 3, A = 2, a state that integrates the actions.

        Actions are clipped to ``+-action_limit`` (``math.inf``: never, for
        the closed forms).

        Like the push state (cumulative push), ``x`` accumulates the actions
        (``A = I``); the third state grows with both actions, like ``P_l``.
        The target ``c`` is nearly reachable within the horizon; ``Q_H`` is 20
        ``Q_V``, so the study's haptic weight 1/100 makes the haptic term
        matter. The scale of ``Q_V`` (0.3) puts returns in a range where the
        tables' learning rates take stable steps on this task.
        """
        t = lambda *rows: torch.tensor(rows, dtype=DTYPE)  # noqa: E731
        return cls(
            dynamics=torch.eye(3, dtype=DTYPE),
            control=t([0.1, 0.0], [0.0, 0.1], [0.05, 0.05]),
            initial_mean=torch.zeros(3, dtype=DTYPE),
            initial_std=torch.full((3,), initial_std, dtype=DTYPE),
            visual_target=t(0.5, -0.3, 0.3),
            visual_weight=0.3 * torch.eye(3, dtype=DTYPE),
            haptic_weight=6.0 * torch.eye(3, dtype=DTYPE),
            horizon=horizon,
            state_low=torch.full((3,), -1.0, dtype=DTYPE),
            state_high=torch.full((3,), 1.0, dtype=DTYPE),
            action_low=torch.full((2,), -action_limit, dtype=DTYPE),
            action_high=torch.full((2,), action_limit, dtype=DTYPE),
        )

    def reset(self, noise: torch.Tensor) -> torch.Tensor:
        """Initial states ``(B, S)`` from standard-normal noise ``(B, S)``."""
        return self.initial_mean + self.initial_std * noise

    def step_rewards(self, states: torch.Tensor) -> torch.Tensor:
        """``[r_stepV, r_stepH]`` ``(..., 2)`` of states ``(..., S)``."""
        ones = torch.ones(states.shape[-1], dtype=states.dtype)  # "@ ones": a fast row sum
        offset = states - self.visual_target
        visual = -((offset @ self.visual_weight) * offset) @ ones
        haptic = -((states @ self.haptic_weight) * states) @ ones
        return torch.stack([visual, haptic], dim=-1)

    def advance(self, states: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        """Next states ``(B, S)`` (the actions clipped to the box)."""
        actions = torch.clamp(actions, self.action_low, self.action_high)
        return states @ self.dynamics.T + actions @ self.control.T

    def step(
        self, states: torch.Tensor, actions: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Next states ``(B, S)`` and step rewards ``(B, 2)`` of the next states."""
        next_states = self.advance(states, actions)
        return next_states, self.step_rewards(next_states)


def state_moments(
    task: LinearQuadraticTask, gain: torch.Tensor, sigma: float
) -> tuple[torch.Tensor, torch.Tensor]:
    """Means ``(..., H+1, S)`` and covariances ``(..., H+1, S, S)`` of x_0..x_H.

    Under ``u = W x + sigma eps`` with ``gain`` = ``W`` ``(..., A, S)``; differentiable in it.
    """
    closed_loop = task.dynamics + task.control @ gain  # (..., S, S)
    action_cov = sigma**2 * task.control @ task.control.T
    batch = gain.shape[:-2]
    mean = task.initial_mean.expand(*batch, task.state_dim)
    cov = torch.diag(task.initial_std**2).expand(*batch, task.state_dim, task.state_dim)
    means, covs = [mean], [cov]
    for _ in range(task.horizon):
        mean = (closed_loop @ mean.unsqueeze(-1)).squeeze(-1)
        cov = closed_loop @ cov @ closed_loop.transpose(-1, -2) + action_cov
        means.append(mean)
        covs.append(cov)
    return torch.stack(means, dim=-2), torch.stack(covs, dim=-3)


def expected_step_rewards(
    task: LinearQuadraticTask, gain: torch.Tensor, sigma: float
) -> torch.Tensor:
    """``E[[r_stepV(x_t), r_stepH(x_t)]]`` for t = 1..H: ``(..., H, 2)``; differentiable in W."""
    means, covs = state_moments(task, gain, sigma)
    means, covs = means[..., 1:, :], covs[..., 1:, :, :]  # rewards are of the next states

    def expected_quadratic(weight: torch.Tensor, offset: torch.Tensor) -> torch.Tensor:
        trace = torch.einsum("ij,...ji->...", weight, covs)
        return -(trace + torch.einsum("...i,ij,...j->...", offset, weight, offset))

    visual = expected_quadratic(task.visual_weight, means - task.visual_target)
    haptic = expected_quadratic(task.haptic_weight, means)
    return torch.stack([visual, haptic], dim=-1)


def expected_return(
    task: LinearQuadraticTask,
    gain: torch.Tensor,
    sigma: float,
    reward_weights: torch.Tensor,
    gamma: float,
    end_factor: float,
) -> torch.Tensor:
    """Exact expected study return ``(...)`` of ``u = W x + sigma eps``; ``gain`` W ``(..., A, S)``.

    The return is linear in the step rewards, so its expectation is the
    study's return of the expected step rewards.
    """
    expected = expected_step_rewards(task, gain, sigma)
    k = reward_weights.expand(*expected.shape[:-2], 2)
    return StudyReturn(k, gamma, end_factor).total(expected)


def episodic_fisher(task: LinearQuadraticTask, gain: torch.Tensor, sigma: float) -> torch.Tensor:
    """Exact ``E[(sum_t psi_t)(sum_t psi_t)^T]`` ``(..., A*S, A*S)`` for ``vec(W)`` row-major.

    ``psi_t = grad_W log pi(u_t | x_t) = eps_t x_t^T / sigma`` over steps t = 0..H-1.
    """
    means, covs = state_moments(task, gain, sigma)
    second_moment = covs[..., :-1, :, :] + means[..., :-1, :, None] * means[..., :-1, None, :]
    summed = second_moment.sum(-3) / sigma**2  # (..., S, S)
    eye = torch.eye(task.action_dim, dtype=summed.dtype)
    a, s = task.action_dim, task.state_dim
    kron = eye[:, None, :, None] * summed[..., None, :, None, :]  # (..., A, S, A, S): I kron M
    return kron.reshape(*summed.shape[:-2], a * s, a * s)
