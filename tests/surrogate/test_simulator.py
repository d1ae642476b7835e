"""The RBFN simulator as a batched task and as a Gymnasium env."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env

from pushpath.config import load_config
from pushpath.scene import geometry
from pushpath.surrogate import ENV_ID, RBFNPushTask, SurrogatePushEnv, fit_surrogate
from pushpath.surrogate.simulator import (
    BLOCK_ROWS,
    FusedApproximators,
    push_params,
    straight_push_states,
    unit_directions,
)
from pushpath.surrogate.synthetic import PK_REF
from pushpath.tasks import BatchedTask, StudyReturn


@pytest.fixture(scope="module")
def cfg():
    return load_config(["profile=smoke"])


@pytest.fixture(scope="module")
def task(frame, cfg, smoke_rbfn):
    surrogate, _ = fit_surrogate(frame, PK_REF, smoke_rbfn)
    return RBFNPushTask.from_config(surrogate, cfg)


def test_follows_the_protocol(task):
    assert isinstance(task, BatchedTask)
    assert (task.state_dim, task.action_dim, task.horizon) == (3, 2, 12)


@pytest.mark.parametrize(("theta", "alpha"), [(0, 0), (30, 15), (-60, 45), (12.5, -60)])
def test_direction_matches_the_scene_and_inverts(theta, alpha):
    d = unit_directions(
        torch.deg2rad(torch.tensor(float(theta), dtype=torch.float64)),
        torch.deg2rad(torch.tensor(float(alpha), dtype=torch.float64)),
    )
    assert np.allclose(d.numpy(), geometry.direction(theta, alpha), atol=1e-12)
    params = push_params(7.0 * d)
    assert np.allclose(params.numpy(), [theta, alpha, 7.0], atol=1e-9)
    assert np.allclose(params.numpy(), geometry.push_params(7.0 * d.numpy()), atol=1e-9)


def test_straight_actions_reach_p_max_along_one_direction(task):
    batch = 4
    states = task.reset(torch.zeros(batch, 3))
    assert torch.equal(states, torch.zeros(batch, 3, dtype=torch.float64))
    actions = torch.deg2rad(torch.tensor([[30.0, 15.0]], dtype=torch.float64)).expand(batch, 2)
    for _ in range(task.horizon):
        states, rewards = task.step(states, actions)
    expected = straight_push_states(30.0, 15.0, task.horizon, task.p_max_mm)[-1]
    assert torch.allclose(states, expected.expand(batch, 3), atol=1e-9)
    assert rewards.shape == (batch, 2)


def test_states_stay_in_the_measured_range(task):
    generator = torch.Generator().manual_seed(0)
    states = task.reset(torch.randn(256, 3, generator=generator, dtype=torch.float64))
    for _ in range(task.horizon):
        actions = 3.0 * torch.randn(256, 2, generator=generator, dtype=torch.float64)
        states, rewards = task.step(states, actions)
        assert (states >= task.state_low).all() and (states <= task.state_high).all()
        assert torch.isfinite(rewards).all() and (rewards[:, 1] <= 0).all()


def random_states(task, batch: int, seed: int) -> torch.Tensor:
    generator = torch.Generator().manual_seed(seed)
    unit = torch.rand(batch, 3, generator=generator, dtype=torch.float64)
    return task.state_low + unit * (task.state_high - task.state_low)


def test_fused_evaluation_equals_the_four_networks(task):
    states = random_states(task, 2 * BLOCK_ROWS + 37, seed=1)  # two blocks and a part
    fused = task.approximators(states)
    separate = torch.cat([task.surrogate.visual(states), task.surrogate.haptic(states)], dim=1)
    assert fused.shape == (len(states), 6)
    assert torch.allclose(fused, separate, rtol=1e-10, atol=1e-9)


def test_threads_pickles_and_gradients_each_get_a_correct_evaluation(task):
    import pickle
    from concurrent.futures import ThreadPoolExecutor

    states = random_states(task, 3 * BLOCK_ROWS + 1, seed=4)
    expected = task.approximators(states)
    with ThreadPoolExecutor(3) as pool:  # each thread its own block buffer
        results = list(pool.map(lambda _: task.approximators(states), range(6)))
    assert all(torch.equal(result, expected) for result in results)
    shipped = pickle.dumps(task.approximators)
    buffer_bytes = BLOCK_ROWS * task.approximators.weights.shape[0] * 8
    assert len(shipped) < buffer_bytes / 2  # no block buffer travels to a worker
    assert torch.equal(pickle.loads(shipped)(states), expected)
    x = states[:7].clone().requires_grad_(True)
    (gradient,) = torch.autograd.grad(task.approximators(x)[:, 0].sum(), x)
    y = states[:7].clone().requires_grad_(True)
    (reference,) = torch.autograd.grad(task.surrogate.visual(y)[:, 0].sum(), y)
    assert torch.allclose(gradient, reference, rtol=1e-8, atol=1e-10)


def test_the_reused_block_buffer_carries_nothing_between_calls(task):
    fresh = FusedApproximators(task.surrogate)
    small = random_states(task, 5, seed=2)
    expected = fresh(small)
    task.approximators(random_states(task, BLOCK_ROWS + 3, seed=3))  # fills the buffer
    assert torch.equal(task.approximators(small), expected)


def test_a_buffer_made_in_inference_mode_serves_calls_outside_it(task):
    # the learners and the CEM run in inference mode; the simulator outlives them
    fresh = FusedApproximators(task.surrogate)
    states = random_states(task, 9, seed=5)
    with torch.inference_mode():
        inside = fresh(states)  # the thread's first call makes its block buffer
    outside = fresh(states)
    assert not outside.is_inference() and torch.equal(outside, inside)


def test_haptic_reward_is_near_zero_at_the_initial_grasp(task):
    rewards = task.step_rewards(torch.zeros(1, 3, dtype=torch.float64))
    assert abs(float(rewards[0, 0])) < 0.1 and abs(float(rewards[0, 1])) < 1.0


def test_env_passes_the_checker_and_sums_to_the_study_return(task, cfg):
    env = SurrogatePushEnv(task, StudyReturn.from_config(cfg))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the checker's advice counts as a failure
        check_env(env, skip_render_check=True)
    assert ENV_ID in gym.registry
    obs, _ = env.reset(seed=3)
    total, step_rewards, ends = 0.0, [], []
    action = np.array([0.5, 0.2])
    for _ in range(task.horizon):
        obs, reward, terminated, truncated, info = env.step(action)
        total += reward
        step_rewards.append([info["r_stepV"], info["r_stepH"]])
        ends.append((terminated, truncated))
    # the episode terminates at H (never truncates), so SB3 does not bootstrap past it
    assert ends == [(False, False)] * (task.horizon - 1) + [(True, False)]
    expected = StudyReturn.from_config(cfg).total(torch.tensor(step_rewards, dtype=torch.float64))
    assert total == pytest.approx(float(expected), rel=1e-12)


def test_env_is_deterministic_for_a_seed(task, cfg):
    def rollout(seed):
        env = SurrogatePushEnv(task, StudyReturn.from_config(cfg))
        obs, _ = env.reset(seed=seed)
        trace = [obs]
        for _ in range(task.horizon):
            trace.append(env.step(np.array([0.1, -0.3]))[0])
        return np.array(trace)

    assert np.array_equal(rollout(7), rollout(7))


def test_sb3_sees_a_terminal_state_at_h_and_does_not_bootstrap(task, cfg):
    from stable_baselines3.common.vec_env import DummyVecEnv

    vec = DummyVecEnv([lambda: SurrogatePushEnv(task, StudyReturn.from_config(cfg))])
    vec.seed(0)
    vec.reset()
    for _ in range(task.horizon):
        _, _, dones, infos = vec.step(np.array([[0.1, -0.3]]))
    assert dones[0] and infos[0]["TimeLimit.truncated"] is False
