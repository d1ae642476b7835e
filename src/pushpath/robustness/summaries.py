"""What one variant's density grid says: travel, validity, rotation range, the straight push.

Every function reads a density-push data set (:mod:`pushpath.density.dataset` columns;
deg, mm, N, PDC) and returns one flat dict, so the variants stack into one table.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from ..density.summary import reason_counts
from ..metrics.transfer import VISUAL, best_straight_push
from ..scene.travel import travel_summary

FORCES = ("force_pusher_n", "force_s1_n", "force_s2_n")
"""Normal contact forces at the pusher and the two supports (N)."""
MOUNTS = ("mount_force_s1_x_n", "mount_force_s2_x_n", "mount_force_s1_y_n", "mount_force_s2_y_n")
"""The supports' mount forces in the palm frame (N): x along the straight push (the
tangential load on the fingers that pinch the object across y), y their normal."""


def travel_row(frame: pd.DataFrame) -> dict:
    """Actual vs commanded travel (:func:`pushpath.scene.travel.travel_summary`, valid pushes),
    its keys prefixed ``travel_``."""
    return {f"travel_{key}": value for key, value in travel_summary(frame).items()}


def validity_row(frame: pd.DataFrame) -> dict:
    """Pushes, valid pushes and the invalid pushes per reason (``invalid_<reason>``)."""
    row = {"pushes": int(len(frame)), "valid": int(frame.valid.astype(bool).sum())}
    for reason in reason_counts(frame).itertuples():
        row[f"invalid_{reason.reason}"] = int(reason.pushes)
    return row


def rotation_row(frame: pd.DataFrame, desired_rotation: Sequence[float]) -> dict:
    """The straight-ahead push's r_stepV at the longest ``P_l``; over the valid pushes, yaw's
    range and the largest |V_r| (deg); the grid's best straight push for ``V_r'``
    (:func:`~pushpath.metrics.transfer.best_straight_push`)."""
    valid = frame[frame.valid.astype(bool)]
    best = best_straight_push(frame, desired_rotation)
    unit = np.asarray(desired_rotation, float) / np.linalg.norm(desired_rotation)
    longest = frame[frame.length_mm == frame.length_mm.max()]
    ahead = longest[(longest.theta_deg == 0.0) & (longest.alpha_deg == 0.0)]
    straight = float((ahead[list(VISUAL)].to_numpy() @ unit).mean()) if len(ahead) else np.nan
    return {
        "straight_r_stepV_deg": straight,
        "yaw_min_deg": float(valid.yaw_deg.min()),
        "yaw_max_deg": float(valid.yaw_deg.max()),
        "rotation_max_deg": float(np.linalg.norm(valid[list(VISUAL)].to_numpy(), axis=1).max()),
        "best_straight_r_stepV_deg": best["r_stepV"],
        "best_straight_theta_deg": best["theta_deg"],
        "best_straight_alpha_deg": best["alpha_deg"],
    }


def straight_ahead_row(frame: pd.DataFrame) -> dict:
    """The straight-ahead push (theta = alpha = 0) at the longest ``P_l``: yaw (deg), the
    normal forces at pusher and supports and the supports' mount forces (N), the
    object's displacement along the push (mm), mean over repeats."""
    longest = frame[frame.length_mm == frame.length_mm.max()]
    ahead = longest[(longest.theta_deg == 0.0) & (longest.alpha_deg == 0.0)]
    if ahead.empty:
        return {}
    columns = ["yaw_deg", *FORCES, *MOUNTS, "displacement_x_mm"]
    return {f"straight_{c}": float(ahead[c].mean()) for c in columns} | {
        "straight_valid": bool(ahead.valid.astype(bool).all())
    }


def grid_row(frame: pd.DataFrame, desired_rotation: Sequence[float]) -> dict:
    """Every summary of one grid, as one row."""
    return (
        validity_row(frame)
        | travel_row(frame)
        | rotation_row(frame, desired_rotation)
        | straight_ahead_row(frame)
    )
