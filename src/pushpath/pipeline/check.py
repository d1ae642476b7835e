"""``pushpath check``: compare a fresh ``results/`` with the committed one, in two tiers.

*Exact* tier: the physics data, the simulator and every table that does not pass through
learning (steps 00-03, and the physics-only files of steps 06-07; :data:`TIERS`). Tables
(CSV) and metrics (JSON) are compared cell by cell: numbers within the tolerance of the
first matching rule of :data:`.values.TOLERANCES`, all else exactly. Every drift is named.

*Statistical* tier: everything downstream of learning (steps 04-07). Learning amplifies
round-off into other per-seed trajectories, so on another CPU these files differ value by
value while the conclusions hold. There the check compares the conclusions
(:data:`.conclusions.CONCLUSIONS`) as two samples, committed learners against fresh: per agent and
condition the same seeds, the share learned (Fisher's exact test), episodes before learned
and final outcome (Mann-Whitney U), estimates against the committed ones (z tests from
both confidence intervals), Holm-corrected across the whole check at a family-wise
:data:`FAMILY_ALPHA`; every claim's verdict identical, and a sensitivity reading never
reversed. Values that differ are counted, not failed; a changed shape or key set fails.
"""

from __future__ import annotations

import io
import json
import subprocess
from dataclasses import dataclass, field
from fnmatch import fnmatch
from pathlib import Path

import numpy as np
import pandas as pd

from ..config import REPO_ROOT
from .conclusions import (
    FAMILY_ALPHA,
    VARYING_ROWS,
    Conclusion,
    compare_varying_rows,
    conclusions_of,
    decide,
)
from .values import Drift, compare_values, tolerance_for

CHECKED = ("tables/*.csv", "data/*.csv", "data/*.csv.gz", "metrics/*.json")
"""Which result files carry numbers to check (relative to results/)."""


class CheckError(RuntimeError):
    """The reference revision cannot be read; the message names the fix."""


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
        old_values, new_values = committed[column], fresh[column]
        for row in _candidate_rows(file, column, old_values, new_values):
            old, new = (
                v.item() if hasattr(v, "item") else v for v in (old_values[row], new_values[row])
            )
            drift = compare_values(file, f"row {row}, {column}", old, new)
            if drift is not None:
                drifts.append(drift)
    return drifts


def _candidate_rows(file: str, column: str, old: pd.Series, new: pd.Series) -> np.ndarray:
    """Rows where the column's values may drift (a vectorised pre-filter; each candidate is
    then judged by :func:`compare_values`, one rule per column as TOLERANCES name none by
    row)."""
    numeric = all(
        pd.api.types.is_numeric_dtype(v) and not pd.api.types.is_bool_dtype(v) for v in (old, new)
    )
    if numeric:
        tol = tolerance_for(file, f"row 0, {column}")
        a, b = old.to_numpy(float), new.to_numpy(float)
        with np.errstate(invalid="ignore"):
            close = np.abs(b - a) <= tol.rtol * np.abs(a) + tol.atol
        same = close | (np.isnan(a) & np.isnan(b))
    else:
        same = (old.to_numpy(object) == new.to_numpy(object)) | (old.isna() & new.isna()).to_numpy()
    return np.flatnonzero(~same)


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


EXACT, STATISTICAL = "exact", "statistical"


@dataclass(frozen=True)
class TierRule:
    """Files matching ``files`` (relative to results/) belong to ``tier``."""

    files: str
    tier: str
    reason: str


TIERS: tuple[TierRule, ...] = (
    TierRule("data/comparison_straight_search.csv", EXACT, "step 06's search in physics"),
    TierRule("data/robustness_offgrid_pushes.csv", EXACT, "step 07's physics pushes and fits"),
    TierRule("data/robustness_travel.csv", EXACT, "step 07's grids in physics"),
    *(
        TierRule(f"*/{prefix}*", STATISTICAL, f"step {step}: downstream of learning")
        for step, prefix in (
            ("04", "reinforce"),
            ("05", "nac"),
            ("06", "comparison"),
            ("07", "robustness"),
        )
    ),
    TierRule("*", EXACT, "physics, the simulator's fit, config: no learning"),
)
"""The first matching rule gives a file's tier."""


def tier_of(file: str) -> TierRule:
    """The first rule of :data:`TIERS` that matches ``file``."""
    return next(rule for rule in TIERS if fnmatch(file, rule.files))


