"""Notebook 06's generated text: the verdicts in words."""

from __future__ import annotations

import pandas as pd

from ...vocabulary import CRITERIA


def verdict_lines(tests: pd.DataFrame, transferred: pd.DataFrame) -> list[str]:
    """The verdicts in words, primary criterion first (per claim and stratum), and the
    physics gain of the learned paths over the best continuous straight push (deg)."""
    lines = []
    for criterion in CRITERIA:
        lines.append(f"criterion {criterion}:")
        for row in tests[tests.criterion == criterion].itertuples():
            lines.append(f"  {row.claim} [{row.stratum}]: {row.verdict}")
    gain = transferred.groupby("agent").achieved_minus_continuous.mean()
    lines.append(
        "learned paths vs the best continuous straight push in pybullet (deg): "
        + ", ".join(f"{a} {v:+.2f}" for a, v in gain.items())
    )
    return lines
