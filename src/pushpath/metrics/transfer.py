"""The transfer's numbers, from tables: the density grid's best straight push, a search's
best push, and the transfer table's summary and metrics.

The physics execution and the search that make those tables are :mod:`pushpath.transfer`.
Units: deg, mm; differences ``a_minus_b`` are ``a - b`` of r_stepV in deg.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

VISUAL = ("roll_deg", "pitch_deg", "yaw_deg")
SWEEP, FROM_GRID, FROM_SWEEP = "sweep", "nelder_mead_from_grid", "nelder_mead_from_sweep"
"""The stages of the continuous search, as its evaluations table names them."""
PUSH_COLUMNS = ["theta_deg", "alpha_deg", "length_mm", *VISUAL, "r_stepV", "valid"]
"""One executed straight push (:func:`straight_push_outcome`)."""


def best_straight_push(frame: pd.DataFrame, desired_rotation: Sequence[float]) -> dict:
    """The density grid's best straight push for ``V_r'``: theta, alpha, length, V_r, r_stepV.

    ``frame``: the density-push data set (theta_deg, alpha_deg, length_mm,
    roll/pitch/yaw_deg, valid). Valid pushes at the longest length, averaged
    over repeats; the direction with the largest ``V_r . V_r'`` (unit ``V_r'``).
    """
    desired = np.asarray(desired_rotation, float)
    desired = desired / np.linalg.norm(desired)
    valid = frame[frame["valid"].astype(bool)]
    longest = valid[valid["length_mm"] == valid["length_mm"].max()]
    means = longest.groupby(["theta_deg", "alpha_deg", "length_mm"], as_index=False)[
        list(VISUAL)
    ].mean()
    means["r_stepV"] = means[list(VISUAL)].to_numpy() @ desired
    best = means.loc[means["r_stepV"].idxmax()]
    return {
        key: float(best[key]) for key in ("theta_deg", "alpha_deg", "length_mm", *VISUAL, "r_stepV")
    }


def best_push(evaluations: pd.DataFrame) -> dict:
    """The valid push of largest ``r_stepV`` among a search's evaluations: :data:`PUSH_COLUMNS`."""
    valid = evaluations[evaluations["valid"].astype(bool)]
    best = valid.loc[valid["r_stepV"].idxmax()]
    return {key: bool(best[key]) if key == "valid" else float(best[key]) for key in PUSH_COLUMNS}


SUMMARY_MEANS = [
    "achieved_r_stepV",
    "same_end_r_stepV",
    "end_straight_r_stepV",
    "continuous_r_stepV",
    "straight_r_stepV",
    "achieved_minus_same_end",
    "achieved_minus_end_straight",
    "achieved_minus_continuous",
    "end_straight_minus_continuous",
]
"""The columns :func:`transfer_summary` averages (deg)."""


def transfer_summary(table: pd.DataFrame) -> pd.DataFrame:
    """Per agent and condition: paths, and means of :data:`SUMMARY_MEANS` (deg) present in
    ``table`` (a :func:`transfer_table` or several, concatenated)."""
    columns = [c for c in SUMMARY_MEANS if c in table]
    grouped = table.groupby(["agent", "condition"], sort=False)
    return grouped[columns].mean().assign(paths=grouped.size()).reset_index()


def transfer_metrics(table: pd.DataFrame, evaluations: pd.DataFrame) -> dict:
    """The transfer's numbers (deg): the grid's and the continuous best straight push, the
    search's pushes, and per ``agent/condition`` the means of :func:`transfer_summary`."""
    summary = transfer_summary(table)
    keys = [f"{a}/{c}" for a, c in zip(summary.agent, summary.condition, strict=True)]
    best = best_push(evaluations)
    first = table.iloc[0]
    return {
        "grid_straight": {
            "theta_deg": float(first.straight_theta_deg),
            "alpha_deg": float(first.straight_alpha_deg),
            "r_stepV": float(first.straight_r_stepV),
        },
        "continuous_straight": {k: float(best[k]) for k in ("theta_deg", "alpha_deg", "r_stepV")},
        "search_pushes": {
            str(stage): int(n)
            for stage, n in evaluations.groupby("stage", sort=False).size().items()
        },
        **{
            column: dict(zip(keys, summary[column].astype(float), strict=True))
            for column in SUMMARY_MEANS
            if column in summary and column not in ("continuous_r_stepV", "straight_r_stepV")
        },
    }
