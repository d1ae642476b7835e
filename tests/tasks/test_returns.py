"""The study's return against numbers worked out by hand (H = 3, powers of two: exact)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest
import torch

from pushpath.config import load_config
from pushpath.tasks import StudyReturn, return_weights

DTYPE = torch.float64
GAMMA, END_FACTOR = 0.5, 10.0
# [r_stepV, r_stepH] of x_1, x_2, x_3
STEP_REWARDS = torch.tensor([[2.0, -10.0], [4.0, -20.0], [6.0, -30.0]], dtype=DTYPE)
# With k = [1, 1/4]: discounts gamma^(H-t) = 1/4, 1/2 for t = 1, 2 (x_3 enters only via r_end)
#   visual = 1/4 * 2 + 1/2 * 4                 = 2.5
#   haptic = 1/4 * (1/4 * -10 + 1/2 * -20)     = -3.125
#   end    = 10 * 6                            = 60
#   total  = 2.5 - 3.125 + 60                  = 59.375
# Env rewards: 1/4 (2 - 10/4) = -0.125, 1/2 (4 - 20/4) = -0.5, 60.


@pytest.fixture
def study_return():
    return StudyReturn([1.0, 0.25], GAMMA, END_FACTOR)


def test_weights_discount_late_steps_least_and_drop_the_last():
    weights = StudyReturn([1.0, 0.0], 0.8, END_FACTOR).weights(4)
    assert weights.dtype == DTYPE
    assert torch.allclose(weights, torch.tensor([0.512, 0.64, 0.8, 0.0], dtype=DTYPE), rtol=1e-15)


def test_total_and_terms_of_one_episode(study_return):
    assert float(study_return.total(STEP_REWARDS)) == 59.375
    terms = study_return.terms(STEP_REWARDS)
    assert (float(terms.visual), float(terms.haptic), float(terms.end)) == (2.5, -3.125, 60.0)


def test_env_rewards_are_the_hand_computed_ones(study_return):
    rewards = [float(study_return.step_reward(t, 3, STEP_REWARDS[t - 1])) for t in (1, 2, 3)]
    assert rewards == [-0.125, -0.5, 60.0]
    with pytest.raises(ValueError, match="outside 1..3"):
        study_return.step_reward(4, 3, STEP_REWARDS[0])


def test_one_condition_per_learner_broadcasts_over_episodes():
    # learners x episodes x H x 2: episode 2 has twice the rewards of episode 1
    rewards = torch.stack([STEP_REWARDS, 2 * STEP_REWARDS]).expand(2, 2, 3, 2)
    k = torch.tensor([[1.0, 0.25], [1.0, 0.0]], dtype=DTYPE)[:, None, :]  # (L, 1, 2)
    study_return = StudyReturn(k, GAMMA, END_FACTOR)
    expected = torch.tensor([[59.375, 118.75], [62.5, 125.0]], dtype=DTYPE)
    assert torch.equal(study_return.total(rewards), expected)
    haptic = study_return.terms(rewards).haptic
    assert torch.equal(haptic, torch.tensor([[-3.125, -6.25], [0.0, 0.0]], dtype=DTYPE))
    assert not torch.signbit(haptic[1]).any()


def test_from_config_reads_the_reward_and_the_agents_discount():
    cfg = load_config(["reward=visual_haptic", "reward.visual_unit=deg"])
    study_return = StudyReturn.from_config(cfg)
    assert torch.equal(study_return.k, torch.tensor([1.0, 0.01], dtype=DTYPE))
    assert (study_return.gamma, study_return.end_factor) == (0.8, 10.0)


def test_rad_scales_only_the_visual_terms_by_pi_over_180():
    rad = StudyReturn.from_config(load_config(["reward=visual_haptic", "reward.visual_unit=rad"]))
    deg = StudyReturn.from_config(load_config(["reward=visual_haptic"]))  # the default unit
    assert rad.k[1] == deg.k[1] == 0.01  # haptic in PDC counts in both readings
    assert rad.k[0] == math.pi / 180 and rad.end_factor == 10.0 * math.pi / 180
    rewards = torch.tensor([[2.0, -30.0], [4.0, -10.0], [6.0, -5.0]], dtype=DTYPE)  # (H, 2), deg
    terms_rad, terms_deg = rad.terms(rewards), deg.terms(rewards)
    assert torch.isclose(terms_rad.visual, torch.deg2rad(terms_deg.visual))
    assert torch.isclose(terms_rad.end, torch.deg2rad(terms_deg.end))
    assert torch.equal(terms_rad.haptic, terms_deg.haptic)


def test_an_unknown_visual_unit_is_named():
    reward = SimpleNamespace(k=[1.0, 0.0], end_factor=10.0, visual_unit="grad")
    with pytest.raises(ValueError, match="visual_unit='grad'"):
        return_weights(reward)
