"""What every section of ``docs/results.md`` shares: a record file or its absence, a Markdown
table, a p."""

from __future__ import annotations

from pathlib import Path

import pandas as pd


class MissingResults(Exception):
    """A section's input file is not in this run's results."""


def read_record(results: Path, part: str, writer: str = "") -> pd.DataFrame:
    """The CSV ``results/<part>``; :class:`MissingResults` naming it (and ``writer``, the
    command that writes it) when the run has none."""
    path = results / part
    if not path.is_file():
        raise MissingResults(f"{part} ({writer})" if writer else part)
    return pd.read_csv(path)


def markdown_table(frame: pd.DataFrame) -> str:
    """A GitHub table of ``frame`` (already formatted as strings)."""
    head = "| " + " | ".join(frame.columns) + " |"
    rule = "|" + "---|" * len(frame.columns)
    rows = ["| " + " | ".join(str(value) for value in row) + " |" for row in frame.to_numpy()]
    return "\n".join([head, rule, *rows])


def p_text(value: float) -> str:
    """A p-value in two significant digits, '-' where no test ran."""
    return "-" if pd.isna(value) else f"{value:.2g}"
