"""The PPO baseline: a smoke-size run is deterministic and logs in the agents' tidy format."""

from __future__ import annotations

import numpy as np
import pytest

from pushpath.agents import LOG_COLUMNS
from pushpath.baselines import train_ppo
from pushpath.config import load_config
from pushpath.metrics import episodes_before_learned


@pytest.fixture(scope="module")
def smoke():
    return load_config(["profile=smoke", "reward=visual_haptic"])


@pytest.fixture(scope="module")
def run(rbfn_task, smoke):
    def train(seeds):
        return train_ppo(
            rbfn_task, smoke.reward, smoke.agent.gamma, smoke.ppo, seeds, eval_episodes=100
        )

    return train


def test_ppo_smoke_run_is_deterministic_and_tidy(run, smoke):
    first, again, other = run([0, 1]), run([0, 1]), run([2])
    log = first.log
    budget = smoke.ppo.max_episodes
    expected = [c for c in LOG_COLUMNS if c != "mean_action_<i>"] + [
        "mean_action_0",
        "mean_action_1",
    ]
    assert list(log.columns) == expected
    assert log.equals(again.log) and first.initial_returns.equals(again.initial_returns)
    assert not np.array_equal(log.loc[log["seed"] == 0, "return"], other.log["return"])
    assert (log["agent"] == "ppo").all() and (log["condition"] == "visual_haptic").all()
    for _, runs in log.groupby("seed"):
        assert list(runs["episode"]) == list(range(1, budget + 1))
    rollout = smoke.ppo.rollout_episodes
    np.testing.assert_array_equal(log["update"], (log["episode"] - 1) // rollout + 1)
    assert (log["haptic_term"] <= 0).all() and (log["haptic_outcome"] <= 0).all()
    assert log["baseline"].isna().all()
    assert np.isfinite(log[["return", "visual_outcome", "param_norm"]].to_numpy()).all()
    # the first rollout runs the initial policy: its mean action at x_0 is 0 (zero-init bias)
    first_rollout = log[log["update"] == 1]
    assert (first_rollout[["mean_action_0", "mean_action_1"]] == 0).all().all()
    assert (log[["mean_action_0", "mean_action_1"]].abs() <= np.pi / 3 + 1e-12).all().all()


def test_learned_criterion_applies_to_the_ppo_log(run):
    result = run([0])
    refs = result.initial_returns.assign(r_opt=result.initial_returns["r_init"] + 100.0)
    table = episodes_before_learned(result.log, refs, threshold=0.9, window=5)
    assert len(table) == 1 and table["agent"].iloc[0] == "ppo"
    assert table["budget"].iloc[0] == len(result.log)
    # R_init is the initial policy's expected return: the first rollout's mean is near it
    first = result.log.loc[result.log["update"] == 1, "return"]
    assert abs(first.mean() - refs["r_init"].iloc[0]) < 4 * first.std() / np.sqrt(len(first)) + 1
