"""The offline optimum of a push task: open-loop CEM over the H-step direction sequence.

"Episodes before learned" normalises a learner's return between its initial
policy and the best return an offline optimiser finds on the same simulator
and reward condition. The optimiser here is the cross-entropy method over the
whole open-loop action sequence ``U`` ``(H, A)`` (on the push tasks the H = 12
directions ``(theta, alpha)`` in rad), batched on a
:class:`~pushpath.tasks.BatchedTask`:

    mean = 0 (the straight push), std = init_std * (high - low) / 2     (H, A)
    repeat iterations:
        U_i = clip(mean + std * eps_i, low, high),  i = 1..N;  U_1 = mean
        R_i = study return of U_i from the nominal start x_0 = reset(0)
        elites = the ceil(elite_fraction * N) best U_i
        mean = (1 - beta) mean + beta elites.mean(0)
        std  = (1 - beta) std  + beta elites.std(0)
    best = the best U_i seen in any iteration

The smoothing ``beta`` (``cem_smoothing``; 1 is plain CEM) keeps the sampling
distribution from collapsing before it has travelled: the study's return
weights early steps by ``gamma^(H-1)`` (0.09) and late ones by up to 10, so
the problem is badly conditioned and plain CEM stalls (tests/metrics measure
the gap to a known optimum).

Deterministic for a seed (one ``torch.Generator``). The best sequence's return
is reported noise-free from the nominal start (``nominal_return``: what the
normalisation uses by default) and, Monte Carlo, under the task's initial-state
noise (``expected_return``). :func:`sequence_returns` also takes action noise,
so the ceiling of a fixed-sigma Gaussian policy around the optimum can be read
(:func:`noisy_sequence_return`).
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import pandas as pd
import torch

from ..tasks import DTYPE, BatchedTask, StudyReturn


@contextlib.contextmanager
def single_thread() -> Iterator[None]:
    """Run torch on one intra-op thread inside the block (restored after).

    The batches here are small (N x 128 RBF centres); on a loaded 2-core
    machine two threads made CEM 10-30x slower than one (measured).
    """
    previous = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(previous)


@dataclass(frozen=True)
class Optimum:
    """The best open-loop sequence CEM found, and how it got there (inference tensors:
    clone one to update it in place or to differentiate through it)."""

    actions: torch.Tensor  # (H, A) the best sequence, within the action box (rad on push tasks)
    states: torch.Tensor  # (H+1, S) its noise-free path x_0 .. x_H from the nominal start
    step_rewards: torch.Tensor  # (H, 2) [r_stepV, r_stepH] of x_1 .. x_H
    nominal_return: float  # study return of ``actions`` from the nominal start
    expected_return: float  # Monte Carlo mean return under the initial-state noise
    history: pd.DataFrame  # one row per iteration (see :func:`cem_optimum`)

    @property
    def visual_outcome(self) -> float:
        """``r_stepV(x_H)`` of the best sequence (noise-free)."""
        return float(self.step_rewards[-1, 0])


def sequence_returns(
    task: BatchedTask,
    actions: torch.Tensor,
    reward_weights: torch.Tensor,
    gamma: float,
    end_factor: float,
    initial_noise: torch.Tensor | None = None,
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Returns ``(N,)``, states ``(N, H+1, S)``, step rewards ``(N, H, 2)`` of sequences.

    ``actions`` ``(N, H, A)`` are applied open loop (the task clips them);
    ``reward_weights`` ``k`` ``(2,)``; ``initial_noise`` ``(N, S)`` standard normal
    (default zeros: the nominal start).
    """
    states, step_rewards = open_loop_rollout(task, actions, initial_noise)
    k = torch.as_tensor(reward_weights, dtype=DTYPE).expand(actions.shape[0], 2)
    returns = StudyReturn(k, gamma, end_factor).total(step_rewards)
    return returns, states, step_rewards


