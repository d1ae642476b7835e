"""Path dependence (issue 21, item 4): random paths, the table against physics, its summary
and its map."""

from __future__ import annotations

import dataclasses

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
import torch

from pushpath.pathstudy.dependence import (
    dependence_map,
    dependence_summary,
    end_points,
    grid_bins,
    grid_box,
    path_dependence_table,
    plot_beside_simulators,
    plot_dependence_map,
    random_paths,
)
from pushpath.scene import PushScene
from pushpath.transfer.paths import cumulative_push

STRAIGHT_PATH_TOLERANCE_DEG = 0.05
"""|r_stepV| of 12 equal segments against one push of the same length: measured at most
0.015 deg over the 81 grid directions at P_max = 10 mm (the path's segments each round their
pusher steps up, 9 per 0.83 mm, so it moves at 46 instead of 50 mm/s)."""


class ThetaOverTen:
    """A fake simulator: V_r = (0, 0, -theta / 10) deg, so r_stepV = theta / 10 for
    V_r' = (0, 0, -1); it records the states it was asked."""

    def __init__(self) -> None:
        self.states = None

    def visual(self, states: torch.Tensor) -> torch.Tensor:
        self.states = states.clone()
        zeros = torch.zeros(len(states), dtype=torch.float64)
        return torch.stack([zeros, zeros, -states[:, 0] / 10], dim=1)


@pytest.fixture(scope="module")
def scene(cfg):
    with PushScene(cfg.scene, cfg.sensors) as built:
        yield built


def paths_of(cfg, n, seed, smooth=True, spread_deg=15.0):
    return random_paths(
        cfg.grid, cfg.scene.physics, cfg.agent.horizon, 10.0, n, seed, spread_deg, smooth=smooth
    )


@pytest.mark.parametrize("smooth", [True, False])
def test_random_paths_are_seeded_and_end_inside_the_grid_box(cfg, smooth):
    paths = paths_of(cfg, 300, seed=3, smooth=smooth)
    assert paths.shape == (300, cfg.agent.horizon, 2)
    np.testing.assert_array_equal(paths, paths_of(cfg, 300, seed=3, smooth=smooth))
    assert not np.array_equal(paths, paths_of(cfg, 300, seed=4, smooth=smooth))
    box = grid_box(cfg.grid)
    ends = np.array([cumulative_push(p, 10.0 / cfg.agent.horizon) for p in paths])
    assert np.all(ends >= box[:, 0] - 1e-9) and np.all(ends <= box[:, 1] + 1e-9)
    physics = cfg.scene.physics
    assert paths[..., 0].min() >= physics.theta_range_deg[0]
    assert paths[..., 1].max() <= physics.alpha_range_deg[1]
    # every segment within spread_deg of the end direction: an angle's range is at most twice it
    assert np.all(np.ptp(paths, axis=1) <= 2 * 15.0 + 1e-9)
    # the end points reach the box's edges in theta and alpha
    assert ends[:, 0].min() < -50 and ends[:, 0].max() > 50
    assert ends[:, 1].min() < -50 and ends[:, 1].max() > 50


def test_smooth_paths_turn_by_the_whole_spread(cfg):
    paths = paths_of(cfg, 50, seed=0, spread_deg=10.0)
    central = (np.abs(end_points(paths, 10.0 / 12)[:, :2]) < 40).all(axis=1)  # no clipping
    ranges = np.ptp(paths[central], axis=1)
    assert central.sum() > 10
    assert np.all(ranges > 10.0) and np.all(ranges <= 20.0 + 1e-9)


def test_end_points_are_the_cumulative_push(cfg):
    paths = paths_of(cfg, 5, seed=1, spread_deg=40.0)
    expected = np.array([cumulative_push(p, 0.5) for p in paths])
    np.testing.assert_allclose(end_points(paths, 0.5), expected, atol=1e-12)


def test_a_straight_path_matches_the_straight_push_to_its_end(scene, cfg):
    directions = [(0.0, 0.0), (45.0, -15.0), (-60.0, 60.0), (30.0, 15.0)]
    paths = np.array([[d] * cfg.agent.horizon for d in directions])
    simulator = ThetaOverTen()
    table = path_dependence_table(
        scene, paths, 10.0 / cfg.agent.horizon, [0, 0, -2.0], {"fake": simulator}, grid=cfg.grid
    )
    np.testing.assert_allclose(table[["end_theta_deg", "end_alpha_deg"]], directions, atol=1e-9)
    np.testing.assert_allclose(table["end_length_mm"], 10.0, atol=1e-9)
    np.testing.assert_allclose(table["path_spread_deg"], 0.0, atol=1e-5)
    assert table["valid"].all()
    assert table["path_minus_straight"].abs().max() < STRAIGHT_PATH_TOLERANCE_DEG
    assert table["path_r_stepV"].abs().max() > 1.0  # the pushes turn the object
    np.testing.assert_allclose(table["fake_r_stepV"], table["end_theta_deg"] / 10, atol=1e-12)
    np.testing.assert_allclose(
        table["fake_minus_path"], table["fake_r_stepV"] - table["path_r_stepV"], atol=1e-12
    )
    np.testing.assert_allclose(
        table["fake_minus_straight"], table["fake_r_stepV"] - table["straight_r_stepV"], atol=1e-12
    )


