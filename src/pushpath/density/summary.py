"""Summaries of the density push data set for notebook 02 (tables and heat-map grids)."""

from __future__ import annotations

import numpy as np
import pandas as pd


def reason_counts(frame: pd.DataFrame) -> pd.DataFrame:
    """Invalid pushes per reason code (a push may have several): columns ``reason, pushes``."""
    codes = frame.loc[~frame["valid"].astype(bool), "reason"].astype(str).str.split(";")
    counts = codes.explode().value_counts()
    return counts.rename_axis("reason").reset_index(name="pushes")


def validity_table(frame: pd.DataFrame, study_valid: int) -> pd.DataFrame:
    """One row: pushes, valid, invalid, and the study's valid count for comparison."""
    valid = int(frame["valid"].sum())
    return pd.DataFrame(
        [
            {
                "pushes": len(frame),
                "valid": valid,
                "invalid": len(frame) - valid,
                "study_valid_of_405": study_valid,
            }
        ]
    )


def tracking_errors(frame: pd.DataFrame) -> pd.DataFrame:
    """AprilTag minus ground truth per push and axis, deg (detected pushes only)."""
    detected = frame[frame["visual_detected"].astype(bool)]
    errors = pd.DataFrame(
        {
            axis: detected[f"{axis}_deg"] - detected[f"true_rotvec_{c}_deg"]
            for axis, c in (("roll", "x"), ("pitch", "y"), ("yaw", "z"))
        }
    )
    errors["angle_error_deg"] = np.linalg.norm(errors.to_numpy(), axis=1)
    return errors


def sign_check(frame: pd.DataFrame) -> pd.DataFrame:
    """Mean yaw at the longest push and alpha = 0 for each theta: does yaw change sign?"""
    longest = frame["length_mm"].max()
    flat = frame[
        (frame["length_mm"] == longest) & (frame["alpha_deg"] == 0.0) & frame["valid"].astype(bool)
    ]
    return flat.groupby("theta_deg", as_index=False)["yaw_deg"].mean()
