"""Learned paths executed in physics: they end where the simulator says, 12 segments are one
push, the simulator is path-independent, and the transfer table of a small batch."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch

from pushpath.agents import Learners, train_enac
from pushpath.config import load_config
from pushpath.metrics import sequence_returns
from pushpath.scene import PushScene, direction, push_params
from pushpath.surrogate.synthetic import synthetic_frame
from pushpath.transfer import (
    cumulative_push,
    straight_push_outcome,
    transfer_table,
)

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


def test_transfer_table_of_a_small_batch(scene, rbfn_task, rewards):
    agent = dataclasses.replace(load_config(["agent=nac"]).agent, max_episodes=25)
    result = train_enac(rbfn_task, agent, Learners.grid([0, 1], rewards))
    continuous = {"theta_deg": 50.0, "alpha_deg": -5.0, "r_stepV": 1.5}
    table = transfer_table(scene, rbfn_task, result, synthetic_frame(), continuous=continuous)
    assert len(table) == 4
    assert list(table["condition"]) == ["visual", "visual", "visual_haptic", "visual_haptic"]
    unclipped = table[~table["sim_clipped"]]
    np.testing.assert_allclose(unclipped["path_length_mm"], unclipped["sim_length_mm"], atol=1e-6)
    assert np.isfinite(table["achieved_r_stepV"]).all()
    assert (table["straight_r_stepV"] == table["straight_r_stepV"].iloc[0]).all()
    np.testing.assert_allclose(
        table["achieved_minus_predicted"], table["achieved_r_stepV"] - table["predicted_r_stepV"]
    )
    # the straight push along the end direction runs at P_max along the simulator's end state
    np.testing.assert_array_equal(table["end_straight_theta_deg"], table["sim_theta_deg"])
    np.testing.assert_array_equal(table["end_straight_alpha_deg"], table["sim_alpha_deg"])
    assert (table["end_straight_length_mm"] == rbfn_task.p_max_mm).all()
    desired = rbfn_task.desired.numpy()
    first = table.iloc[0]
    again = straight_push_outcome(
        scene, first.end_straight_theta_deg, first.end_straight_alpha_deg, 10.0, desired
    )
    assert again["r_stepV"] == first.end_straight_r_stepV
    same_end = straight_push_outcome(
        scene, first.path_theta_deg, first.path_alpha_deg, first.path_length_mm, desired
    )
    assert same_end["r_stepV"] == first.same_end_r_stepV
    assert (table["continuous_r_stepV"] == 1.5).all()
    np.testing.assert_allclose(
        table["achieved_minus_continuous"], table["achieved_r_stepV"] - 1.5, atol=1e-12
    )
    np.testing.assert_allclose(
        table["achieved_minus_end_straight"],
        table["achieved_r_stepV"] - table["end_straight_r_stepV"],
    )
    plain = transfer_table(scene, rbfn_task, result, synthetic_frame(), learners=[0])
    assert not any(c.startswith("continuous") or c.endswith("continuous") for c in plain)


def test_the_simulator_is_path_independent(rbfn_task):
    """Different action sequences with one summed displacement: the same x_H and r_stepV(x_H)."""
    generator = torch.Generator().manual_seed(1)
    angles = (
        torch.rand(rbfn_task.horizon, 2, generator=generator, dtype=torch.float64) * 2 - 1
    ) * torch.deg2rad(torch.tensor(45.0))  # inside the box: the clip stays inactive
    reversed_order = angles.flip(0)
    rotated = rotated_pairs(angles, np.radians(20.0))
    assert torch.deg2rad(torch.tensor(60.0)) > rotated.abs().max()
    sequences = torch.stack([angles, reversed_order, rotated])
    _, states, _ = sequence_returns(rbfn_task, sequences, torch.tensor([1.0, 0.0]), 0.8, 10.0)
    finals = states[:, -1]
    outcome = rbfn_task.step_rewards(finals)[:, 0]
    # the paths differ on the way (by degrees), not at the end (round-off)
    assert (states[1:, 1:-1] - states[0, 1:-1]).abs().amax(dim=(1, 2)).min() > 1.0
    torch.testing.assert_close(finals[1:], finals[0].expand(2, 3), atol=1e-9, rtol=0)
    torch.testing.assert_close(outcome[1:], outcome[0].expand(2), atol=1e-9, rtol=0)


def rotated_pairs(angles: torch.Tensor, angle_rad: float) -> torch.Tensor:
    """Each consecutive pair of directions rotated by ``angle_rad`` about its own sum, so each
    pair's (and the path's) summed displacement is unchanged: ``(H, 2)`` rad."""
    from scipy.spatial.transform import Rotation

    units = np.array([direction(*np.degrees(a)) for a in angles.numpy()])
    for i in range(0, len(units) - 1, 2):
        axis = units[i] + units[i + 1]
        turn = Rotation.from_rotvec(angle_rad * axis / np.linalg.norm(axis))
        units[i : i + 2] = turn.apply(units[i : i + 2])
    params = np.array([push_params(u)[:2] for u in units])
    return torch.as_tensor(np.radians(params))
