"""Notebook 06's generated text: the verdicts in words."""

from __future__ import annotations

import pandas as pd

from ...vocabulary import CRITERIA


def verdict_lines(
    tests: pd.DataFrame, transferred: pd.DataFrame, summary: pd.DataFrame, threshold: float
) -> list[str]:
    """The verdicts in words, primary criterion first (per claim and stratum), each
    criterion's learners it cannot be met for (``summary``'s ``unattainable``: ceiling below
    ``threshold``), and the physics gain of the learned paths over the best continuous
    straight push (deg)."""
    lines = []
    for criterion in CRITERIA:
        lines.append(f"criterion {criterion}:")
        for row in tests[tests.criterion == criterion].itertuples():
            lines.append(f"  {row.claim} [{row.stratum}]: {row.verdict}")
        out_of_reach = summary[(summary.criterion == criterion) & summary.unattainable]
        for row in out_of_reach.itertuples():
            lines.append(
                f"  unattainable for {row.label}: its ceiling {row.ceiling:.2f} is below the "
                f"threshold {threshold:g}, so its {row.learned:.0%} learned are noise crossings"
            )
    gain = transferred.groupby("agent").achieved_minus_continuous.mean()
    lines.append(
        "learned paths vs the best continuous straight push in pybullet (deg): "
        + ", ".join(f"{a} {v:+.2f}" for a, v in gain.items())
    )
    return lines
