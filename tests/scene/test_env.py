"""The Gymnasium environment pushpath/BulletPush-v0."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import torch
from gymnasium.utils.env_checker import check_env

from pushpath.scene import ENV_ID
from pushpath.tasks import StudyReturn


def test_env_passes_check_env():
    env = gym.make(ENV_ID)  # no arguments: the default config's task
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_episode_return_is_the_studys_formula():
    env = gym.make(ENV_ID).unwrapped
    obs, _ = env.reset(seed=0)
    assert obs.shape == (6,) and obs[2] == 0.0
    total, steps, info, step_rewards = 0.0, 0, {}, []
    terminated = False
    while not terminated:
        obs, reward, terminated, truncated, info = env.step(np.array([0.5, 0.0], np.float32))
        assert not truncated  # the end at H is terminal: SB3 does not bootstrap past it
        total += reward
        steps += 1
        step_rewards.append([info["r_stepV"], info["r_stepH"]])
    assert steps == env.horizon and info["valid"]
    study_return = StudyReturn.from_config(env.config)
    expected = float(study_return.total(torch.tensor(step_rewards, dtype=torch.float64)))
    assert np.isclose(total, expected, rtol=1e-12, atol=0)
    assert obs[2] == np.float32(env.p_max)  # cumulative push reached P_max
    assert obs[0] == np.float32(30.0)  # action 0.5 -> theta = 30 deg
    # visual-only reward on the main lobe (-z desired): theta = 30 turns the object about -z
    assert info["r_stepV"] > 2.0 and total > 0
    env.close()


def test_the_last_reward_reads_the_settled_object_as_push_path_does():
    """Issue 21: without the settle the env read 6.25 deg at the straight optimum where the
    grid reads 7.14; an episode's final r_stepV is now push_path's on the same path."""
    env = gym.make(ENV_ID).unwrapped
    env.reset(seed=0)
    rng = np.random.default_rng(3)
    actions = [np.array([0.5, 0.1], np.float32) + rng.uniform(-0.2, 0.2, 2) for _ in range(12)]
    directions, terminated = [], False
    for action in actions[: env.horizon]:
        _, _, terminated, _, info = env.step(action.astype(np.float32))
        directions.append(info["direction_deg"])
    assert terminated and info["valid"]
    result = env.scene.push_path(directions, env.p_max / env.horizon)
    expected = float(np.dot(result.visual_rotvec_deg, env.desired))
    assert np.isclose(info["r_stepV"], expected, rtol=0, atol=1e-6)
    env.close()


def test_env_render():
    env = gym.make(ENV_ID, render_mode="rgb_array")
    env.reset(seed=1)
    img = env.render()
    assert img.shape == (480, 640, 3) and img.dtype == np.uint8
    env.close()
