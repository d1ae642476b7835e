"""``pushpath check``: compare a fresh ``results/`` with the committed one, per metric.

Tables (CSV) and metrics (JSON) under results/ are compared cell by cell:
numbers within the tolerance of the first matching rule of TOLERANCES, all
else exactly. Every drift is named: file, row/column or key, both values.
"""

from __future__ import annotations

import io
import json
import math
import subprocess
from dataclasses import dataclass
from fnmatch import fnmatch
from pathlib import Path

import pandas as pd

from ..config import REPO_ROOT

CHECKED = ("tables/*.csv", "data/*.csv", "data/*.csv.gz", "metrics/*.json")
"""Which result files carry numbers to check (relative to results/)."""


class CheckError(RuntimeError):
    """The reference revision cannot be read; the message names the fix."""


@dataclass(frozen=True)
class Tolerance:
    """Numbers in matching files and columns/keys may differ by rtol * |committed| + atol."""

    files: str
    where: str
    rtol: float
    atol: float
    reason: str


TOLERANCES: tuple[Tolerance, ...] = (
    Tolerance("tables/parameters.csv", "*", 0.0, 0.0, "config values: exact"),
    Tolerance("metrics/*.json", "*seconds*", math.inf, math.inf, "wall time: not a result"),
    Tolerance("*", "*", 1e-9, 1e-12, "deterministic pipeline: float round-off only"),
)


@dataclass(frozen=True)
class Drift:
    """One value that differs beyond tolerance (or a file that is missing or reshaped)."""

    file: str
    where: str
    committed: object
    fresh: object
    tolerance: str

    def __str__(self) -> str:
        return (
            f"{self.file} [{self.where}]: committed {self.committed!r}, fresh "
            f"{self.fresh!r} ({self.tolerance})"
        )


def tolerance_for(file: str, where: str) -> Tolerance:
    """The first rule of TOLERANCES that matches ``file`` and ``where``."""
    return next(t for t in TOLERANCES if fnmatch(file, t.files) and fnmatch(where, t.where))


def _close(committed: float, fresh: float, tol: Tolerance) -> bool:
    if math.isnan(committed) or math.isnan(fresh):
        return math.isnan(committed) and math.isnan(fresh)
    return abs(fresh - committed) <= tol.rtol * abs(committed) + tol.atol


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def compare_values(file: str, where: str, committed: object, fresh: object) -> Drift | None:
    """A Drift if the two values differ beyond the tolerance for (file, where)."""
    tol = tolerance_for(file, where)
    label = f"rtol={tol.rtol:g}, atol={tol.atol:g}: {tol.reason}"
    if _is_number(committed) and _is_number(fresh):
        ok = _close(float(committed), float(fresh), tol)
    else:
        ok = committed == fresh
    return None if ok else Drift(file, where, committed, fresh, label)


def compare_tables(file: str, committed: pd.DataFrame, fresh: pd.DataFrame) -> list[Drift]:
    """Cell-by-cell drifts between two versions of a CSV table."""
    if list(committed.columns) != list(fresh.columns) or len(committed) != len(fresh):
        return [
            Drift(
                file,
                "shape",
                (list(committed.columns), len(committed)),
                (list(fresh.columns), len(fresh)),
                "columns and row count must match",
            )
        ]
    drifts = []
    for column in committed.columns:
        for row, (old, new) in enumerate(zip(committed[column], fresh[column], strict=True)):
            old, new = (v.item() if hasattr(v, "item") else v for v in (old, new))
            drift = compare_values(file, f"row {row}, {column}", old, new)
            if drift is not None:
                drifts.append(drift)
    return drifts


def _flatten(obj: object, prefix: str = "") -> dict[str, object]:
    if isinstance(obj, dict):
        return {
            k: v
            for key, value in obj.items()
            for k, v in _flatten(value, f"{prefix}{key}.").items()
        }
    if isinstance(obj, list):
        return {
            k: v for i, value in enumerate(obj) for k, v in _flatten(value, f"{prefix}{i}.").items()
        }
    return {prefix.rstrip("."): obj}


def compare_json(file: str, committed: object, fresh: object) -> list[Drift]:
    """Key-by-key drifts between two versions of a JSON metrics file."""
    old, new = _flatten(committed), _flatten(fresh)
    drifts = [
        Drift(file, key, old.get(key, "<absent>"), new.get(key, "<absent>"), "key sets differ")
        for key in sorted(set(old) ^ set(new))
    ]
    for key in sorted(set(old) & set(new)):
        drift = compare_values(file, key, old[key], new[key])
        if drift is not None:
            drifts.append(drift)
    return drifts


def _committed_files(ref: str, repo: Path) -> dict[str, bytes]:
    found = subprocess.run(
        ["git", "rev-parse", "--verify", "--quiet", f"{ref}^{{commit}}"],
        cwd=repo,
        capture_output=True,
        text=True,
    )
    if found.returncode != 0:
        raise CheckError(
            f"--ref {ref!r} is not a revision of {repo} (use a commit, tag or branch, "
            "e.g. HEAD or HEAD~1; `git log --oneline -- results/` lists the results' commits)"
        )
    listing = subprocess.run(
        ["git", "ls-tree", "-r", "--name-only", ref, "results/"],
        cwd=repo,
        check=True,
        capture_output=True,
        text=True,
    ).stdout.split()
    files = {}
    for path in listing:
        relative = path.removeprefix("results/")
        if any(fnmatch(relative, pattern) for pattern in CHECKED):
            files[relative] = subprocess.run(
                ["git", "show", f"{ref}:{path}"], cwd=repo, check=True, capture_output=True
            ).stdout
    return files


def check_results(
    results_dir: Path | None = None, ref: str = "HEAD", repo: Path = REPO_ROOT
) -> list[Drift]:
    """Every drift of ``results_dir`` (default: the repo's results/) from the files at ``ref``."""
    results_dir = Path(results_dir or repo / "results")
    drifts = []
    for relative, blob in sorted(_committed_files(ref, repo).items()):
        fresh_path = results_dir / relative
        if not fresh_path.is_file():
            drifts.append(Drift(relative, "file", "present", "missing", "every result must exist"))
            continue
        if relative.endswith(".json"):
            drifts += compare_json(relative, json.loads(blob), json.loads(fresh_path.read_text()))
        else:
            compression = "gzip" if relative.endswith(".gz") else None
            committed = pd.read_csv(io.BytesIO(blob), compression=compression)
            fresh = pd.read_csv(fresh_path, compression=compression)
            drifts += compare_tables(relative, committed, fresh)
    return drifts
