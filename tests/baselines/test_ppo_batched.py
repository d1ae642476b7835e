"""PPO's learners as one batch: SB3's PPO, learner for learner, and its stacked pieces."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import torch
from stable_baselines3.common.running_mean_std import RunningMeanStd as SB3RunningMeanStd
from torch import nn

from pushpath.baselines.ppo import train_ppo_learner
from pushpath.baselines.ppo_batched import Batch, train_ppo_batch
from pushpath.baselines.ppo_stacked import RunningMeanStd, StackedActorCritic, gaussian_log_prob
from pushpath.config import load_config
from pushpath.tasks import StudyReturn

SEEDS = [0, 3]


@pytest.fixture(scope="module")
def smoke():
    # 20 episodes in 4 rollouts of 5; evaluations every 2 episodes (inside rollouts too);
    # 3 minibatches per epoch and an entropy bonus, so their order and term matter
    overrides = ["metrics.eval_every=2", "ppo.batch_size=20", "ppo.ent_coef=0.01"]
    return load_config(["profile=smoke", "reward=visual_haptic", *overrides])


def batch_frames(task, cfg, seeds=SEEDS):
    return train_ppo_batch(
        task, cfg.reward, cfg.agent.gamma, cfg.ppo, seeds, cfg.metrics.eval_every, 100
    )


@pytest.fixture(scope="module")
def batched(rbfn_task, smoke):
    return batch_frames(rbfn_task, smoke)


@pytest.fixture(scope="module")
def one_by_one(rbfn_task, smoke):
    learners = [
        train_ppo_learner(rbfn_task, smoke.reward, smoke.agent.gamma, smoke.ppo, seed, 2, 100)
        for seed in SEEDS
    ]
    return (
        pd.concat([learner.log for learner in learners], ignore_index=True),
        [learner.reference for learner in learners],
        pd.concat([learner.evaluations for learner in learners], ignore_index=True),
    )


@pytest.mark.slow  # trains PPO with stable-baselines3 too
def test_a_batch_is_sb3s_learners_to_round_off(batched, one_by_one):
    log, references, evaluations = batched
    expected_log, expected_references, expected_evaluations = one_by_one
    assert references == expected_references  # R_init: the initial policies, exactly
    columns = ["return", "visual_outcome", "haptic_outcome", "param_norm", "mean_action_0"]
    first = log["update"] == 1  # SB3's initial parameters and action noise: float32 round-off
    np.testing.assert_allclose(
        log.loc[first, columns], expected_log.loc[first, columns], rtol=1e-6, atol=1e-9
    )
    # later rollouts follow updates whose stacked products round differently; learning
    # amplifies that, slowly over a few updates
    np.testing.assert_allclose(log[columns], expected_log[columns], rtol=1e-3, atol=1e-6)
    pd.testing.assert_frame_equal(
        log.drop(columns=columns), expected_log.drop(columns=columns), check_exact=False
    )
    pd.testing.assert_frame_equal(
        evaluations, expected_evaluations, check_exact=False, rtol=1e-3, atol=1e-6
    )
    assert (log.groupby("update").param_norm.nunique() == len(SEEDS)).all()  # learners apart


def test_a_batch_is_deterministic_and_its_learners_do_not_interact(rbfn_task, smoke, batched):
    log, references, _ = batched
    again = batch_frames(rbfn_task, smoke)
    pd.testing.assert_frame_equal(again[0], log, check_exact=True)
    assert again[1] == references
    alone, alone_refs, _ = batch_frames(rbfn_task, smoke, seeds=SEEDS[1:])
    in_batch = log[log.seed == SEEDS[1]].reset_index(drop=True)
    assert alone_refs == references[1:]
    np.testing.assert_allclose(in_batch["return"], alone["return"], rtol=1e-4)


def test_a_batch_logs_the_budget_and_counts_every_observation(rbfn_task, smoke):
    study = StudyReturn.of_reward(smoke.reward, smoke.agent.gamma)
    batch = Batch(rbfn_task, study, smoke.ppo, SEEDS, 0, 10, 0)
    batch.train()
    ppo = smoke.ppo
    seen = ppo.rollout_episodes + ppo.max_episodes * smoke.agent.horizon
    assert batch.obs_stats.count == pytest.approx(1e-4 + seen, abs=1e-9)
    assert [len(rows) for rows in batch.rows] == [ppo.max_episodes] * len(SEEDS)
    assert [row["update"] for row in batch.rows[0]] == [
        1 + e // ppo.rollout_episodes for e in range(ppo.max_episodes)
    ]


def test_running_statistics_equal_vecnormalizes():
    rng = np.random.default_rng(0)
    ours, theirs = RunningMeanStd(2, (3,)), [SB3RunningMeanStd(shape=(3,)) for _ in range(2)]
    for _ in range(5):
        batch = rng.normal(2.0, 3.0, size=(2, 7, 3))
        ours.update(torch.as_tensor(batch))
        for learner, stats in enumerate(theirs):
            stats.update(batch[learner])
    for learner, stats in enumerate(theirs):
        np.testing.assert_allclose(ours.mean[learner], stats.mean, rtol=1e-12)
        np.testing.assert_allclose(ours.var[learner], stats.var, rtol=1e-12)
        assert ours.count == pytest.approx(stats.count)


def policies(n: int) -> list[nn.Module]:
    from gymnasium import spaces
    from stable_baselines3.common.policies import ActorCriticPolicy

    obs = spaces.Box(-1.0, 1.0, shape=(3,))
    actions = spaces.Box(-1.0, 1.0, shape=(2,))
    built = []
    for seed in range(n):
        torch.manual_seed(seed)
        policy = ActorCriticPolicy(obs, actions, lambda _: 1e-3)
        with torch.no_grad():
            policy.log_std.add_(0.1 * (seed + 1))  # a std apart from 1
        built.append(policy)
    return built


def test_the_stacked_network_is_each_sb3_policy():
    sb3 = policies(3)
    stacked = StackedActorCritic(sb3)
    obs = torch.randn(3, 5, 3, generator=torch.Generator().manual_seed(1))
    mean, std, values = stacked(obs)
    for learner, policy in enumerate(sb3):
        actions = torch.randn(5, 2, generator=torch.Generator().manual_seed(learner))
        value, log_prob, entropy = policy.evaluate_actions(obs[learner], actions)
        distribution = policy.get_distribution(obs[learner]).distribution
        torch.testing.assert_close(mean[learner], distribution.mean, rtol=1e-5, atol=1e-6)
        torch.testing.assert_close(std[learner].expand(5, 2), distribution.stddev)
        torch.testing.assert_close(values[learner], value.flatten(), rtol=1e-5, atol=1e-6)
        ours = gaussian_log_prob(actions, mean[learner], std[learner])
        torch.testing.assert_close(ours, log_prob, rtol=1e-5, atol=1e-5)
        parameters = torch.cat([p.detach().flatten() for p in policy.parameters()])
        torch.testing.assert_close(stacked.norms()[learner], parameters.norm())


def test_gradient_clipping_is_torchs_per_learner():
    sb3 = policies(2)
    stacked = StackedActorCritic(sb3)
    generator = torch.Generator().manual_seed(2)
    obs, actions = torch.randn(2, 4, 3, generator=generator), torch.randn(2, 4, 2)
    scale = torch.tensor([100.0, 1e-3])  # one learner clipped, one not
    mean, std, values = stacked(obs)
    losses = values.sum(1) + gaussian_log_prob(actions, mean, std).sum(1)
    (losses * scale).sum().backward()
    stacked.clip_grad_norms_(0.5)
    norms = torch.cat([p.grad.flatten(1) for p in stacked.params], dim=1).norm(dim=1)
    assert norms[0] == pytest.approx(0.5, rel=1e-5) and norms[1] < 0.5
    for learner, policy in enumerate(sb3):
        value, log_prob, _ = policy.evaluate_actions(obs[learner], actions[learner])
        ((value.sum() + log_prob.sum()) * scale[learner]).backward()
        torch.nn.utils.clip_grad_norm_(policy.parameters(), 0.5)
        for ours, theirs in zip(stacked.params, policy.parameters(), strict=True):
            torch.testing.assert_close(ours.grad[learner], theirs.grad, rtol=1e-4, atol=1e-7)
