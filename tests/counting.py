"""A task wrapper that counts the rows its reward model is asked for."""

from __future__ import annotations


class RewardRowCounter:
    """``task`` (one with ``advance`` and ``step_rewards``) with every row its reward model is
    asked for counted in ``rows``, whether through ``step`` or ``step_rewards``."""

    def __init__(self, task):
        self.task, self.rows = task, 0

    def __getattr__(self, name):
        return getattr(self.task, name)

    def step(self, states, actions):
        next_states = self.task.advance(states, actions)
        return next_states, self.step_rewards(next_states)

    def step_rewards(self, states):
        self.rows += len(states)
        return self.task.step_rewards(states)
