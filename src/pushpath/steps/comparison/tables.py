"""Notebook 06's tables: the summary, the sensitivity of the verdicts, and
``metrics/comparison.json``."""

from __future__ import annotations

from collections.abc import Sequence

import pandas as pd

from ...config import PushPathConfig
from ...metrics.learned import (
    learned_by_setting,
    task_outcome_learned,
)
from ...metrics.stats import ALL_CLAIMS, claim_rows
from ...vocabulary import CONDITIONS, PRIMARY_CRITERION, RETURN_CRITERION
from .labels import in_label_order
from .training import Trained

REFERENCE_COLUMNS = ["r_init", "r_opt", "r_ceiling", "attainable"]
TRANSFER_MEANS = [
    "predicted_r_stepV",
    "achieved_r_stepV",
    "end_straight_r_stepV",
    "same_end_r_stepV",
    "continuous_r_stepV",
    "achieved_minus_end_straight",
    "achieved_minus_continuous",
]


def summary_table(learned: pd.DataFrame) -> pd.DataFrame:
    """The headline table, one row per criterion, agent and condition: seeds, share learned,
    median episodes before learned (censored runs at their budget), budget, median final
    and area-under-curve normalised task outcome (at the common horizon)."""
    learned = in_label_order(learned)
    learned = learned.iloc[(learned.criterion != PRIMARY_CRITERION).argsort(kind="stable")]
    return (
        learned.groupby(["criterion", "agent", "condition", "label"], sort=False)
        .agg(
            seeds=("seed", "size"),
            learned=("learned", "mean"),
            median=("episodes_before_learned", "median"),
            budget=("budget", "first"),
            final_outcome=("final_outcome", "median"),
            auc_outcome=("auc_outcome", "median"),
        )
        .reset_index()
    )


def with_ceilings(
    summary: pd.DataFrame, references: pd.DataFrame, threshold: float
) -> pd.DataFrame:
    """The summary with each return-criterion row's ceiling: the mean over its learners of
    ``attainable``, the normalised expected return of the optimum under the agent's own
    exploration noise (NaN for a learner without a fixed sigma, and for the task outcome,
    the noise-free mean's). ``unattainable``: the ceiling is below ``threshold``, so the
    criterion cannot be met on average and a share learned there counts noise crossings."""
    ceiling = pd.Series(float("nan"), index=summary.index)
    if "attainable" in references:
        means = references.groupby(["agent", "condition"]).attainable.mean()
        keys = zip(summary.agent, summary.condition, strict=True)
        found = [means.get(key, float("nan")) for key in keys]
        ceiling = ceiling.where(summary.criterion != RETURN_CRITERION, found)
    return summary.assign(ceiling=ceiling, unattainable=ceiling < threshold)


def sensitivity_table(
    trained: Trained, thresholds: Sequence[float], windows: Sequence[int], cfg: PushPathConfig
) -> pd.DataFrame:
    """Each claim's verdict label and medians for every threshold, under both criteria:
    the task outcome (``window`` empty: it has ``metrics.eval_keep`` instead) and the return
    for every moving-average window. Columns: criterion, threshold, window, claim, stratum,
    verdict, median_a, median_b."""
    metrics, visual = cfg.metrics, trained.visual_optimum.visual_outcome
    by_return = learned_by_setting(
        trained.log, trained.references, [(t, w) for t in thresholds for w in windows]
    )
    rows = []
    for threshold in thresholds:
        points = [(PRIMARY_CRITERION, None)] + [(RETURN_CRITERION, window) for window in windows]
        for criterion, window in points:
            if criterion == PRIMARY_CRITERION:
                learned = task_outcome_learned(
                    trained.evaluations, visual, threshold, metrics.eval_keep
                )
            else:
                learned = by_return[(threshold, window)]
            for row in claim_rows(learned, ALL_CLAIMS, seed=cfg.seed, n_resamples=999):
                rows.append(
                    {
                        "criterion": criterion,
                        "threshold": threshold,
                        "window": window,
                        "claim": row["claim"],
                        "stratum": row["stratum"],
                        "verdict": row["verdict"].label(),
                        "median_a": row["median_a"],
                        "median_b": row["median_b"],
                    }
                )
    return pd.DataFrame(rows).astype({"window": "Int64"})


def comparison_metrics(
    summary: pd.DataFrame, optima: pd.DataFrame, transfer_values: dict, trained: Trained
) -> dict:
    """The numbers ``metrics/comparison.json`` records."""
    values = {"optimum_visual_outcome_deg": trained.visual_optimum.visual_outcome}
    for criterion, part in summary.groupby("criterion", sort=False):
        keys = [f"{a}/{c}" for a, c in zip(part.agent, part.condition, strict=True)]
        values[criterion] = {
            "median_episodes": dict(zip(keys, part["median"].astype(float), strict=True)),
            "fraction_learned": dict(zip(keys, part["learned"].astype(float), strict=True)),
        }
    values["optimum_nominal_return"] = {  # the returns' optima (the task's is in deg, above)
        r.condition: float(r.nominal_return)
        for r in optima.itertuples()
        if r.condition in CONDITIONS
    }
    values["transfer"] = transfer_values
    return values