@dataclass
class CheckReport:
    """The outcome of both tiers."""

    tiers: dict[str, str]
    """Each checked file's tier."""
    exact: list[Drift]
    """Exact-tier drifts (each one fails)."""
    statistical: list[Drift]
    """Statistical-tier failures: a conclusion that did not reproduce, a changed shape."""
    conclusions: int
    """Conclusions checked in the statistical tier."""
    differences: dict[str, int]
    """Per statistical file: values that differ beyond round-off (counted, not failed)."""
    moved: list[Drift] = field(default_factory=list)
    """Readings (:attr:`Verdicts.readings`) that moved to or from inconclusive (reported)."""

    @property
    def drifts(self) -> list[Drift]:
        """Every failure, exact tier first."""
        return [*self.exact, *self.statistical]

    @property
    def ok(self) -> bool:
        return not self.drifts

    def files_in(self, tier: str) -> list[str]:
        return sorted(file for file, t in self.tiers.items() if t == tier)

    def summary(self) -> str:
        """Two lines: each tier's files and outcome."""
        n_diff = sum(self.differences.values())
        return (
            f"exact tier: {len(self.files_in(EXACT))} files, {len(self.exact)} drift(s)\n"
            f"statistical tier: {len(self.files_in(STATISTICAL))} files, "
            f"{len(self.statistical)} of {self.conclusions} conclusions failed "
            f"(tests at family-wise {FAMILY_ALPHA:g}); {len(self.moved)} reading(s) moved; "
            f"{n_diff} per-seed value(s) differ in "
            f"{sum(1 for n in self.differences.values() if n)} file(s) (not a failure)"
        )


def _values_differing(drifts: list[Drift]) -> tuple[int, list[Drift]]:
    """Split a statistical file's cell drifts into counted differences and structural ones."""
    structural = [d for d in drifts if d.where in {"shape", "file"} or "key sets" in d.tolerance]
    return len(drifts) - len(structural), structural


def check_report(
    results_dir: Path | None = None,
    ref: str = "HEAD",
    repo: Path = REPO_ROOT,
    only: tuple[str, ...] = ("*",),
) -> CheckReport:
    """Both tiers of ``results_dir`` (default: the repo's results/) against the files at
    ``ref`` (those matching a pattern of ``only``)."""
    results_dir = Path(results_dir or repo / "results")
    report = CheckReport({}, [], [], 0, {})
    conclusions: list[Conclusion] = []
    committed_files = _committed_files(ref, repo)
    for relative, blob in sorted(committed_files.items()):
        if not any(fnmatch(relative, pattern) for pattern in only):
            continue
        tier = tier_of(relative).tier
        report.tiers[relative] = tier
        fresh_path = results_dir / relative
        if not fresh_path.is_file():
            missing = Drift(relative, "file", "present", "missing", "every result must exist")
            (report.exact if tier == EXACT else report.statistical).append(missing)
            continue
        committed = fresh = None
        varying = next((rule for rule in VARYING_ROWS if rule.file == relative), None)
        if relative.endswith(".json"):
            drifts = compare_json(relative, json.loads(blob), json.loads(fresh_path.read_text()))
        else:
            compression = "gzip" if relative.endswith(".gz") else None
            committed = pd.read_csv(io.BytesIO(blob), compression=compression)
            fresh = pd.read_csv(fresh_path, compression=compression)
            if varying is not None and tier == STATISTICAL:
                report.differences[relative], structural = compare_varying_rows(
                    varying, committed, fresh
                )
                report.statistical += structural
                continue
            drifts = compare_tables(relative, committed, fresh)
        if tier == EXACT:
            report.exact += drifts
            continue
        report.differences[relative], structural = _values_differing(drifts)
        report.statistical += structural
        if committed is not None and not structural:
            conclusions += conclusions_of(relative, committed, fresh)
    report.conclusions = len(conclusions)
    report.statistical += decide(conclusions)
    report.moved = [
        Drift(c.file, c.where, c.committed, c.fresh, c.reason) for c in conclusions if c.moved
    ]
    return report


def check_results(
    results_dir: Path | None = None, ref: str = "HEAD", repo: Path = REPO_ROOT
) -> list[Drift]:
    """Every failure of both tiers (:func:`check_report`)."""
    return check_report(results_dir, ref, repo).drifts
