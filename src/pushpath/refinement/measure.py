"""What a round measures, as plain arithmetic on frames and a simulator.

Units: angles and rotations deg, lengths mm. ``desired`` is the unit desired rotation
``(3,)``; ``r_stepV = V_r . desired`` with ``V_r = (roll, pitch, yaw)`` deg.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
import torch

from ..metrics.stats import median_ci

VISUAL_COLUMNS = ("roll_deg", "pitch_deg", "yaw_deg")
PUSH_COLUMNS = ("theta_deg", "alpha_deg", "length_mm")


def unit_desired(desired_rotation: Sequence[float]) -> np.ndarray:
    """The desired rotation ``(3,)`` normalised to unit length."""
    desired = np.asarray(desired_rotation, float)
    return desired / np.linalg.norm(desired)


def physics_r_stepV(frame: pd.DataFrame, desired: np.ndarray) -> np.ndarray:
    """``(N,)`` r_stepV (deg) of a data-set frame's physics readings."""
    return frame[list(VISUAL_COLUMNS)].to_numpy(float) @ desired


def predicted_visual(simulator, pushes: np.ndarray) -> np.ndarray:
    """The simulator's V_r ``(B, 3)`` deg at pushes ``(B, 3)`` = [theta deg, alpha deg, P_l mm]."""
    states = torch.tensor(np.array(pushes, float).reshape(-1, 3), dtype=torch.float64)
    return simulator.visual(states).detach().numpy()


def offgrid_errors(simulator, offgrid: pd.DataFrame, desired: np.ndarray) -> dict:
    """RMSE (deg) of the simulator's r_stepV and yaw on the valid held-out physics pushes
    ``offgrid`` (data-set columns), and how many there were."""
    valid = offgrid[offgrid["valid"].astype(bool)]
    predicted = predicted_visual(simulator, valid[list(PUSH_COLUMNS)].to_numpy(float))
    measured = valid[list(VISUAL_COLUMNS)].to_numpy(float)
    r_error = predicted @ desired - measured @ desired
    yaw_error = predicted[:, 2] - measured[:, 2]
    return {
        "offgrid_rmse_r_stepV_deg": float(np.sqrt(np.mean(r_error**2))),
        "offgrid_rmse_yaw_deg": float(np.sqrt(np.mean(yaw_error**2))),
        "offgrid_pushes": len(valid),
    }


def outcome_summary(
    outcomes: np.ndarray, best_deg: float, confidence: float, n_resamples: int, seed: int
) -> dict:
    """Median and bootstrap CI of physics outcomes ``(L,)`` (deg; NaN = an invalid path, left
    out and counted) and the median's gap to the best straight push ``best_deg``."""
    outcomes = np.asarray(outcomes, float)
    valid = outcomes[np.isfinite(outcomes)]
    if valid.size == 0:
        median = low = high = float("nan")
    else:
        median, low, high = median_ci(valid, confidence, n_resamples, seed)
    return {
        "outcome_median_deg": float(median),
        "outcome_ci_low_deg": float(low),
        "outcome_ci_high_deg": float(high),
        "gap_to_best_deg": float(median - best_deg),
        "paths": int(outcomes.size),
        "valid_paths": int(valid.size),
    }


def stop_reason(
    medians: Sequence[Sequence[float]], min_improvement_deg: float, max_rounds: int
) -> str:
    """Why the loop stops after the last row of ``medians`` (rounds 0 .. k by arms: each
    arm's median physics outcome, deg), or '' to go on.

    'no improvement': in round k (k >= 1) no arm beats its own best of rounds 0 .. k-1 by
    ``min_improvement_deg`` or more (a NaN median, every path invalid, never improves; an arm
    with nothing earlier to beat does); 'budget': k reached ``max_rounds``."""
    table = np.asarray(medians, float).reshape(len(medians), -1)
    k = len(table) - 1
    if k >= 1:
        earlier = table[:k]
        best_before = np.where(np.isfinite(earlier), earlier, -np.inf).max(0)
        gains = table[k] - best_before  # NaN (no valid path) never reaches the bar
        if not (gains >= min_improvement_deg).any():
            return "no improvement"
    if k >= max_rounds:
        return "budget"
    return ""


def landscape(
    simulator,
    desired: np.ndarray,
    theta_span_deg: Sequence[float],
    alpha_span_deg: Sequence[float],
    step_deg: float,
    length_mm: float,
) -> pd.DataFrame:
    """The simulator's r_stepV (deg) over a (theta, alpha) grid at ``length_mm``: columns
    theta_deg, alpha_deg, r_stepV (ends included)."""
    thetas = np.arange(theta_span_deg[0], theta_span_deg[1] + step_deg / 2, step_deg)
    alphas = np.arange(alpha_span_deg[0], alpha_span_deg[1] + step_deg / 2, step_deg)
    tt, aa = np.meshgrid(thetas, alphas, indexing="ij")
    pushes = np.column_stack([tt.ravel(), aa.ravel(), np.full(tt.size, length_mm)])
    r = predicted_visual(simulator, pushes) @ desired
    return pd.DataFrame({"theta_deg": pushes[:, 0], "alpha_deg": pushes[:, 1], "r_stepV": r})


def neighbourhood(
    theta_deg: float, alpha_deg: float, half_width_deg: float, length_mm: float
) -> list[tuple[float, float, float]]:
    """The 3 x 3 pushes ``(theta, alpha, P_l)`` at ``length_mm`` around ``(theta, alpha)``,
    ``+-half_width_deg`` and 0 on each angle (the centre included)."""
    offsets = (-half_width_deg, 0.0, half_width_deg)
    return [
        (float(theta_deg + dt), float(alpha_deg + da), float(length_mm))
        for dt in offsets
        for da in offsets
    ]
