"""The evaluation schedule: which parameters each evaluation sees, and that it changes nothing."""

from __future__ import annotations

import pandas as pd
import pytest
import torch

from pushpath.agents import (
    EVALUATION_COLUMNS,
    evaluate,
    evaluation_frame,
    mean_path,
    train_enac,
    train_reinforce,
)
from pushpath.agents.reinforce import reinforce_policy
from pushpath.agents.rollout import rollout

from ..counting import RewardRowCounter
from .conftest import agent_config

TRAIN = {"reinforce": train_reinforce, "nac": train_enac}


def test_an_evaluation_inside_an_enac_batch_sees_the_parameters_before_its_update(task, learners):
    # m = 50, evaluations every 25: episode 25 is mid-batch (initial parameters still in force)
    cfg = agent_config("nac", max_episodes=100, batch_size=50)
    result = train_enac(task, cfg, learners, eval_every=25)
    assert result.snapshot_episodes == (0, 25, 50, 75, 100)
    snaps = result.snapshots
    assert torch.equal(snaps[0], result.initial_params) and torch.equal(snaps[1], snaps[0])
    assert not torch.equal(snaps[2], snaps[1]) and torch.equal(snaps[3], snaps[2])
    assert torch.equal(snaps[4], result.params)


@pytest.mark.parametrize("agent", ["reinforce", "nac"])
def test_evaluating_changes_no_training_number(agent, task, learners):
    cfg = agent_config(agent, max_episodes=50)
    plain = TRAIN[agent](task, cfg, learners)
    evaluated = TRAIN[agent](task, cfg, learners, eval_every=10)
    pd.testing.assert_frame_equal(plain.log, evaluated.log)
    assert torch.equal(plain.params, evaluated.params)
    assert plain.snapshots is None and evaluated.snapshots.shape[0] == 6


@pytest.mark.parametrize("agent", ["reinforce", "nac"])
def test_the_frame_is_the_noise_free_mean_path_of_each_snapshot(agent, task, learners):
    cfg = agent_config(agent, max_episodes=50)
    result = TRAIN[agent](task, cfg, learners, eval_every=25)
    frame = evaluation_frame(result, task)
    assert list(frame.columns) == EVALUATION_COLUMNS
    assert len(frame) == 3 * len(learners) and set(frame.episode) == {0, 25, 50}
    last = mean_path(task, result.policy, result.params).step_rewards[:, 0, -1, 0]
    for i, (seed, condition) in enumerate(zip(learners.seeds, learners.conditions, strict=True)):
        row = frame[(frame.seed == seed) & (frame.condition == condition) & (frame.episode == 50)]
        assert row.visual_outcome.item() == last[i].item()
        assert row.agent.item() == agent


def test_a_result_without_snapshots_names_the_fix(task, learners):
    result = train_reinforce(task, agent_config("reinforce", max_episodes=5), learners)
    with pytest.raises(ValueError, match="eval_every"):
        evaluation_frame(result, task)


def test_learners_with_the_same_parameters_share_their_monte_carlo_episodes(task, learners):
    """R_init's Monte Carlo runs each distinct parameter vector once (eNAC's learners all start
    at 0), and every learner's value is the one it gets evaluated alone."""
    policy = reinforce_policy(task, agent_config("reinforce"))
    distinct = torch.stack(
        [policy.initial_params(torch.Generator().manual_seed(s)) for s in (1, 2)]
    )
    params = distinct[[0, 1, 0, 0]]  # four learners, two parameter vectors
    k, gamma, end, episodes = learners.reward_weights, 0.9, learners.end_factor, 50
    counted = RewardRowCounter(task)
    values = evaluate(counted, policy, params, k, gamma, end, episodes, seed=3)
    assert counted.rows == 2 * episodes * task.horizon
    for i in range(4):
        alone = evaluate(task, policy, params[i : i + 1], k[i : i + 1], gamma, end, episodes, 3)
        torch.testing.assert_close(values[i : i + 1], alone, rtol=1e-15, atol=0)
    # the same numbers as one rollout per learner, on the common noise
    generator = torch.Generator().manual_seed(3)
    initial = torch.randn(episodes, task.state_dim, generator=generator, dtype=torch.float64)
    noise = torch.randn(
        episodes, task.horizon, task.action_dim, generator=generator, dtype=torch.float64
    )
    each = rollout(
        task, policy, params, initial.expand(4, -1, -1), noise.expand(4, -1, -1, -1), k, gamma, end
    )
    torch.testing.assert_close(values, each.returns.mean(dim=1), rtol=1e-15, atol=0)
    # -0.0 is not 0.0 here: a path through atan2 can tell them apart
    signed = torch.zeros(2, policy.n_params, dtype=torch.float64)
    signed[1, 0] = -0.0
    counted.rows = 0
    evaluate(counted, policy, signed, k[:2], gamma, end, episodes, seed=3)
    assert counted.rows == 2 * episodes * task.horizon
