"""Schemas of the comparison's baselines: PPO (stable-baselines3) and a black-box optimiser.

Group ``ppo`` (values in ``conf/ppo/default.yaml``). The values are SB3's
defaults except the rollout length ``n_steps = rollout_episodes * H``, which
is sized to whole episodes of the study's budget (see
:mod:`pushpath.baselines.ppo`).

Group ``blackbox`` (``conf/blackbox/default.yaml``): CMA-ES (the ``cma``
package) over the open-loop direction sequence (see
:mod:`pushpath.baselines.blackbox`).
"""

from __future__ import annotations

from dataclasses import dataclass

from .fields import param


@dataclass
class PPOConfig:
    """PPO on ``pushpath/SurrogatePush-v0``: budget in episodes, SB3 hyper-parameters."""

    max_episodes: int = param(
        "episode budget (H timesteps each), as the agents' max_episodes", ge=1
    )
    n_seeds: int = param(
        "PPO learners per condition (fewer than the agents': PPO is ~100x slower)", ge=1
    )
    rollout_episodes: int = param("episodes per rollout: n_steps = rollout_episodes * H", ge=1)
    batch_size: int = param("minibatch size, timesteps", ge=2)
    n_epochs: int = param("optimisation epochs per rollout", ge=1)
    learning_rate: float = param("Adam learning rate", gt=0.0)
    gamma: float = param(
        "PPO's own discount of the env's rewards (not the study's gamma)", gt=0.0, le=1.0
    )
    gae_lambda: float = param("GAE lambda", ge=0.0, le=1.0)
    clip_range: float = param("PPO clip range epsilon", gt=0.0)
    ent_coef: float = param("entropy bonus coefficient", ge=0.0)


@dataclass
class BlackboxConfig:
    """CMA-ES over the H-step open-loop direction sequence, in [-1, 1]^(H A) coordinates."""

    max_episodes: int = param(
        "episode budget: every candidate sequence is one training episode", ge=1
    )
    sigma0: float = param(
        "CMA-ES initial step size, in the normalised coordinates ([-1, 1] = the action box)",
        gt=0.0,
    )
    popsize: int = param("candidates per generation; 0 = cma's default 4 + 3 ln(H A)", ge=0)


GROUP_SCHEMAS = [("ppo", "schema", PPOConfig), ("blackbox", "schema", BlackboxConfig)]