def study_returns(
    task: BatchedTask,
    actions: torch.Tensor,
    reward_weights: torch.Tensor,
    gamma: float,
    end_factor: float,
    initial_noise: torch.Tensor | None = None,
) -> torch.Tensor:
    """Returns ``(N,)`` of sequences, the same numbers as :func:`sequence_returns`.

    With ``k = 0`` the return is ``end_factor r_stepV(x_H)``: on a task with ``advance`` and
    ``step_rewards`` (:mod:`pushpath.tasks.protocol`) the states come from its kinematics and
    the reward model is asked at ``x_H`` only, H times less work. The other step rewards
    enter as zeros, which is what ``0 * r`` contributes where they are finite (a state that
    is not carries on to ``x_H``, whose reward then is not either).
    """
    k = torch.as_tensor(reward_weights, dtype=DTYPE)
    advance = getattr(task, "advance", None)
    if k.any() or advance is None or not hasattr(task, "step_rewards"):
        return sequence_returns(task, actions, k, gamma, end_factor, initial_noise)[0]
    if initial_noise is None:
        initial_noise = torch.zeros(actions.shape[0], task.state_dim, dtype=DTYPE)
    state = task.reset(initial_noise)
    for t in range(task.horizon):
        state = advance(state, actions[:, t])
    step_rewards = torch.zeros(actions.shape[0], task.horizon, 2, dtype=DTYPE)
    step_rewards[:, -1] = task.step_rewards(state)
    return StudyReturn(k.expand(actions.shape[0], 2), gamma, end_factor).total(step_rewards)


def open_loop_rollout(
    task: BatchedTask, actions: torch.Tensor, initial_noise: torch.Tensor | None = None
) -> tuple[torch.Tensor, torch.Tensor]:
    """States ``(N, H+1, S)`` and step rewards ``(N, H, 2)`` of open-loop sequences.

    ``actions`` ``(N, H, A)`` (the task clips them); ``initial_noise`` ``(N, S)``
    standard normal (default zeros: the nominal start).
    """
    if initial_noise is None:
        initial_noise = torch.zeros(actions.shape[0], task.state_dim, dtype=DTYPE)
    state = task.reset(initial_noise)
    states, rewards = [state], []
    for t in range(task.horizon):
        state, reward = task.step(state, actions[:, t])
        states.append(state)
        rewards.append(reward)
    return torch.stack(states, 1), torch.stack(rewards, dim=1)


@torch.inference_mode()  # nothing here is differentiated: skip autograd's bookkeeping
def noisy_sequence_return(
    task: BatchedTask,
    actions: torch.Tensor,
    reward_weights: torch.Tensor,
    gamma: float,
    end_factor: float,
    episodes: int,
    seed: int,
    action_sigma: float = 0.0,
) -> float:
    """Monte Carlo mean return of one sequence ``(H, A)`` under initial-state and action noise.

    ``action_sigma`` (action units, rad) adds ``N(0, sigma^2)`` to every action before
    the task's clip, as a fixed-sigma Gaussian policy with this mean would: its ceiling.
    """
    generator = torch.Generator().manual_seed(seed)
    initial = torch.randn(episodes, task.state_dim, generator=generator, dtype=DTYPE)
    eps = torch.randn(episodes, *actions.shape, generator=generator, dtype=DTYPE)
    noisy = actions.to(DTYPE).unsqueeze(0) + action_sigma * eps
    return float(study_returns(task, noisy, reward_weights, gamma, end_factor, initial).mean())


@torch.inference_mode()  # nothing here is differentiated: skip autograd's bookkeeping
def cem_optimum(
    task: BatchedTask,
    reward_weights: Sequence[float] | torch.Tensor,
    gamma: float,
    end_factor: float,
    cfg,
) -> Optimum:
    """Open-loop CEM (module docstring) on ``task`` for one reward condition.

    ``reward_weights`` ``k`` ``(2,)``; ``gamma``, ``end_factor`` as the study's
    return; ``cfg`` a :class:`~pushpath.config.MetricsConfig` (``cem_*``,
    ``eval_episodes``, ``eval_seed``). ``history`` columns: ``iteration``,
    ``best_return`` (so far), ``elite_mean_return``, ``population_mean_return``,
    ``mean_sequence_return`` (of the sampling mean), ``mean_std`` (rad).
    """
    with single_thread():
        return _cem(task, torch.as_tensor(reward_weights, dtype=DTYPE), gamma, end_factor, cfg)


