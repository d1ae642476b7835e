"""The refinement's tables from its rounds: per round, per arm, per path, and the headline."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from .loop import RoundResult
from .measure import outcome_summary

KEYS = ["design", "round", "pushes_fitted"]


def _outcomes(paths: pd.DataFrame) -> np.ndarray:
    """Physics r_stepV (deg) of each path, NaN where the path lost the grasp."""
    return np.where(paths["valid"].astype(bool), paths["physics_r_stepV"], np.nan)


def rounds_table(results: Sequence[RoundResult]) -> pd.DataFrame:
    """One row per design and round: the push count and the simulator's errors (at its own
    optimum, at the physics optimum, off the grid; deg) and its median predicted r_stepV at
    the learned paths' ends (deg)."""
    rows = []
    for result in results:
        rows.append(
            {
                "design": result.design,
                "round": result.round,
                "pushes_fitted": result.pushes_fitted,
                **result.simulator,
                "predicted_median_deg": float(np.median(result.paths["predicted_r_stepV"])),
                "seconds": round(result.seconds, 1),
            }
        )
    return pd.DataFrame(rows)


def arms_table(results: Sequence[RoundResult], best_deg: float, metrics, seed: int):
    """One row per design, round and arm: its learned paths' physics outcome (median,
    bootstrap CI, gap to the best straight push ``best_deg``; deg)."""
    rows = []
    for result in results:
        for arm, paths in result.paths.groupby("arm", sort=False):
            outcome = outcome_summary(
                _outcomes(paths), best_deg, metrics.confidence, metrics.bootstrap_resamples, seed
            )
            rows.append(
                {
                    "design": result.design,
                    "round": result.round,
                    "pushes_fitted": result.pushes_fitted,
                    "arm": arm,
                    **outcome,
                }
            )
    return pd.DataFrame(rows)


def stacked(results: Sequence[RoundResult], name: str) -> pd.DataFrame:
    """Every round's frame ``name`` (paths, learned, landscape) with its design and round."""
    frames = [
        getattr(r, name).assign(design=r.design, round=r.round, pushes_fitted=r.pushes_fitted)
        for r in results
    ]
    frame = pd.concat(frames, ignore_index=True)
    return frame[[*KEYS, *[c for c in frame.columns if c not in KEYS]]]


def target_reached(arms: pd.DataFrame, gap_deg: float) -> list[dict]:
    """Per design and arm, the first round whose median physics outcome is within
    ``gap_deg`` of the best straight push, and its push count (None if none)."""
    reached = []
    for (design, arm), table in arms.groupby(["design", "arm"], sort=False):
        hits = table[table["gap_to_best_deg"] >= -gap_deg].sort_values("round")
        first = hits.iloc[0] if len(hits) else None
        reached.append(
            {
                "design": design,
                "arm": arm,
                "round": None if first is None else int(first["round"]),
                "pushes_fitted": None if first is None else int(first["pushes_fitted"]),
            }
        )
    return reached


def headline(rounds: pd.DataFrame, arms: pd.DataFrame, best: dict, gap_deg: float, stop: str):
    """The numbers ``metrics/refinement.json`` records."""
    simulator = [
        "design",
        "round",
        "pushes_fitted",
        "error_at_own_optimum_deg",
        "error_at_physics_optimum_deg",
        "offgrid_rmse_r_stepV_deg",
        "offgrid_rmse_yaw_deg",
    ]
    outcome = [
        "design",
        "round",
        "arm",
        "pushes_fitted",
        "outcome_median_deg",
        "outcome_ci_low_deg",
        "outcome_ci_high_deg",
        "gap_to_best_deg",
    ]
    return {
        "best_straight": best,
        "target_gap_deg": gap_deg,
        "loop_stop_reason": stop,
        "target_reached": target_reached(arms, gap_deg),
        "simulator": rounds[simulator].to_dict(orient="records"),
        "outcome": arms[outcome].to_dict(orient="records"),
    }
