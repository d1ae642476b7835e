"""The refinement's measurements on synthetic numbers: exact answers."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
import torch

from pushpath.refinement import measure

DESIRED = np.array([0.0, 0.0, -1.0])


class LinearSimulator:
    """V_r = (0, 0, -(theta / 10 + P_l / 10)) deg: r_stepV = theta / 10 + P_l / 10."""

    def visual(self, states: torch.Tensor) -> torch.Tensor:
        assert states.dtype == torch.float64 and states.shape[1] == 3
        yaw = -(states[:, 0] / 10 + states[:, 2] / 10)
        return torch.stack([torch.zeros_like(yaw), torch.zeros_like(yaw), yaw], dim=1)


def test_the_desired_rotation_is_normalised():
    assert np.allclose(measure.unit_desired([0.0, 0.0, -2.0]), DESIRED)


def test_the_offgrid_rmse_is_the_root_mean_square_over_valid_pushes():
    offgrid = pd.DataFrame(
        {
            "theta_deg": [10.0, 20.0, 30.0],
            "alpha_deg": [0.0, 0.0, 0.0],
            "length_mm": [10.0, 10.0, 10.0],
            "roll_deg": [0.0, 0.0, 0.0],
            "pitch_deg": [0.0, 0.0, 0.0],
            # predicted yaw: -2, -3, -4; measured: off by +1, -1, and an invalid push
            "yaw_deg": [-1.0, -4.0, 50.0],
            "valid": [True, True, False],
        }
    )
    errors = measure.offgrid_errors(LinearSimulator(), offgrid, DESIRED)
    assert errors["offgrid_pushes"] == 2
    assert errors["offgrid_rmse_r_stepV_deg"] == pytest.approx(1.0)
    assert errors["offgrid_rmse_yaw_deg"] == pytest.approx(1.0)


def test_physics_r_stepV_reads_the_visual_columns():
    frame = pd.DataFrame({"roll_deg": [1.0], "pitch_deg": [2.0], "yaw_deg": [-7.0]})
    assert measure.physics_r_stepV(frame, DESIRED).tolist() == [7.0]


def test_the_outcome_summary_leaves_invalid_paths_out_and_counts_them():
    summary = measure.outcome_summary(np.array([7.0, 6.0, np.nan, 8.0]), 7.5, 0.95, 200, 0)
    assert summary["outcome_median_deg"] == 7.0
    assert summary["gap_to_best_deg"] == -0.5
    assert (summary["paths"], summary["valid_paths"]) == (4, 3)
    assert summary["outcome_ci_low_deg"] <= 7.0 <= summary["outcome_ci_high_deg"]


def test_every_path_invalid_gives_no_median():
    summary = measure.outcome_summary(np.array([np.nan, np.nan]), 7.0, 0.95, 200, 0)
    assert math.isnan(summary["outcome_median_deg"]) and summary["valid_paths"] == 0


@pytest.mark.parametrize(
    ("medians", "reason"),
    [
        ([6.2], ""),  # round 0: always goes on
        ([6.2, 6.9], ""),  # improved by 0.7
        ([6.2, 6.9, 6.93], "no improvement"),  # by 0.03 < 0.05
        ([6.2, 6.9, 6.8], "no improvement"),  # worse
        ([6.2, 5.0, 6.3], ""),  # beats the best earlier (6.2) by 0.1
        ([6.2, float("nan")], "no improvement"),  # every path invalid
        ([float("nan"), 6.0], ""),  # nothing earlier to beat
        ([6.0, 6.5, 7.0, 7.5], "budget"),  # still improving at the round budget
    ],
)
def test_the_stopping_rule_for_one_arm(medians, reason):
    assert measure.stop_reason([[m] for m in medians], 0.05, max_rounds=3) == reason


def test_the_loop_goes_on_while_any_arm_improves():
    # arm 1 stalls (+0.02), arm 2 gains 0.06 over its own best: go on
    assert measure.stop_reason([[7.0, 6.2], [7.02, 6.26]], 0.05, max_rounds=4) == ""
    # neither gains 0.05 over its own best (arm 2's best was round 0's 6.3)
    assert measure.stop_reason([[7.0, 6.3], [7.02, 6.2], [7.03, 6.34]], 0.05, 4) == (
        "no improvement"
    )


def test_the_landscape_covers_its_grid_at_the_given_length():
    surface = measure.landscape(LinearSimulator(), DESIRED, [25.0, 60.0], [-25.0, 15.0], 1.0, 10.0)
    assert len(surface) == 36 * 41
    assert surface["theta_deg"].min() == 25.0 and surface["theta_deg"].max() == 60.0
    assert surface["alpha_deg"].min() == -25.0 and surface["alpha_deg"].max() == 15.0
    row = surface[(surface["theta_deg"] == 40.0) & (surface["alpha_deg"] == 0.0)]
    assert row["r_stepV"].item() == pytest.approx(5.0)


def test_the_neighbourhood_is_the_three_by_three_pushes_around_the_centre():
    pushes = measure.neighbourhood(40.0, -4.0, 2.5, 10.0)
    assert len(pushes) == 9 and (40.0, -4.0, 10.0) in pushes
    assert sorted({p[0] for p in pushes}) == [37.5, 40.0, 42.5]
    assert sorted({p[1] for p in pushes}) == [-6.5, -4.0, -1.5]