def _cem(task: BatchedTask, k: torch.Tensor, gamma: float, end_factor: float, cfg) -> Optimum:
    low, high = task.action_low.to(DTYPE), task.action_high.to(DTYPE)
    h, a, n = task.horizon, task.action_dim, cfg.cem_population
    n_elite = max(1, math.ceil(cfg.cem_elite_fraction * n))
    generator = torch.Generator().manual_seed(cfg.cem_seed)

    half_width = torch.where(torch.isfinite(high - low), (high - low) / 2, torch.ones_like(low))
    mean = torch.zeros(h, a, dtype=DTYPE).clamp(low, high)  # the straight push (0, 0)
    std = (cfg.cem_init_std * half_width).expand(h, a).clone()
    best_actions, best_return = mean.clone(), -math.inf
    rows = []
    for iteration in range(1, cfg.cem_iterations + 1):
        eps = torch.randn(n, h, a, generator=generator, dtype=DTYPE)
        samples = torch.maximum(torch.minimum(mean + std * eps, high), low)
        samples[0] = mean  # the mean is a candidate: the best never gets worse
        returns = study_returns(task, samples, k, gamma, end_factor)
        elite_returns, elite_index = torch.topk(returns, n_elite)
        elites = samples[elite_index]
        if elite_returns[0] > best_return:
            best_return, best_actions = float(elite_returns[0]), elites[0].clone()
        beta = cfg.cem_smoothing
        mean = (1 - beta) * mean + beta * elites.mean(0)
        std = (1 - beta) * std + beta * elites.std(0, correction=0)
        rows.append(
            {
                "iteration": iteration,
                "best_return": best_return,
                "elite_mean_return": float(elite_returns.mean()),
                "population_mean_return": float(returns.mean()),
                "mean_sequence_return": float(returns[0]),
                "mean_std": float(std.mean()),
            }
        )

    nominal, states, step_rewards = sequence_returns(
        task, best_actions.unsqueeze(0), k, gamma, end_factor
    )
    expected = noisy_sequence_return(
        task, best_actions, k, gamma, end_factor, cfg.eval_episodes, cfg.eval_seed
    )
    return Optimum(
        actions=best_actions,
        states=states[0],
        step_rewards=step_rewards[0],
        nominal_return=float(nominal[0]),
        expected_return=expected,
        history=pd.DataFrame(rows),
    )


@torch.inference_mode()  # nothing here is differentiated: skip autograd's bookkeeping
def straight_push_returns(
    task: BatchedTask,
    directions: torch.Tensor,
    reward_weights: Sequence[float] | torch.Tensor,
    gamma: float,
    end_factor: float,
) -> torch.Tensor:
    """Noise-free returns ``(N,)`` of straight pushes: H steps along each direction ``(N, A)``.

    On the push tasks a straight push of direction ``(theta, alpha)`` (rad) for the whole
    horizon is the density grid's push ``[theta, alpha, P_max]`` reached in H steps.
    """
    actions = directions.to(DTYPE).unsqueeze(1).expand(-1, task.horizon, -1)
    returns, _, _ = sequence_returns(
        task, actions, torch.as_tensor(reward_weights), gamma, end_factor
    )
    return returns


@torch.inference_mode()  # nothing here is differentiated: skip autograd's bookkeeping
def visual_outcome_optimum(task: BatchedTask, cfg) -> Optimum:
    """CEM's best open-loop sequence for the task outcome alone, r_stepV(x_H) (deg).

    The study's return with ``k = [0, 0]`` and ``end_factor = 1`` is exactly r_stepV(x_H)
    (any gamma): the task-outcome criterion's optimum, the same for both reward conditions.
    """
    return cem_optimum(task, [0.0, 0.0], 1.0, 1.0, cfg)
