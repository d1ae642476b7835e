"""The fit evaluated: against standard regressors, over (theta, alpha), as a reward landscape."""

from __future__ import annotations

import numpy as np
import pandas as pd
import torch

from .baselines import best_smoothing, gaussian_process
from .crossval import out_of_fold, scores
from .model import APPROXIMATORS, FitReport, Surrogate, training_set, with_anchors
from .simulator import RBFNPushTask


def compare_regressors(
    frame: pd.DataFrame,
    pk_ref: np.ndarray,
    rbfn_cfg,
    report: FitReport,
    gp_cfg,
) -> pd.DataFrame:
    """Held-out RMSE and R^2 per output for the RBFN and two standard regressors, same folds.

    The baselines train on the same anchored folds as the RBFN; scipy's RBFInterpolator
    gets the best of ``rbfn_cfg.interpolator_smoothings`` (chosen on those folds, which
    favours it); the GP is ``gp_cfg``'s (conf/surrogate/gp.yaml). Columns: ``output,
    method, rmse, r2, rbfn_vs_best`` (RBFN RMSE / best other).
    """
    data = training_set(frame, pk_ref)
    x, low, high = data.x, data.low, data.high
    splits = data.folds(rbfn_cfg.folds, rbfn_cfg.fit_seed)
    rows = [report.scores.assign(method="rbfn")]
    for columns in APPROXIMATORS.values():
        y, y_anchor = data.targets(columns)
        smoothing, best = best_smoothing(
            rbfn_cfg.interpolator_smoothings,
            low,
            high,
            x,
            y,
            data.x_anchor,
            y_anchor,
            splits,
            columns,
        )
        rows.append(best.assign(method=f"scipy RBFInterpolator (smoothing {smoothing:g})"))
        predict = with_anchors(gaussian_process(low, high, gp_cfg), data.x_anchor, y_anchor)
        rows.append(
            scores(y, out_of_fold(predict, x, y, splits), list(columns)).assign(
                method="scikit-learn GP"
            )
        )
    table = pd.concat(rows, ignore_index=True)[["output", "method", "rmse", "r2"]]
    rbfn = table[table.method == "rbfn"].set_index("output").rmse
    others = table[table.method != "rbfn"].groupby("output").rmse.min()
    table["rbfn_vs_best"] = table.output.map(rbfn / others)
    return table


def surface(surrogate: Surrogate, output: str, depth_mm: float, thetas, alphas) -> pd.DataFrame:
    """One output over (theta, alpha) at push depth ``depth_mm``, unclipped (may extrapolate).

    Columns ``theta_deg, alpha_deg, depth_mm, output, value, extrapolated``.
    """
    grid = torch.tensor([[t, a, depth_mm] for a in alphas for t in thetas], dtype=torch.float64)
    name = "visual" if output in APPROXIMATORS["visual"] else output
    column = APPROXIMATORS[name].index(output)
    with torch.no_grad():
        values = surrogate.models[name](grid)[:, column].numpy()
    return pd.DataFrame(
        {
            "theta_deg": grid[:, 0].numpy(),
            "alpha_deg": grid[:, 1].numpy(),
            "depth_mm": depth_mm,
            "output": output,
            "value": values,
            "extrapolated": depth_mm > float(surrogate.high[2]),
        }
    )


def reward_landscape(task: RBFNPushTask, thetas, alphas, length_mm: float) -> pd.DataFrame:
    """``r_stepV`` and ``r_stepH`` of straight-push states over directions at one length."""
    states = torch.tensor([[t, a, length_mm] for a in alphas for t in thetas], dtype=torch.float64)
    rewards = task.step_rewards(task.clip_state(states))
    return pd.DataFrame(
        {
            "theta_deg": states[:, 0].numpy(),
            "alpha_deg": states[:, 1].numpy(),
            "length_mm": length_mm,
            "r_stepV": rewards[:, 0].numpy(),
            "r_stepH": rewards[:, 1].numpy(),
        }
    )
