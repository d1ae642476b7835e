"""The end-to-end comparison on a small synthetic simulator: shapes, references, PPO jobs."""

from __future__ import annotations

import pandas as pd
import pytest

from pushpath.comparison import condition_configs, run_comparison, run_ppo
from pushpath.config import ConfigError, load_config
from pushpath.metrics.learned import episodes_before_learned
from pushpath.surrogate import fit_surrogate
from pushpath.surrogate.synthetic import PK_REF, synthetic_frame

SMOKE = ["profile=smoke"]


@pytest.fixture(scope="module")
def surrogate():
    return fit_surrogate(synthetic_frame(), PK_REF, load_config(SMOKE).rbfn)[0]


@pytest.fixture(scope="module")
def comparison(surrogate):
    return run_comparison(SMOKE, surrogate)


def test_every_agent_and_condition_is_trained_and_referenced(comparison):
    cfg = load_config(SMOKE)
    keys = comparison.log.groupby(["agent", "condition"]).seed.nunique()
    assert keys.to_dict() == {
        (a, c): cfg.n_seeds for a in ("nac", "reinforce") for c in ("visual", "visual_haptic")
    }
    assert len(comparison.log) == 4 * cfg.n_seeds * cfg.agent.max_episodes
    refs = comparison.references
    assert len(refs) == 4 * cfg.n_seeds
    assert (refs.r_opt > refs.r_init).all()  # the optimum beats every initial policy
    assert set(comparison.optima) == {"visual", "visual_haptic"}


def test_learned_table_has_one_row_per_learner(comparison):
    table = episodes_before_learned(comparison.log, comparison.references, 0.9, 5)
    assert len(table) == len(comparison.references)
    censored = table[~table.learned]
    assert (censored.episodes_before_learned == censored.budget).all()


def test_agent_overrides_reach_the_selected_agent_only(surrogate):
    other = run_comparison([*SMOKE, "n_seeds=1", "agent=nac", "agent.max_episodes=10"], surrogate)
    assert other.log.groupby("agent").episode.max().to_dict() == {"nac": 10, "reinforce": 20}
    assert other.log.groupby("agent").seed.nunique().to_dict() == {"nac": 1, "reinforce": 1}


def test_ppo_jobs_give_the_same_numbers_in_any_number_of_processes(surrogate, comparison):
    one, refs_one = run_ppo(SMOKE, surrogate, comparison.optima, n_jobs=1)
    two, refs_two = run_ppo(SMOKE, surrogate, comparison.optima, n_jobs=2)
    pd.testing.assert_frame_equal(one, two)
    pd.testing.assert_frame_equal(refs_one, refs_two)
    assert set(one.condition) == {"visual", "visual_haptic"} and set(one.agent) == {"ppo"}
    assert refs_one.r_opt.notna().all()


def test_reward_field_overrides_reach_both_conditions():
    rewards = condition_configs(["reward=visual_haptic", "reward.end_factor=5"])
    assert {r.name: r.end_factor for r in rewards.values()} == {"visual": 5.0, "visual_haptic": 5.0}
    assert rewards["visual_haptic"].k == [1.0, 0.01]


def test_agents_with_different_returns_are_refused(surrogate):
    with pytest.raises(ConfigError, match="agent.gamma differs"):
        run_comparison([*SMOKE, "agent=nac", "agent.gamma=0.9"], surrogate)
