"""What every section of ``docs/results.md`` shares: a missing input, a Markdown table, a p."""

from __future__ import annotations

import pandas as pd


class MissingResults(Exception):
    """A section's input file is not in this run's results."""


def markdown_table(frame: pd.DataFrame) -> str:
    """A GitHub table of ``frame`` (already formatted as strings)."""
    head = "| " + " | ".join(frame.columns) + " |"
    rule = "|" + "---|" * len(frame.columns)
    rows = ["| " + " | ".join(str(value) for value in row) + " |" for row in frame.to_numpy()]
    return "\n".join([head, rule, *rows])


def p_text(value: float) -> str:
    """A p-value in two significant digits, '-' where no test ran."""
    return "-" if pd.isna(value) else f"{value:.2g}"
