"""Closing the loop: executed paths end where the simulator says; 12 segments = one push."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch

from pushpath.agents import Learners, train_enac
from pushpath.config import load_config
from pushpath.metrics import sequence_returns
from pushpath.metrics.transfer import best_straight_push, cumulative_push, transfer_table
from pushpath.scene import PushScene
from pushpath.surrogate.synthetic import synthetic_frame

ROTATION_TOLERANCE_DEG = 0.05  # 12 segments vs one push of the same length (measured <= 0.015)


@pytest.fixture(scope="module")
def scene(cfg):
    with PushScene(cfg.scene, cfg.sensors) as built:
        yield built


def test_executed_paths_end_at_the_simulators_cumulative_displacement(scene, rbfn_task):
    generator = torch.Generator().manual_seed(0)
    for _ in range(3):
        angles = (
            torch.rand(rbfn_task.horizon, 2, generator=generator, dtype=torch.float64) * 2 - 1
        ) * torch.deg2rad(torch.tensor(45.0))  # inside the box: no clip
        _, states, _ = sequence_returns(
            rbfn_task, angles[None], torch.tensor([1.0, 0.0]), 0.8, 10.0
        )
        directions = torch.rad2deg(angles).numpy()
        pushed = scene.push_path([tuple(d) for d in directions], rbfn_task.step_mm)
        sim_final = states[0, -1].numpy()
        executed = (pushed.theta_deg, pushed.alpha_deg, pushed.length_mm)
        np.testing.assert_allclose(executed, sim_final, atol=1e-9)
        np.testing.assert_allclose(
            cumulative_push(directions, rbfn_task.step_mm), sim_final, atol=1e-9
        )
        assert pushed.valid, pushed.reason


@pytest.mark.parametrize("theta, alpha", [(0.0, 0.0), (30.0, 0.0), (-45.0, 30.0), (60.0, -30.0)])
def test_a_straight_path_in_12_segments_matches_one_straight_push(scene, theta, alpha):
    single = scene.push(theta, alpha, 10.0)
    path = scene.push_path([(theta, alpha)] * 12, 10.0 / 12)
    assert path.length_mm == pytest.approx(10.0)
    difference = np.abs(path.true_rotvec_deg - single.true_rotvec_deg).max()
    assert difference < ROTATION_TOLERANCE_DEG, (single.true_rotvec_deg, path.true_rotvec_deg)


def test_best_straight_push_of_the_synthetic_grid():
    # known response: yaw = 1.2 L sin(theta) cos(alpha): best at theta 60, alpha 0, L 10
    best = best_straight_push(synthetic_frame(), [0.0, 0.0, 1.0])
    assert (best["theta_deg"], best["alpha_deg"], best["length_mm"]) == (60.0, 0.0, 10.0)
    assert best["r_stepV"] == pytest.approx(12.0 * np.sin(np.radians(60.0)))


def test_transfer_table_of_a_small_batch(scene, rbfn_task, rewards):
    agent = dataclasses.replace(load_config(["agent=nac"]).agent, max_episodes=25)
    result = train_enac(rbfn_task, agent, Learners.grid([0, 1], rewards))
    table = transfer_table(scene, rbfn_task, result, synthetic_frame())
    assert len(table) == 4
    assert list(table["condition"]) == ["visual", "visual", "visual_haptic", "visual_haptic"]
    unclipped = table[~table["sim_clipped"]]
    np.testing.assert_allclose(unclipped["path_length_mm"], unclipped["sim_length_mm"], atol=1e-6)
    assert np.isfinite(table["achieved_r_stepV"]).all()
    assert (table["straight_r_stepV"] == table["straight_r_stepV"].iloc[0]).all()
    np.testing.assert_allclose(
        table["achieved_minus_predicted"], table["achieved_r_stepV"] - table["predicted_r_stepV"]
    )
