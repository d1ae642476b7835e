"""The numbers read from the transfer tables: the grid's best straight push, the summary and
metrics of a known table, and the figure redrawn from the tables' files."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest

from pushpath.config import load_config
from pushpath.metrics.transfer import (
    FROM_GRID,
    SWEEP,
    best_push,
    best_straight_push,
    transfer_metrics,
    transfer_summary,
)
from pushpath.surrogate.synthetic import synthetic_frame
from pushpath.transfer import search_straight_push

from ..transfer.known_search import BOX, known_response


def test_best_straight_push_of_the_synthetic_grid():
    # known response: yaw = 1.2 L sin(theta) cos(alpha): best at theta 60, alpha 0, L 10
    best = best_straight_push(synthetic_frame(), [0.0, 0.0, 1.0])
    assert (best["theta_deg"], best["alpha_deg"], best["length_mm"]) == (60.0, 0.0, 10.0)
    assert best["r_stepV"] == pytest.approx(12.0 * np.sin(np.radians(60.0)))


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
