"""EpisodeNoise: the linear refill draws exactly the numbers of the original quadratic one."""

from __future__ import annotations

import torch

from pushpath.agents import EpisodeNoise
from pushpath.agents.rollout import NOISE_BLOCK_EPISODES
from pushpath.tasks.lqr import LinearQuadraticTask

DTYPE = torch.float64


class QuadraticEpisodeNoise:
    """The original algorithm (one block at a time, the buffer copied on every block)."""

    def __init__(self, generators, task):
        self.generators = list(generators)
        self.shape = (task.state_dim, task.horizon, task.action_dim)
        self.width = task.state_dim + task.horizon * task.action_dim
        self.buffer = torch.empty(len(self.generators), 0, self.width, dtype=DTYPE)

    def _refill(self):
        block = [
            torch.randn(NOISE_BLOCK_EPISODES, self.width, generator=g, dtype=DTYPE)
            for g in self.generators
        ]
        self.buffer = torch.cat([self.buffer, torch.stack(block)], dim=1)

    def next(self, episodes):
        while self.buffer.shape[1] < episodes:
            self._refill()
        taken, self.buffer = self.buffer[:, :episodes], self.buffer[:, episodes:]
        s, h, a = self.shape
        n = len(self.generators)
        return taken[..., :s], taken[..., s:].reshape(n, episodes, h, a)


def test_same_numbers_as_the_original_refill_for_any_request_sizes():
    task = LinearQuadraticTask.default(horizon=5)
    seeds = [3, 4, 11]
    new = EpisodeNoise([torch.Generator().manual_seed(s) for s in seeds], task)
    old = QuadraticEpisodeNoise([torch.Generator().manual_seed(s) for s in seeds], task)
    # within a block, exactly a block, across several blocks, and a remainder left over
    for episodes in (1, 7, 242, 250, 251, 1000, 1, 749, 3 * NOISE_BLOCK_EPISODES + 17):
        (new_initial, new_actions), (old_initial, old_actions) = (
            new.next(episodes),
            old.next(episodes),
        )
        assert new_initial.shape == (3, episodes, task.state_dim)
        assert new_actions.shape == (3, episodes, task.horizon, task.action_dim)
        assert torch.equal(new_initial, old_initial) and torch.equal(new_actions, old_actions)
    assert new.buffer.shape == old.buffer.shape
