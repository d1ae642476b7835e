"""Where a notebook writes: ``results/{tables,figures,data,metrics}``, atomically."""

from __future__ import annotations

import gzip
import io
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .files import write_bytes_atomic, write_csv_atomic, write_json_atomic


@dataclass(frozen=True)
class Results:
    """Where a notebook writes (``root``) and where it reads earlier steps' outputs (``inputs``).

    The pipeline runs a step with ``root`` = a staging folder and ``inputs`` = the results
    folder the earlier steps were promoted to; both are passed explicitly.
    """

    root: Path
    inputs: Path

    @classmethod
    def at(
        cls,
        results_dir: str | Path = "",
        inputs_dir: str | Path = "",
        overrides: Sequence[str] = (),
    ) -> Results:
        """Write to ``results_dir``, read earlier steps' outputs from ``inputs_dir``.

        An empty ``results_dir`` (a notebook run by hand or interactively) writes to a run
        folder of its own, ``runs/manual-<overrides>-<hash>/``, never to the committed
        ``results/``; an empty ``inputs_dir`` reads the committed ``results/``.
        """
        from .runs import COMMITTED_RESULTS, open_run

        root = Path(results_dir) if str(results_dir) else open_run(overrides, prefix="manual")
        return cls(root, Path(inputs_dir) if str(inputs_dir) else COMMITTED_RESULTS)

    def input(self, *parts: str) -> Path:
        """Path of an earlier step's output, e.g. ``input("data")``."""
        return self.inputs.joinpath(*parts)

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