def test_an_end_point_outside_the_box_is_kept_labelled_and_scored_clipped(scene, cfg):
    narrow = dataclasses.replace(cfg.grid, theta_max_deg=30.0)
    paths = np.array([[(45.0, 0.0)] * 12, [(15.0, 0.0)] * 12])
    simulator = ThetaOverTen()
    table = path_dependence_table(scene, paths, 0.5, [0, 0, -1], {"fake": simulator}, grid=narrow)
    assert table["in_box"].tolist() == [False, True]
    assert table["valid"].tolist() == [False, True]
    assert table["straight_valid"].all()  # the straight push ran: it is the box that fails
    np.testing.assert_allclose(simulator.states[:, 0].numpy(), [30.0, 15.0], atol=1e-9)
    np.testing.assert_allclose(table["end_length_mm"], 6.0, atol=1e-9)


def synthetic_table() -> pd.DataFrame:
    """Four valid paths with known differences and one invalid row that must not count."""
    return pd.DataFrame(
        {
            "end_theta_deg": [-60.0, -52.0, 0.0, 67.5, 0.0],
            "end_alpha_deg": [0.0, 7.0, 0.0, -67.5, 0.0],
            "path_r_stepV": [1.0, 2.0, 3.0, 4.0, 100.0],
            "straight_r_stepV": [1.0, 1.0, 1.0, 1.0, -100.0],
            "path_minus_straight": [0.0, 1.0, 2.0, 3.0, 200.0],
            "sim_r_stepV": [2.0, 2.0, 2.0, 2.0, 0.0],
            "sim_minus_path": [1.0, 0.0, -1.0, -2.0, -100.0],
            "sim_minus_straight": [1.0, 1.0, 1.0, 1.0, 100.0],
            "valid": [True, True, True, True, False],
        }
    )


def test_the_summary_splits_the_simulators_error_exactly():
    (row,) = dependence_summary(synthetic_table()).to_dict("records")
    assert row["simulator"] == "sim"
    assert (row["n_paths"], row["n_valid"]) == (5, 4)
    assert row["path_minus_straight_mean_deg"] == pytest.approx(1.5)
    assert row["path_minus_straight_rmse_deg"] == pytest.approx(np.sqrt(3.5))
    assert row["path_minus_straight_max_abs_deg"] == pytest.approx(3.0)
    assert row["rmse_vs_path_deg"] == pytest.approx(np.sqrt(1.5))
    assert row["rmse_vs_straight_deg"] == pytest.approx(1.0)
    # 1.5 = 1 (fit) + 3.5 (path dependence) - 3 (cross: the error leans towards the paths)
    assert row["mse_vs_path_deg2"] == pytest.approx(1.5)
    assert row["mse_fit_deg2"] == pytest.approx(1.0)
    assert row["mse_dependence_deg2"] == pytest.approx(3.5)
    assert row["mse_cross_deg2"] == pytest.approx(-3.0)
    shares = (row["share_fit"], row["share_dependence"], row["share_cross"])
    assert shares == pytest.approx((1 / 1.5, 3.5 / 1.5, -3 / 1.5))


def test_a_summary_without_simulators_has_one_row():
    table = synthetic_table().drop(columns=["sim_r_stepV", "sim_minus_path", "sim_minus_straight"])
    summary = dependence_summary(table)
    assert len(summary) == 1 and summary["simulator"].isna().all()
    assert summary["path_minus_straight_max_abs_deg"].item() == pytest.approx(3.0)


def test_the_map_bins_valid_end_points_like_the_grid(cfg):
    theta_edges, alpha_edges = grid_bins(cfg.grid)
    np.testing.assert_allclose(theta_edges, np.arange(-67.5, 67.6, 15.0))
    binned = dependence_map(synthetic_table(), (theta_edges, alpha_edges))
    assert len(binned) == 81 and binned["count"].sum() == 4  # the invalid row in no bin
    cells = binned.set_index(["theta_centre_deg", "alpha_centre_deg"])
    assert cells.loc[(-60.0, 0.0), "count"] == 1  # -60 deg: the bin [-67.5, -52.5) of its node
    assert cells.loc[(-45.0, 0.0), "count"] == 1  # (-52, 7) deg: the next bin in theta
    assert cells.loc[(-45.0, 0.0), "rmse_deg"] == pytest.approx(1.0)
    assert cells.loc[(0.0, 0.0), "rmse_deg"] == pytest.approx(2.0)
    assert cells.loc[(60.0, -60.0), "count"] == 1  # the last edge (67.5) belongs to the last bin
    assert cells.loc[(60.0, -60.0), "max_abs_deg"] == pytest.approx(3.0)
    assert cells.loc[(60.0, -60.0), "sim_rmse_vs_path_deg"] == pytest.approx(2.0)
    assert np.isnan(cells.loc[(15.0, 15.0), "rmse_deg"])


def test_the_map_is_drawn_with_titled_axes(cfg):
    binned = dependence_map(synthetic_table(), grid_bins(cfg.grid))
    figure = plot_dependence_map(binned)
    ax = figure.axes[0]
    assert "(deg)" in ax.get_xlabel() and "(deg)" in ax.get_ylabel() and ax.get_title()
    assert ax.get_yticklabels()[0].get_text() == "60"  # alpha up
    plt.close(figure)


def test_the_simulators_panels_share_one_scale_and_name_each_simulator(cfg):
    binned = dependence_map(synthetic_table(), grid_bins(cfg.grid))
    figure = plot_beside_simulators(binned, ["sim"])
    panels = [ax for ax in figure.axes if ax.get_title()]  # not the colour bars
    assert len(panels) == 2
    assert panels[0].get_title().startswith("How much the push path")
    assert "sim simulator" in panels[1].get_title()
    limits = [ax.collections[0].get_clim() for ax in panels]
    assert limits == [(0.0, 3.0)] * 2  # the largest value of either panel (3 deg, 2 deg)
    plt.close(figure)
