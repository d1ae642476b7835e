"""Notebook 06's first answer: the fair comparison of ``pushpath sensitivity`` (each learner at
its own step size, tuned on seeds kept apart; the haptic weight as an axis), read from its
committed record ``results/sensitivity/``, and why the tables as printed fail."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from ...runs import COMMITTED_RESULTS
from ...vocabulary import PRIMARY_CRITERION

SENSITIVITY_RECORD = COMMITTED_RESULTS / "sensitivity"
"""The committed record of ``make sensitivity`` (76 min on 2 cores; not part of reproduce)."""
TABLES = ("sensitivity_best", "tuned_comparison", "sensitivity_claims", "haptic_ratios")
FIGURES = ("sensitivity", "haptic_weight")


@dataclass
class FairComparison:
    """The sensitivity record's tables and figures, as notebook 06 shows them."""

    best: pd.DataFrame
    """Each learner's best step per reward on the tuning seeds (the curves round)."""
    tuned: pd.DataFrame
    """The tuned steps on the evaluation seeds (PPO and CMA-ES are this notebook's run)."""
    claims: pd.DataFrame
    """Both claims' tests, one row per distinct comparison, Holm across all."""
    haptic: pd.DataFrame
    """The VH/V ratio of episodes before learned per haptic weight, learner and pK'."""
    figures: dict[str, Path]
    """``sensitivity`` (share learned and median episodes against alpha) and
    ``haptic_weight`` (the ratio against w): PNG paths."""


def read_fair_comparison(record: Path = SENSITIVITY_RECORD) -> FairComparison:
    """The record's tables and figure paths; FileNotFoundError naming the fix when any is
    missing (before the step trains anything)."""
    tables = {name: record / "tables" / f"{name}.csv" for name in TABLES}
    figures = {name: record / "figures" / f"{name}.png" for name in FIGURES}
    missing = [str(p.relative_to(record)) for p in [*tables.values(), *figures.values()]]
    missing = [m for m in missing if not (record / m).is_file()]
    if missing:
        raise FileNotFoundError(
            f"{record}: no {', '.join(missing)}: notebook 06 opens with the record of "
            "`make sensitivity`; restore it with `git checkout -- results/sensitivity` or "
            "rerun it (`make sensitivity`, about 76 min on 2 cores)"
        )
    best = pd.read_csv(tables["sensitivity_best"])
    return FairComparison(
        best=best[best["round"] == "curves"].reset_index(drop=True),
        tuned=pd.read_csv(tables["tuned_comparison"]),
        claims=pd.read_csv(tables["sensitivity_claims"]),
        haptic=pd.read_csv(tables["haptic_ratios"]),
        figures=figures,
    )


def as_printed_lines(
    summary: pd.DataFrame, best: pd.DataFrame, printed: Mapping[str, tuple[str, float]], unit: str
) -> list[str]:
    """One line per study agent and condition: its share learned in this run (the tables'
    step sizes, returns in ``unit``) beside its tuned step and share from the record.

    ``summary``: the step's summary table (criterion, agent, condition, label, seeds,
    learned); ``best``: :attr:`FairComparison.best`; ``printed``: agent -> (the record's
    learner name for its update rule, the step size this run used)."""
    rows = summary[summary.criterion == PRIMARY_CRITERION]
    lines = []
    for row in rows[rows.agent.isin(list(printed))].itertuples():
        learner, alpha = printed[row.agent]
        line = (
            f"{row.label}: as printed (alpha {alpha:.3g}, returns in {unit}) it learns in "
            f"{row.learned:.0%} of {row.seeds} seeds"
        )
        tuned = best[(best.learner == learner) & (best.condition == row.condition)]
        if len(tuned):
            t = tuned.iloc[0]
            line += (
                f"; tuned with returns in deg its step is {t.learning_rate:.3g} "
                f"({t.learning_rate / alpha:.3g} x the table's), where it learns in "
                f"{t.learned:.0%} of the tuning seeds"
            )
        lines.append(line)
    return lines
