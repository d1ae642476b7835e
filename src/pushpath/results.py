"""Where a notebook writes: ``results/{tables,figures,data,metrics}``, atomically."""

from __future__ import annotations

import gzip
import io
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .config import REPO_ROOT
from .io import write_bytes_atomic, write_csv_atomic, write_json_atomic


@dataclass(frozen=True)
class Results:
    """A results folder; the pipeline points notebooks at a staging copy of it."""

    root: Path

    @classmethod
    def at(cls, results_dir: str | Path = "") -> Results:
        """``results_dir`` or, when empty, the repo's ``results/``."""
        return cls(Path(results_dir) if str(results_dir) else REPO_ROOT / "results")

    @property
    def promoted_root(self) -> Path:
        """Where earlier steps' outputs are: ``results/`` itself, also when writing to staging.

        The pipeline runs a step with ``results_dir = <results>/.staging/<NN>-<pid>``; its
        inputs (earlier steps' outputs) were promoted to ``<results>``.
        """
        if self.root.parent.name == ".staging":
            return self.root.parent.parent
        return self.root

    def input(self, *parts: str) -> Path:
        """Path of an earlier step's output, e.g. ``input("data")``."""
        return self.promoted_root.joinpath(*parts)

    def table(self, frame: Any, name: str) -> Path:
        """Write a DataFrame to ``tables/<name>.csv``."""
        return write_csv_atomic(self.root / "tables" / f"{name}.csv", frame)

    def data(self, frame: Any, name: str, compress: bool = False) -> Path:
        """Write the data behind a figure to ``data/<name>.csv`` (``.csv.gz`` if ``compress``).

        The gzip stream carries no file name or time, so the same table gives the same bytes.
        """
        if not compress:
            return write_csv_atomic(self.root / "data" / f"{name}.csv", frame)
        text = frame.to_csv(index=False).encode()
        packed = gzip.compress(text, compresslevel=9, mtime=0)
        return write_bytes_atomic(self.root / "data" / f"{name}.csv.gz", packed)

    def metrics(self, values: dict, name: str) -> Path:
        """Write numbers the results check compares to ``metrics/<name>.json``."""
        return write_json_atomic(self.root / "metrics" / f"{name}.json", values)

    def figure(self, fig: Any, name: str, dpi: int = 120) -> Path:
        """Save a matplotlib figure to ``figures/<name>.png`` (no timestamp: reproducible bytes)."""
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=dpi, bbox_inches="tight", metadata={"Software": None})
        return write_bytes_atomic(self.root / "figures" / f"{name}.png", buffer.getvalue())
