"""A variant's grid summaries on a frame with known answers."""

from __future__ import annotations

import pandas as pd
import pytest

from pushpath.robustness.summaries import rotation_row, straight_ahead_row, validity_row


def grid_frame() -> pd.DataFrame:
    """Four pushes at 10 mm and one at 5 mm; one invalid."""
    rows = [
        # theta, alpha, length, yaw, valid, reason
        (0.0, 0.0, 10.0, -2.0, True, ""),
        (45.0, 0.0, 10.0, -6.0, True, ""),
        (-45.0, 0.0, 10.0, 3.0, True, ""),
        (45.0, 15.0, 10.0, -9.0, False, "displacement;rotation"),
        (0.0, 0.0, 5.0, -1.0, True, ""),
    ]
    frame = pd.DataFrame(
        rows, columns=["theta_deg", "alpha_deg", "length_mm", "yaw_deg", "valid", "reason"]
    )
    frame["roll_deg"] = 0.0
    frame["pitch_deg"] = 0.0
    for k, column in enumerate(
        [
            "force_pusher_n",
            "force_s1_n",
            "force_s2_n",
            "mount_force_s1_x_n",
            "mount_force_s2_x_n",
            "mount_force_s1_y_n",
            "mount_force_s2_y_n",
            "displacement_x_mm",
        ]
    ):
        frame[column] = [float(k + 1), 0.0, 0.0, 0.0, 9.0]
    return frame


def test_validity_counts_every_reason_of_invalid_pushes():
    assert validity_row(grid_frame()) == {
        "pushes": 5,
        "valid": 4,
        "invalid_displacement": 1,
        "invalid_rotation": 1,
    }


def test_rotation_range_and_best_straight_push_use_valid_pushes_only():
    row = rotation_row(grid_frame(), [0.0, 0.0, -1.0])
    assert row["yaw_min_deg"] == -6.0 and row["yaw_max_deg"] == 3.0
    assert row["rotation_max_deg"] == 6.0
    assert row["straight_r_stepV_deg"] == 2.0  # the 10 mm push at theta = alpha = 0
    # the invalid -9 deg push is not the best; only the longest length counts
    assert row["best_straight_r_stepV_deg"] == 6.0
    assert (row["best_straight_theta_deg"], row["best_straight_alpha_deg"]) == (45.0, 0.0)
    assert rotation_row(grid_frame(), [0.0, 0.0, 1.0])["best_straight_r_stepV_deg"] == 3.0


def test_straight_ahead_row_is_the_longest_zero_direction_push():
    row = straight_ahead_row(grid_frame())
    assert row["straight_yaw_deg"] == -2.0
    assert row["straight_force_pusher_n"] == 1.0
    assert row["straight_displacement_x_mm"] == 8.0
    assert row["straight_valid"] is True


def test_straight_ahead_row_is_empty_without_that_push():
    frame = grid_frame()
    assert straight_ahead_row(frame[frame.theta_deg != 0.0]) == {}


@pytest.mark.parametrize("desired", [[0.0, 0.0, -2.0], [0.0, 0.0, -0.5]])
def test_best_straight_push_does_not_depend_on_the_desired_norm(desired):
    assert rotation_row(grid_frame(), desired)["best_straight_r_stepV_deg"] == 6.0
