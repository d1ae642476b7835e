"""PhysicsPushTask: the BatchedTask protocol in pybullet, against the env and the simulator."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from pushpath.config import load_config
from pushpath.pathstudy.task import PhysicsPushTask
from pushpath.scene import BulletPushEnv, PushScene
from pushpath.surrogate.simulator import push_params, unit_directions
from pushpath.tasks import DTYPE, BatchedTask

PATH_DEG = [(38.0 + 2 * k, -5.0 + k) for k in range(12)]  # a curve through the main lobe


@pytest.fixture(scope="module")
def cfg():
    return load_config([])


def actions_rad(path_deg, rows: int = 1) -> torch.Tensor:
    return torch.deg2rad(torch.tensor(path_deg, dtype=DTYPE)).expand(rows, -1, -1)


def run(task, actions: torch.Tensor, noise: torch.Tensor | None = None):
    """States (B, H+1, 3) and step rewards (B, H, 2) of open-loop actions (B, H, 2) rad."""
    rows = actions.shape[0]
    noise = torch.zeros(rows, 3, dtype=DTYPE) if noise is None else noise
    states, rewards = [task.reset(noise)], []
    for k in range(task.horizon):
        nxt, reward = task.step(states[-1], actions[:, k])
        states.append(nxt)
        rewards.append(reward)
    return torch.stack(states, 1), torch.stack(rewards, 1)


def test_it_follows_the_batched_task_protocol(cfg):
    with PhysicsPushTask(cfg) as task:
        assert isinstance(task, BatchedTask)
        assert task.horizon == cfg.agent.horizon and task.step_mm == pytest.approx(10.0 / 12)


def test_an_episode_reads_what_the_env_reads_and_ends_on_push_path(cfg):
    with PhysicsPushTask(cfg) as task:
        _, rewards = run(task, actions_rad(PATH_DEG))
    env = BulletPushEnv(config=cfg)
    env.reset(seed=0)
    low, high = np.array(env.theta_range), np.array(env.alpha_range)
    env_rewards = []
    for theta, alpha in PATH_DEG:
        action = [
            2 * (theta - low[0]) / (low[1] - low[0]) - 1,
            2 * (alpha - high[0]) / (high[1] - high[0]) - 1,
        ]
        *_, info = env.step(np.array(action))
        env_rewards.append([info["r_stepV"], info["r_stepH"]])
    env.close()
    # the same moves from two codes (torch vs numpy set-points): equal to round-off
    np.testing.assert_allclose(rewards[0].numpy(), np.array(env_rewards), atol=1e-6)
    with PushScene(cfg.scene, cfg.sensors) as scene:
        pushed = scene.push_path(PATH_DEG, 10.0 / 12)
    desired = np.asarray(cfg.reward.desired_rotation, float)
    final = float(pushed.visual_rotvec_deg @ (desired / np.linalg.norm(desired)))
    assert float(rewards[0, -1, 0]) == pytest.approx(final, abs=1e-6)
    assert final > 3.0  # the path turns the object


def test_its_states_are_the_simulators_transition(cfg):
    noise = torch.tensor([[0.5, -1.0, 2.0], [0.0, 0.0, 0.0]], dtype=DTYPE)
    actions = actions_rad([(70.0, -80.0)] * 6 + [(-10.0, 20.0)] * 6, rows=2)  # clipped
    with PhysicsPushTask(cfg) as task:
        states, _ = run(task, actions, noise)
        expected = [task.reset(noise)]
        clipped = torch.maximum(torch.minimum(actions, task.action_high), task.action_low)
        for k in range(task.horizon):
            x = expected[-1]
            here = x[:, 2:3] * unit_directions(torch.deg2rad(x[:, 0]), torch.deg2rad(x[:, 1]))
            step = task.step_mm * unit_directions(clipped[:, k, 0], clipped[:, k, 1])
            expected.append(task.clip_state(push_params(here + step)))
    np.testing.assert_allclose(states.numpy(), torch.stack(expected, 1).numpy(), atol=1e-12)
    assert float(states[0, 0, 2]) == pytest.approx(0.2)  # |noise| * rbfn.initial_noise_mm


def test_two_tasks_give_the_same_numbers(cfg):
    actions = actions_rad(PATH_DEG, rows=2)
    with PhysicsPushTask(cfg) as one, PhysicsPushTask(cfg) as two:
        assert torch.equal(run(one, actions)[1], run(two, actions)[1])
        assert torch.equal(run(one, actions)[1][0], run(one, actions)[1][1])  # rows alike


def test_a_lost_grasp_freezes_the_row():
    strict = load_config(["scene.physics.max_rotation_deg=2.0"])  # turning 2 deg is "lost"
    actions = torch.cat([actions_rad(PATH_DEG), actions_rad([(-60.0, 60.0)] * 12)])
    with PhysicsPushTask(strict) as task:
        states, rewards = run(task, actions)
        lost = task.lost_rows
        assert lost.tolist() == [True, False] and task.lost_episodes == 1
    moved = (states[0, 1:] != states[0, :-1]).any(-1).numpy()  # (H,): step k moved the push
    last = int(np.flatnonzero(moved)[-1])  # the last valid step
    frozen = rewards[0, last + 1 :]
    assert len(frozen) > 0 and torch.equal(frozen, rewards[0, last].expand_as(frozen))
    assert moved[: last + 1].all() and rewards[1, -1, 0] != rewards[1, -2, 0]  # row 1 runs on
    assert float(rewards[0].max(0).values[0]) <= 2.0 + 1e-9  # no reward past the bound


def test_a_batch_larger_than_its_scenes_is_refused(cfg):
    with PhysicsPushTask(cfg, max_scenes=2) as task:
        with pytest.raises(ValueError, match="max_scenes=2"):
            task.reset(torch.zeros(3, 3, dtype=DTYPE))
