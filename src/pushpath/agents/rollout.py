"""Episodes of many independent learners at once, each learner with its own RNG.

Shapes: ``L`` learners, ``E`` episodes per learner, ``H`` steps, ``S`` state
size, ``A`` action size, ``P`` parameters. The task sees ``B = L * E`` rows.

Reproducibility: learner ``i`` owns one ``torch.Generator`` (seeded with its
seed) and draws its episodes' noise from it in fixed blocks of
``NOISE_BLOCK_EPISODES`` episodes, one ``randn`` call per learner and block.
The noise learner ``i`` sees is therefore a fixed stream, whatever the other
learners in the batch are and however many episodes are taken at a time: a
learner run alone gives the numbers it gives inside a batch.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import torch

from ..tasks import BatchedTask, ReturnTerms, StudyReturn
from .policies import DTYPE, GaussianPolicy

NOISE_BLOCK_EPISODES = 250


class EpisodeNoise:
    """Per-learner standard-normal noise for whole episodes: initial state and actions."""

    def __init__(self, generators: Sequence[torch.Generator], task: BatchedTask):
        self.generators = list(generators)
        self.shape = (task.state_dim, task.horizon, task.action_dim)
        self.width = task.state_dim + task.horizon * task.action_dim  # numbers per episode
        self.buffer = torch.empty(len(self.generators), 0, self.width, dtype=DTYPE)

    def _refill(self, episodes: int) -> None:
        """Append the fewest whole blocks that make the buffer hold ``episodes`` episodes.

        One ``randn`` call per learner and block (the stream the module docstring fixes),
        joined to the buffer by one concatenation: linear in ``episodes``.
        """
        missing = episodes - self.buffer.shape[1]
        n_blocks = -(-missing // NOISE_BLOCK_EPISODES)  # ceil
        blocks = [
            torch.stack(
                [
                    torch.randn(NOISE_BLOCK_EPISODES, self.width, generator=g, dtype=DTYPE)
                    for g in self.generators
                ]
            )
            for _ in range(n_blocks)
        ]
        self.buffer = torch.cat([self.buffer, *blocks], dim=1)

    def next(self, episodes: int) -> tuple[torch.Tensor, torch.Tensor]:
        """Noise of the next ``episodes``: initial ``(L, E, S)`` and actions ``(L, E, H, A)``."""
        if self.buffer.shape[1] < episodes:
            self._refill(episodes)
        taken, self.buffer = self.buffer[:, :episodes], self.buffer[:, episodes:]
        s, h, a = self.shape
        n = len(self.generators)
        return taken[..., :s], taken[..., s:].reshape(n, episodes, h, a)


@dataclass(frozen=True)
class Episodes:
    """What a batch of episodes produced."""

    states: torch.Tensor  # (L, E, H+1, S): x_0 .. x_H
    actions: torch.Tensor  # (L, E, H, A): unclipped samples u_0 .. u_{H-1}
    step_rewards: torch.Tensor  # (L, E, H, 2): [r_stepV, r_stepH] of x_1 .. x_H
    eligibility: torch.Tensor  # (L, E, P): sum_k grad log pi(u_k | x_k)
    returns: torch.Tensor  # (L, E): the study's return
    terms: ReturnTerms  # (L, E) each: its visual, haptic and end terms


def rollout(
    task: BatchedTask,
    policy: GaussianPolicy,
    params: torch.Tensor,
    initial_noise: torch.Tensor,
    action_noise: torch.Tensor,
    reward_weights: torch.Tensor,
    gamma: float,
    end_factor: float,
) -> Episodes:
    """Run ``E`` episodes for each of ``L`` learners with parameters ``params (L, P)``.

    ``initial_noise (L, E, S)``, ``action_noise (L, E, H, A)`` standard normal;
    ``reward_weights`` ``k`` ``(L, 2)``.
    """
    n, episodes = initial_noise.shape[:2]
    flat = n * episodes
    state = task.reset(initial_noise.reshape(flat, -1)).view(n, episodes, -1)
    states, actions, rewards = [state], [], []
    eligibility = torch.zeros(n, episodes, policy.n_params, dtype=DTYPE)
    for step in range(task.horizon):
        action, score = policy.act(params, state, action_noise[:, :, step])
        eligibility += score
        state, reward = task.step(state.reshape(flat, -1), action.reshape(flat, -1))
        state = state.view(n, episodes, -1)
        states.append(state)
        actions.append(action)
        rewards.append(reward.view(n, episodes, 2))
    step_rewards = torch.stack(rewards, dim=2)
    study_return = StudyReturn(reward_weights[:, None, :], gamma, end_factor)  # k (L, 1, 2)
    return Episodes(
        states=torch.stack(states, dim=2),
        actions=torch.stack(actions, dim=2),
        step_rewards=step_rewards,
        eligibility=eligibility,
        returns=study_return.total(step_rewards),
        terms=study_return.terms(step_rewards),
    )


@torch.inference_mode()  # nothing here is differentiated: skip autograd's bookkeeping
def evaluate(
    task: BatchedTask,
    policy: GaussianPolicy,
    params: torch.Tensor,
    reward_weights: torch.Tensor,
    gamma: float,
    end_factor: float,
    episodes: int,
    seed: int = 0,
) -> torch.Tensor:
    """Monte Carlo mean return ``(L,)`` of the stochastic policies ``params (L, P)``.

    Every learner sees the same ``episodes`` noise draws (common random numbers), so a
    learner's value does not depend on which or how many learners are evaluated with it,
    and learners with the same parameters (eNAC's all start at 0; a seed's REINFORCE
    learners share their start under both conditions) share their episodes: they are run
    once and only the return is taken per learner.
    """
    generator = torch.Generator().manual_seed(seed)
    initial = torch.randn(episodes, task.state_dim, generator=generator, dtype=DTYPE)
    actions = torch.randn(episodes, task.horizon, task.action_dim, generator=generator, dtype=DTYPE)
    # rows of the same bits, not merely equal values: -0.0 and 0.0 can push apart (atan2)
    as_bits = params.contiguous().view(torch.int64)
    bits, of_learner = torch.unique(as_bits, dim=0, return_inverse=True)
    n = len(bits)
    initial = initial.expand(n, *initial.shape)
    actions = actions.expand(n, *actions.shape)
    k = reward_weights[:1].expand(n, 2)  # any: only the step rewards are kept
    once = rollout(task, policy, bits.view(DTYPE), initial, actions, k, gamma, end_factor)
    step_rewards = once.step_rewards[of_learner]  # (L, E, H, 2)
    study_return = StudyReturn(reward_weights[:, None, :], gamma, end_factor)  # k (L, 1, 2)
    return study_return.total(step_rewards).mean(dim=1)


def mean_path(task: BatchedTask, policy: GaussianPolicy, params: torch.Tensor) -> Episodes:
    """The noise-free push path of each learner's mean policy (E = 1), from the nominal start.

    ``states`` ``(L, 1, H+1, S)`` is the path, e.g. to draw over a reward map.
    Rewards use ``k = [1, 0]``, ``gamma = 1``, ``end_factor = 0`` (only
    ``step_rewards`` is meant to be read).
    """
    n = params.shape[0]
    zeros = torch.zeros(n, 1, task.horizon, task.action_dim, dtype=DTYPE)
    k = torch.tensor([[1.0, 0.0]], dtype=DTYPE).expand(n, 2)
    initial = torch.zeros(n, 1, task.state_dim, dtype=DTYPE)
    return rollout(task, policy, params, initial, zeros, k, 1.0, 0.0)
