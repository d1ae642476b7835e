"""Training: batched equals alone, determinism, improvement, divergence, the tidy log."""

from __future__ import annotations

import subprocess
import sys

import pandas as pd
import pytest
import torch

from pushpath.agents import (
    LOG_COLUMNS,
    DivergenceError,
    SingularFisherError,
    evaluate,
    save_log,
    train_enac,
    train_reinforce,
)
from pushpath.agents.enac import apply_update, enac_policy
from pushpath.agents.learners import check_divergence
from pushpath.agents.reinforce import reinforce_policy

from .conftest import agent_config

TRAIN = {"reinforce": train_reinforce, "nac": train_enac}
EPISODES = {"reinforce": 30, "nac": 60}  # eNAC: batches of 25, 25 and a partial 10
NUMERIC = ["return", "visual_outcome", "haptic_outcome", "haptic_term", "baseline", "param_norm"]


def run(agent, task, learners, episodes=None, **kwargs):
    cfg = agent_config(agent, max_episodes=episodes or EPISODES[agent])
    return TRAIN[agent](task, cfg, learners, **kwargs)


@pytest.mark.parametrize("agent", ["reinforce", "nac"])
def test_batched_learner_equals_the_learner_run_alone(agent, task, learners):
    batched = run(agent, task, learners)
    for i in range(len(learners)):
        alone = run(agent, task, learners.subset([i]))
        in_batch = batched.learner(i)
        assert list(alone.log["seed"]) == list(in_batch["seed"])
        assert list(alone.log["condition"]) == list(in_batch["condition"])
        for column in NUMERIC:
            torch.testing.assert_close(
                torch.tensor(alone.log[column].to_numpy()),
                torch.tensor(in_batch[column].to_numpy()),
                rtol=1e-10,
                atol=1e-12,
            )
        torch.testing.assert_close(alone.params[0], batched.params[i], rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("agent", ["reinforce", "nac"])
def test_same_seed_same_numbers_and_conditions_share_their_noise(agent, task, learners):
    first, second = run(agent, task, learners), run(agent, task, learners)
    pd.testing.assert_frame_equal(first.log, second.log)
    # same seed under both conditions: the same start, different learning (k differs)
    log = first.log
    visual, haptic = log[log.learner == 0], log[log.learner == 2]
    assert visual.seed.iloc[0] == haptic.seed.iloc[0]
    assert visual.param_norm.iloc[0] == haptic.param_norm.iloc[0]
    assert not (visual["return"].to_numpy() == haptic["return"].to_numpy()).all()


SUBPROCESS = """
import sys
from pushpath.agents import Learners, train_enac, train_reinforce
from pushpath.config import load_config
from pushpath.tasks.lqr import LinearQuadraticTask
unit = "reward.visual_unit=deg"
rewards = [load_config([f"reward={{n}}", unit]).reward for n in ("visual", "visual_haptic")]
learners = Learners.grid([3, 4], rewards)
runs = (("reinforce", train_reinforce, {reinforce}), ("nac", train_enac, {nac}))
for agent, train, episodes in runs:
    cfg = load_config([f"agent={{agent}}", f"agent.max_episodes={{episodes}}"]).agent
    result = train(LinearQuadraticTask.default(), cfg, learners)
    result.log.to_csv(f"{{sys.argv[1]}}/{{agent}}.csv", index=False, float_format="%.17g")
"""


@pytest.mark.slow
def test_same_numbers_in_a_separate_process(task, learners, tmp_path):
    code = SUBPROCESS.format(**EPISODES)
    subprocess.run([sys.executable, "-c", code, str(tmp_path)], check=True, timeout=120)
    for agent in ("reinforce", "nac"):
        here = run(agent, task, learners).log
        there = pd.read_csv(tmp_path / f"{agent}.csv")
        for column in NUMERIC:
            assert (there[column].to_numpy() == here[column].to_numpy()).all(), column


def zero_mean_start(agent, task, n_learners):
    """The same start for every learner and both agents: the policy mean is 0 everywhere."""
    cfg = agent_config(agent)
    policy = reinforce_policy(task, cfg) if agent == "reinforce" else enac_policy(task, cfg)
    start = policy.initial_params(torch.Generator().manual_seed(0))
    if agent == "reinforce":
        start[-(cfg.action_dim * cfg.hidden_units + cfg.action_dim) :] = 0.0  # W2, b2 = 0
    return policy, start.expand(n_learners, -1).clone()


@pytest.mark.parametrize("agent", ["reinforce", "nac"])
@pytest.mark.slow
def test_both_agents_improve_on_the_lqr_from_the_same_start(agent, task, learners):
    policy, start = zero_mean_start(agent, task, len(learners))
    result = run(agent, task, learners, episodes=300, initial_params=start)
    cfg, k = agent_config(agent), learners.reward_weights
    before = evaluate(task, policy, start, k, cfg.gamma, learners.end_factor, 4000, seed=9)
    after = evaluate(task, policy, result.params, k, cfg.gamma, learners.end_factor, 4000, seed=9)
    # loose: every learner recovers at least 15% of its (negative) expected return in 300 episodes
    assert ((after - before) > 0.15 * before.abs()).all(), (before, after)


class PoisonedTask:
    """The LQR, but learner ``learner``'s step rewards are NaN in episode ``episode``."""

    def __init__(self, task, learner, n_learners, episode):
        self.task, self.learner, self.n_learners, self.episode = task, learner, n_learners, episode
        self.resets = 0

    def __getattr__(self, name):
        return getattr(self.task, name)

    def reset(self, noise):
        self.resets += bool(noise.any())  # count episodes, not the trainer's nominal-start query
        return self.task.reset(noise)

    def step(self, states, actions):
        next_states, rewards = self.task.step(states, actions)
        if self.resets == self.episode:
            rewards = rewards.clone().view(self.n_learners, -1, 2)
            rewards[self.learner] = float("nan")
            rewards = rewards.view(-1, 2)
        return next_states, rewards


def test_nan_return_stops_naming_seed_and_episode(task, learners):
    poisoned = PoisonedTask(task, learner=1, n_learners=len(learners), episode=7)
    with pytest.raises(
        DivergenceError, match=r"seed 4, condition 'visual'\) diverged at episode 7"
    ):
        run("reinforce", poisoned, learners)


def test_exploding_parameters_stop_naming_seed_and_episode(task, learners):
    cfg = agent_config("nac", max_param_norm=1e-3)
    with pytest.raises(DivergenceError, match=r"learner 0 \(seed 3.*episode 25: parameter norm"):
        train_enac(task, cfg, learners)


def test_singular_fisher_without_ridge_is_an_error_not_a_pseudo_inverse(task, learners):
    cfg = agent_config("nac", ridge=0.0, batch_size=5)
    with pytest.raises(SingularFisherError, match=r"seed 3.*episodes 1-5.*agent.ridge"):
        train_enac(task, cfg, learners)


def test_literal_update_is_the_slides_formula():
    params, natural = torch.tensor([[2.0, -1.0]]), torch.tensor([[0.5, 4.0]])
    standard = apply_update(params, natural, 0.5, 1, "standard")
    torch.testing.assert_close(standard, params + 0.5 * natural)
    step = 0.5 / 4  # n = 4: the fourth update
    torch.testing.assert_close(
        apply_update(params, natural, 0.5, 4, "literal"), (1 - step) * params + step * natural
    )


def test_tidy_log_has_one_row_per_learner_and_episode(task, learners, tmp_path):
    result = run("nac", task, learners)
    log = result.log
    assert len(log) == len(learners) * EPISODES["nac"]
    assert not log.duplicated(["learner", "episode"]).any()
    expected = {c for c in LOG_COLUMNS if "<i>" not in c} | {"mean_action_0", "mean_action_1"}
    assert set(log.columns) == expected
    assert sorted(log["update"].unique()) == [1, 2, 3]
    assert (log.loc[log.condition == "visual", "haptic_term"] == 0).all()
    assert (log.loc[log.condition == "visual_haptic", "haptic_term"] < 0).all()
    path = save_log(log, tmp_path / "logs" / "nac.csv")
    pd.testing.assert_frame_equal(pd.read_csv(path), log, check_dtype=False)


def test_divergence_error_carries_learner_episode_and_quantity(task, learners):
    poisoned = PoisonedTask(task, learner=1, n_learners=len(learners), episode=7)
    with pytest.raises(DivergenceError) as caught:
        run("reinforce", poisoned, learners)
    error = caught.value
    assert (error.learner, error.seed, error.condition, error.episode) == (1, 4, "visual", 7)
    assert error.quantity == "return" and error.bound is None
    assert error.reason == "return nan"


def test_parameter_divergence_names_its_bound(task, learners):
    with pytest.raises(DivergenceError) as caught:
        train_enac(task, agent_config("nac", max_param_norm=1e-3), learners)
    error = caught.value
    assert (error.quantity, error.bound, error.episode) == ("parameter norm", 1e-3, 25)
    assert error.value > 1e-3
    assert error.reason.endswith("after the update (bound max_param_norm=0.001)")


def test_a_non_finite_eligibility_is_divergence_not_a_singular_fisher(learners):
    eligibility = torch.zeros(len(learners), 5, 3, dtype=torch.float64)
    eligibility[2, 3, 1] = float("inf")
    returns = torch.zeros(len(learners), 5, dtype=torch.float64)
    params = torch.zeros(len(learners), 3, dtype=torch.float64)
    with pytest.raises(DivergenceError) as caught:
        check_divergence(learners, 11, returns, params, 10.0, eligibility)
    error = caught.value
    assert (error.learner, error.episode, error.quantity) == (2, 14, "eligibility")
    assert error.seed == learners.seeds[2] and error.condition == learners.conditions[2]
    check_divergence(learners, 11, returns, params, 10.0, torch.zeros_like(eligibility))


def test_singular_fisher_error_carries_learner_and_episodes(task, learners):
    with pytest.raises(SingularFisherError) as caught:
        train_enac(task, agent_config("nac", ridge=0.0, batch_size=5), learners)
    error = caught.value
    assert (error.seed, error.episode, error.last_episode) == (3, 1, 5)
    assert error.matrix == "Fisher matrix F" and "agent.ridge" in error.reason
