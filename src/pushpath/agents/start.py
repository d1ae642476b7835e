"""What every trainer starts from: the policy, each learner's initial parameters, its
exploration noise, the nominal start state and an empty log."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import torch

from ..config import AgentConfig
from ..tasks import BatchedTask
from .learners import EpisodeLog, Learners
from .policies import DTYPE, GaussianPolicy
from .rollout import EpisodeNoise


def check_dimensions(task: BatchedTask, cfg: AgentConfig) -> None:
    """The agent's table must describe the task it trains on."""
    pairs = {
        "state_dim": task.state_dim,
        "action_dim": task.action_dim,
        "horizon": task.horizon,
    }
    for key, value in pairs.items():
        if getattr(cfg, key) != value:
            raise ValueError(f"agent.{key}={getattr(cfg, key)} but the task has {key}={value}")


@dataclass
class TrainingStart:
    """The state of ``L`` learners before their first episode."""

    policy: GaussianPolicy
    initial_params: torch.Tensor
    """``(L, P)``: each learner's own draw, before any episode noise."""
    params: torch.Tensor
    """``(L, P)``: a float64 copy of ``initial_params``, to be updated."""
    noise: EpisodeNoise
    reward_weights: torch.Tensor
    """``(L, 2)``: each learner's ``k``."""
    nominal_start: torch.Tensor
    """``(L, 1, state_dim)``: the noise-free initial state (for the logged policy mean)."""
    log: EpisodeLog

    @classmethod
    def of(
        cls,
        task: BatchedTask,
        cfg: AgentConfig,
        learners: Learners,
        policy: GaussianPolicy | None,
        default_policy: Callable[[BatchedTask, AgentConfig], GaussianPolicy],
        initial_params: torch.Tensor | None,
    ) -> TrainingStart:
        """Check the agent's table against the task, then build the start state; ``policy``
        defaults to ``default_policy(task, cfg)``, ``initial_params`` to each learner's draw
        from its generator (:meth:`GaussianPolicy.initial_params`)."""
        check_dimensions(task, cfg)
        policy = policy or default_policy(task, cfg)
        generators = learners.generators()
        if initial_params is None:
            initial_params = torch.stack([policy.initial_params(g) for g in generators])
        n = len(learners)
        return cls(
            policy=policy,
            initial_params=initial_params,
            params=initial_params.clone().to(DTYPE),
            noise=EpisodeNoise(generators, task),
            reward_weights=learners.reward_weights,
            nominal_start=task.reset(torch.zeros(n, task.state_dim, dtype=DTYPE)).unsqueeze(1),
            log=EpisodeLog(n, cfg.max_episodes, task.action_dim),
        )
