"""The refinement data set: rows appended keep the grid's schema, carry their round, and
invalid pushes stay in."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from pushpath.refinement import dataset


def grid_frame(n: int = 3) -> pd.DataFrame:
    """A tiny stand-in of the density grid's columns (the push, a reading, valid, reason)."""
    return pd.DataFrame(
        {
            "push_index": np.arange(n),
            "theta_deg": np.linspace(-60, 60, n),
            "alpha_deg": np.zeros(n),
            "length_mm": np.full(n, 10.0),
            "yaw_deg": np.arange(n, dtype=float),
            "valid": True,
            "reason": "",
        }
    )


def new_rows() -> pd.DataFrame:
    """Two new pushes, in another column order, the second invalid."""
    return pd.DataFrame(
        {
            "reason": ["", "grasp_lost"],
            "valid": [True, False],
            "yaw_deg": [-7.0, 30.0],
            "length_mm": [10.0, 10.0],
            "alpha_deg": [-5.0, -2.5],
            "theta_deg": [42.5, 45.0],
            "push_index": [3, 4],
        }
    )


def test_appended_rows_keep_the_schema_and_are_labelled_with_their_round():
    frame = dataset.grid_rounds(grid_frame())
    grown = dataset.append_rows(frame, new_rows(), 2, ["optimum", "neighbourhood"])
    assert list(grown.columns) == list(frame.columns)
    assert grown[dataset.ROUND].tolist() == [0, 0, 0, 2, 2]
    assert grown[dataset.SOURCE].tolist() == ["grid"] * 3 + ["optimum", "neighbourhood"]
    assert grown["theta_deg"].tolist()[3:] == [42.5, 45.0]


def test_an_invalid_push_is_kept_with_its_reason():
    grown = dataset.append_rows(dataset.grid_rounds(grid_frame()), new_rows(), 1, "blind")
    invalid = grown[~grown["valid"].astype(bool)]
    assert len(grown) == 5
    assert invalid["reason"].tolist() == ["grasp_lost"]


def test_rows_without_a_column_of_the_data_set_are_refused():
    with pytest.raises(ValueError, match="yaw_deg"):
        dataset.append_rows(
            dataset.grid_rounds(grid_frame()), new_rows().drop(columns="yaw_deg"), 1, "blind"
        )


def test_no_new_rows_leave_the_data_set_as_it_was():
    frame = dataset.grid_rounds(grid_frame())
    assert dataset.append_rows(frame, pd.DataFrame(), 1, []).equals(frame)


def test_a_push_already_made_is_not_made_again():
    frame = grid_frame()
    candidates = [(60.0, 0.0, 10.0), (1.0, 2.0, 3.0), (1.0 + 1e-9, 2.0, 3.0), (1.0, 2.0, 4.0)]
    assert dataset.new_pushes(frame, candidates) == [1, 3]


def test_pushes_are_clipped_to_the_grids_box():
    class Grid:
        theta_min_deg, theta_max_deg = -60.0, 60.0
        alpha_min_deg, alpha_max_deg = -60.0, 60.0
        lengths_mm = [2.0, 10.0]

    assert dataset.clip_push((70.0, -61.0, 10.2), Grid) == (60.0, -60.0, 10.0)
    assert dataset.clip_push((42.0, -5.0, 9.7), Grid) == (42.0, -5.0, 9.7)


def test_the_next_push_index_follows_the_largest():
    assert dataset.next_push_index(grid_frame(4)) == 4
    assert dataset.content_sha256(grid_frame()) == dataset.content_sha256(grid_frame())
    assert dataset.content_sha256(grid_frame()) != dataset.content_sha256(grid_frame(4))
