"""Schemas of the comparison's baselines: PPO (stable-baselines3) and a black-box optimiser.

Group ``ppo`` (values in ``conf/ppo/default.yaml``, each with why). One rollout is
``rollout_episodes`` env copies times H steps (whole episodes, see
:mod:`pushpath.baselines.ppo`); the hyper-parameters come from the search of
:mod:`pushpath.baselines.ppo_search` on ``search_seeds``, kept apart from the
comparison's seeds.

Group ``blackbox`` (``conf/blackbox/default.yaml``): CMA-ES (the ``cma``
package) over the open-loop direction sequence (see
:mod:`pushpath.baselines.blackbox`).
"""

from __future__ import annotations

from dataclasses import dataclass

from .fields import ConfigError, param


@dataclass
class PPOConfig:
    """PPO on ``pushpath/SurrogatePush-v0``: budget in episodes, SB3 hyper-parameters."""

    max_episodes: int = param(
        "episode budget (H timesteps each), as the agents' max_episodes", ge=1
    )
    n_seeds: int = param("PPO learners per condition (seeds seed .. seed + n_seeds - 1)", ge=1)
    search_seeds: list[int] = param(
        "seeds of the hyper-parameter search (ppo_search), apart from the comparison's",
        ge=0,
        min_len=1,
    )
    rollout_episodes: int = param(
        "episodes per rollout = env copies (n_steps = H each); divides max_episodes", ge=1
    )
    batch_size: int = param("minibatch size, timesteps; divides rollout_episodes * H", ge=2)
    n_epochs: int = param("optimisation epochs per rollout", ge=1)
    learning_rate: float = param("Adam learning rate", gt=0.0)
    gamma: float = param(
        "PPO's (and VecNormalize's) discount of the env's rewards (not the study's gamma)",
        gt=0.0,
        le=1.0,
    )
    gae_lambda: float = param("GAE lambda", ge=0.0, le=1.0)
    clip_range: float = param("PPO clip range epsilon", gt=0.0)
    ent_coef: float = param("entropy bonus coefficient", ge=0.0)

    def check(self, prefix: str) -> None:
        if self.max_episodes % self.rollout_episodes:
            raise ConfigError(
                f"{prefix}rollout_episodes={self.rollout_episodes} must divide "
                f"{prefix}max_episodes={self.max_episodes} (whole rollouts, exactly the budget)"
            )
        if set(self.search_seeds) & set(range(self.n_seeds)):
            raise ConfigError(
                f"{prefix}search_seeds={self.search_seeds} overlap the evaluation seeds "
                f"0..{self.n_seeds - 1}: keep the search's seeds apart"
            )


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
