"""The return's scale is a step size in disguise (issue 20): rewards times c train exactly as
alpha times c for REINFORCE (``alpha (R - b) e``) and eNAC's ``alpha g_n``; the scale-free
step ignores the scale; the slides' literal rule does neither."""

from __future__ import annotations

import dataclasses

import pytest
import torch

from pushpath.agents import Learners, train_enac, train_reinforce

from .conftest import agent_config

SCALE = 180.0 / 3.141592653589793  # the deg/rad ratio: the unit change the study leaves open
TRAIN = {"reinforce": train_reinforce, "nac": train_enac}
EPISODES = {"reinforce": 40, "nac": 100}  # REINFORCE 40 updates; eNAC 4 batches of 25


def scaled(learners: Learners, c: float) -> Learners:
    """The same learners with every reward (both weights and the end factor) times c."""
    return dataclasses.replace(
        learners, reward_weights=learners.reward_weights * c, end_factor=learners.end_factor * c
    )


def final_params(agent, task, learners, **changes):
    cfg = agent_config(agent, max_episodes=EPISODES[agent], **changes)
    return TRAIN[agent](task, cfg, learners).params


@pytest.mark.parametrize(("agent", "update"), [("reinforce", None), ("nac", "standard")])
@pytest.mark.parametrize("c", [SCALE, 1.0 / SCALE])
def test_rewards_times_c_train_as_alpha_times_c(agent, update, c, task, learners):
    rule = {} if update is None else {"update": update}
    alpha = agent_config(agent).learning_rate / 10.0  # small enough that 40-100 updates stay sane
    by_reward = final_params(agent, task, scaled(learners, c), learning_rate=alpha, **rule)
    by_alpha = final_params(agent, task, learners, learning_rate=alpha * c, **rule)
    initial = final_params(agent, task, learners, learning_rate=0.0, **rule)
    assert not torch.allclose(by_alpha, initial)  # the learners moved: the check has teeth
    torch.testing.assert_close(by_reward, by_alpha, rtol=1e-9, atol=1e-12)


def test_scale_free_nac_ignores_the_rewards_scale(task, learners):
    alpha = agent_config("nac").learning_rate / 10.0
    plain = final_params("nac", task, learners, learning_rate=alpha, update="scale_free")
    rescaled = final_params(
        "nac", task, scaled(learners, SCALE), learning_rate=alpha, update="scale_free"
    )
    torch.testing.assert_close(rescaled, plain, rtol=1e-9, atol=1e-12)


def test_the_literal_rule_is_not_a_step_size_in_disguise(task, learners):
    """(1 - alpha/n) theta + (alpha/n) g_n: alpha also shrinks theta, so a scaled reward is
    not a scaled alpha; this is why the literal rule has its own curve."""
    alpha = agent_config("nac").learning_rate / 10.0
    by_reward = final_params(
        "nac", task, scaled(learners, SCALE), learning_rate=alpha, update="literal"
    )
    by_alpha = final_params("nac", task, learners, learning_rate=alpha * SCALE, update="literal")
    assert not torch.allclose(by_reward, by_alpha, rtol=1e-3)
