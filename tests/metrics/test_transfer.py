"""Closing the loop: executed paths end where the simulator says; 12 segments = one push; the
simulator is path-independent; the best continuous straight push search; the transfer table."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest
import torch

from pushpath.agents import Learners, train_enac
from pushpath.config import load_config
from pushpath.metrics import sequence_returns
from pushpath.metrics.transfer import (
    FROM_GRID,
    FROM_SWEEP,
    SWEEP,
    best_push,
    best_straight_push,
    transfer_metrics,
    transfer_summary,
)
from pushpath.scene import PushScene, direction, push_params
from pushpath.surrogate.synthetic import synthetic_frame
from pushpath.transfer import (
    best_continuous_straight_push,
    cumulative_push,
    initial_simplex,
    search_straight_push,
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


def test_best_straight_push_of_the_synthetic_grid():
    # known response: yaw = 1.2 L sin(theta) cos(alpha): best at theta 60, alpha 0, L 10
    best = best_straight_push(synthetic_frame(), [0.0, 0.0, 1.0])
    assert (best["theta_deg"], best["alpha_deg"], best["length_mm"]) == (60.0, 0.0, 10.0)
    assert best["r_stepV"] == pytest.approx(12.0 * np.sin(np.radians(60.0)))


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


def test_repeated_pushes_give_identical_r_stepV(scene):
    desired = np.array([0.0, 0.0, -1.0])
    first = straight_push_outcome(scene, 42.577, -5.317, 10.0, desired)
    straight_push_outcome(scene, -20.0, 30.0, 6.0, desired)  # another push in between
    scene.push_path([(10.0, 0.0), (40.0, -10.0)], 4.0)
    again = straight_push_outcome(scene, 42.577, -5.317, 10.0, desired)
    assert again == first


def known_response(theta: float, alpha: float) -> dict:
    """A concave r_stepV peaked at (12.3, -7.8) deg, 5 deg there; invalid for alpha > 50."""
    value = 5.0 - 0.01 * ((theta - 12.3) ** 2 + 2.0 * (alpha + 7.8) ** 2)
    return {
        "theta_deg": theta,
        "alpha_deg": alpha,
        "length_mm": 10.0,
        **{"roll_deg": 0.0, "pitch_deg": 0.0, "yaw_deg": value},
        "r_stepV": value,
        "valid": alpha <= 50.0,
    }


BOX = ((-60.0, 60.0), (-60.0, 60.0))


@pytest.mark.parametrize("start", [(15.0, -15.0), (60.0, 60.0)])
def test_the_search_finds_a_known_optimum_inside_the_box(start):
    settings = load_config([]).metrics
    evaluations = search_straight_push(known_response, BOX, start, settings)
    sweep = evaluations[evaluations.stage == SWEEP]
    assert len(sweep) == 25 * 25  # -60..60 by 5 deg
    assert list(evaluations["push"]) == list(range(len(evaluations)))
    for stage in (FROM_GRID, FROM_SWEEP):
        part = evaluations[evaluations.stage == stage]
        assert 0 < len(part) <= settings.straight_max_pushes
    first = evaluations[evaluations.stage == FROM_GRID].iloc[0]
    assert (first.theta_deg, first.alpha_deg) == start  # Nelder-Mead's first push is the start
    assert evaluations.theta_deg.between(-60, 60).all()
    assert evaluations.alpha_deg.between(-60, 60).all()
    best = best_push(evaluations)
    assert best["valid"]
    assert best["theta_deg"] == pytest.approx(12.3, abs=0.1)
    assert best["alpha_deg"] == pytest.approx(-7.8, abs=0.1)
    assert best["r_stepV"] == pytest.approx(5.0, abs=settings.straight_fatol_deg)
    # the sweep's best node is (10, -10): its refinement reaches the optimum too
    from_sweep = evaluations[evaluations.stage == FROM_SWEEP]
    assert (from_sweep.iloc[0].theta_deg, from_sweep.iloc[0].alpha_deg) == (10.0, -10.0)
    assert from_sweep.r_stepV.max() == pytest.approx(5.0, abs=settings.straight_fatol_deg)


def test_the_pushes_per_start_are_capped_exactly():
    settings = dataclasses.replace(load_config([]).metrics, straight_max_pushes=7)
    evaluations = search_straight_push(known_response, BOX, (-40.0, 40.0), settings)
    counts = evaluations.groupby("stage").size()
    assert counts[FROM_GRID] == 7 and counts[FROM_SWEEP] == 7


def test_an_invalid_push_is_never_the_best():
    evaluations = pd.DataFrame(
        {
            "stage": SWEEP,
            "push": [0, 1, 2],
            "theta_deg": [0.0, 5.0, 10.0],
            "alpha_deg": 0.0,
            "length_mm": 10.0,
            **{v: 0.0 for v in ("roll_deg", "pitch_deg", "yaw_deg")},
            "r_stepV": [1.0, 9.0, 2.0],
            "valid": [True, False, True],
        }
    )
    assert best_push(evaluations)["theta_deg"] == 10.0


def test_the_initial_simplex_steps_inwards_at_the_bounds():
    simplex = initial_simplex((60.0, -60.0), BOX, 7.5)
    np.testing.assert_array_equal(simplex, [[60.0, -60.0], [52.5, -60.0], [60.0, -52.5]])


@pytest.mark.slow
def test_the_search_in_physics_is_deterministic_and_starts_at_the_grid_node(scene):
    settings = load_config(["profile=smoke"]).metrics  # sweep at 30 deg, 20 pushes per start
    frame = synthetic_frame()
    runs = [
        best_continuous_straight_push(scene, [0.0, 0.0, 1.0], 10.0, BOX, frame, settings)
        for _ in range(2)
    ]
    pd.testing.assert_frame_equal(runs[0].evaluations, runs[1].evaluations)
    grid = best_straight_push(frame, [0.0, 0.0, 1.0])
    first = runs[0].evaluations[runs[0].evaluations.stage == FROM_GRID].iloc[0]
    assert (first.theta_deg, first.alpha_deg) == (grid["theta_deg"], grid["alpha_deg"])
    assert runs[0].best["r_stepV"] >= first.r_stepV
    assert runs[0].seconds_per_push > 0


def small_table() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "agent": "nac",
            "condition": ["visual", "visual", "visual_haptic"],
            "straight_theta_deg": 45.0,
            "straight_alpha_deg": 0.0,
            "straight_r_stepV": 6.0,
            "achieved_r_stepV": [6.5, 6.7, 5.0],
            "end_straight_r_stepV": [7.0, 6.9, 6.0],
            "continuous_r_stepV": 7.2,
            "achieved_minus_end_straight": [-0.5, -0.2, -1.0],
            "achieved_minus_continuous": [-0.7, -0.5, -2.2],
        }
    )


def test_transfer_summary_and_metrics_of_a_known_table():
    summary = transfer_summary(small_table()).set_index("condition")
    assert summary.loc["visual", "achieved_r_stepV"] == pytest.approx(6.6)
    assert summary.loc["visual", "achieved_minus_continuous"] == pytest.approx(-0.6)
    assert summary.loc["visual_haptic", "end_straight_r_stepV"] == 6.0
    assert summary["paths"].tolist() == [2, 1]
    evaluations = pd.DataFrame(
        {
            "stage": [SWEEP, FROM_GRID],
            "push": [0, 1],
            "theta_deg": [45.0, 42.5],
            "alpha_deg": [0.0, -5.0],
            "length_mm": 10.0,
            **{v: 0.0 for v in ("roll_deg", "pitch_deg", "yaw_deg")},
            "r_stepV": [6.0, 7.2],
            "valid": True,
        }
    )
    values = transfer_metrics(small_table(), evaluations)
    assert values["continuous_straight"] == {"theta_deg": 42.5, "alpha_deg": -5.0, "r_stepV": 7.2}
    assert values["grid_straight"] == {"theta_deg": 45.0, "alpha_deg": 0.0, "r_stepV": 6.0}
    assert values["search_pushes"] == {SWEEP: 1, FROM_GRID: 1}
    assert values["achieved_minus_end_straight"] == pytest.approx(
        {"nac/visual": -0.35, "nac/visual_haptic": -1.0}
    )


def test_the_figure_redraws_from_the_tables_files(tmp_path):
    import matplotlib.pyplot as plt

    from pushpath.metrics.transfer_figure import plot_straight_pushes

    settings = dataclasses.replace(load_config(["profile=smoke"]).metrics, straight_max_pushes=5)
    evaluations = search_straight_push(known_response, BOX, (15.0, -15.0), settings)
    table = small_table().assign(
        same_end_r_stepV=[6.8, 6.8, 5.5], sim_theta_deg=[40.0, 41.0, 30.0], sim_alpha_deg=-4.0
    )
    table.to_csv(tmp_path / "transfer.csv", index=False)
    evaluations.to_csv(tmp_path / "search.csv", index=False)
    fig = plot_straight_pushes(
        pd.read_csv(tmp_path / "transfer.csv"), pd.read_csv(tmp_path / "search.csv")
    )
    paths, search = fig.axes[:2]
    assert len(paths.lines) == 3 + 2  # one line per learned path, the two best straight pushes
    np.testing.assert_array_equal(paths.lines[0].get_ydata(), [6.5, 6.8, 7.0])
    assert paths.lines[-2].get_ydata()[0] == best_push(evaluations)["r_stepV"]
    assert sum(len(c.get_offsets()) for c in search.collections) == len(evaluations) + 3 + 2
    plt.close(fig)
