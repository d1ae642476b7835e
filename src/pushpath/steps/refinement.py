"""Notebook 09: the simulator refined where the learners go (``pushpath refine``' record).

The computation is ``pushpath refine`` (:mod:`pushpath.refinement`, ~2 min on 2 cores). It
needs steps 06 and 07's outputs, so inside the pipeline it would add its whole time after
the longest step: it is its own command, and its record is ``results/refinement/``.
:func:`run` reads that record (a run folder's own ``refinement/`` first, if it has one) and
writes ``metrics/refinement_record.json``; :func:`figures` draws both figures from it;
:func:`answers` writes the answer in words. Units: deg, physics pushes.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd

from ..config import ConfigFamily
from ..pathstudy.settings import ARM_LABELS
from ..refinement.dataset import BLIND, LOOP
from ..refinement.figure import record_figures
from ..results import Results
from ..runs import COMMITTED_RESULTS

RECORD = "refinement"
"""The folder ``pushpath refine`` writes under ``results/``."""
METRICS_NAME = "refinement_record"


class MissingRefinement(FileNotFoundError):
    """No ``refinement/`` record: ``pushpath refine`` writes it."""


@dataclass(frozen=True)
class RefinementResult:
    """The refinement record: its headline numbers, rounds and arms' outcomes."""

    folder: Path
    headline: dict
    rounds: pd.DataFrame
    arms: pd.DataFrame


def record_folder(out: Results) -> Path:
    """The run's own ``refinement/`` if it holds one, else the committed record."""
    for folder in (out.input(RECORD), COMMITTED_RESULTS / RECORD):
        if (folder / "metrics" / "refinement.json").is_file():
            return folder
    raise MissingRefinement(
        f"no refinement record in {out.input(RECORD)} or {COMMITTED_RESULTS / RECORD}: run "
        "`pushpath refine` (or git checkout -- results/refinement)"
    )


def load(out: Results) -> RefinementResult:
    folder = record_folder(out)
    return RefinementResult(
        folder=folder,
        headline=json.loads((folder / "metrics" / "refinement.json").read_text()),
        rounds=pd.read_csv(folder / "tables" / "refinement_rounds.csv"),
        arms=pd.read_csv(folder / "tables" / "refinement_arms.csv"),
    )


def run(family: ConfigFamily, out: Results) -> RefinementResult:
    """Read the record; write ``metrics/refinement_record.json`` (per design, the last
    round's pushes fitted and each arm's gap to the best straight push, deg)."""
    result = load(out)
    last = result.arms.loc[result.arms.groupby(["design", "arm"])["round"].idxmax()]
    out.metrics(
        {
            "best_straight_r_stepV_deg": float(result.headline["best_straight"]["r_stepV"]),
            "target_gap_deg": float(result.headline["target_gap_deg"]),
            "loop_stop_reason": result.headline["loop_stop_reason"],
            "last_rounds": last[["design", "arm", "pushes_fitted", "gap_to_best_deg"]].to_dict(
                orient="records"
            ),
        },
        METRICS_NAME,
    )
    return result


def figures(out: Results) -> dict[str, plt.Figure]:
    """The outcome against physics pushes fitted, and the landscape before and after."""
    return record_figures(record_folder(out))  # sets the theme itself, as steps 01, 07, 08


def answers(result: RefinementResult) -> str:
    """The refinement's answer from the record, in words (markdown)."""
    rounds, arms = result.rounds, result.arms
    gap = float(result.headline["target_gap_deg"])
    best = float(result.headline["best_straight"]["r_stepV"])
    loop = rounds[rounds["design"] == LOOP].sort_values("round")
    first, last = loop.iloc[0], loop.iloc[-1]
    lines = [
        f"**Does refining where the learners go close the gap?** The loop stopped after round "
        f"{int(last['round'])} ({last['stop_reason'] or 'budget'}), with "
        f"{int(last['pushes_fitted'])} extra physics pushes fitted. The simulator's error at the "
        f"physics optimum went from {first['error_at_physics_optimum_deg']:+.2f} to "
        f"{last['error_at_physics_optimum_deg']:+.2f} deg, at its own optimum from "
        f"{first['error_at_own_optimum_deg']:+.2f} to {last['error_at_own_optimum_deg']:+.2f} "
        f"deg; its off-grid RMSE from {first['offgrid_rmse_r_stepV_deg']:.3f} to "
        f"{last['offgrid_rmse_r_stepV_deg']:.3f} deg. The learned paths in physics, against the "
        f"best straight push ({best:.2f} deg; the target is within {gap:g} deg):",
    ]
    at = int(last["pushes_fitted"])
    for arm, rows in arms[arms["pushes_fitted"] == at].groupby("arm", sort=False):
        by = rows.set_index("design")
        parts = []
        for design, label in ((LOOP, "the loop"), (BLIND, "as many pushes spent blindly")):
            if design in by.index:
                row = by.loc[design]
                met = "met" if row["gap_to_best_deg"] >= -gap else "not met"
                parts.append(
                    f"{label} {row['outcome_median_deg']:.2f} deg "
                    f"[{row['outcome_ci_low_deg']:.2f}, {row['outcome_ci_high_deg']:.2f}], "
                    f"{row['gap_to_best_deg']:+.2f} ({met})"
                )
        lines.append(f"- {ARM_LABELS.get(arm, arm)}: " + "; ".join(parts))
    return "\n".join(lines)
