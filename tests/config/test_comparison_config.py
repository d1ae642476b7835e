"""The comparison's config: metrics (criterion, CEM) and PPO compose and validate."""

from __future__ import annotations

import pytest

from pushpath.config import ConfigError, load_config


def test_ppo_follows_the_nac_budget_and_smoke_shrinks_the_searches():
    """PPO and the agents censor at the same budget, in every profile; the smoke profile
    shortens CEM."""
    cfg, smoke = load_config([]), load_config(["profile=smoke"])
    assert cfg.ppo.max_episodes == load_config(["agent=nac"]).agent.max_episodes
    assert smoke.ppo.max_episodes == smoke.agent.max_episodes < cfg.ppo.max_episodes
    assert smoke.metrics.cem_iterations < cfg.metrics.cem_iterations
    assert cfg.metrics.cem_population >= 2 and 0 < cfg.metrics.cem_elite_fraction <= 1


@pytest.mark.parametrize(
    "override",
    [
        "metrics.cem_elite_fraction=0",
        "ppo.gamma=1.5",
        "ppo.rollout_episodes=0",
        "metrics.test_alpha=1",
        "metrics.confidence=0",
        "metrics.bootstrap_resamples=10",
    ],
)
def test_out_of_range_is_rejected(override):
    with pytest.raises(ConfigError):
        load_config([override])
