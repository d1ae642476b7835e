"""``pushpath check``: compare a fresh ``results/`` with the committed one, in two tiers.

*Exact* tier: the physics data, the simulator and every table that does not pass through
learning (steps 00-03, and the physics-only files of steps 06-07; :data:`TIERS`). Tables
(CSV) and metrics (JSON) are compared cell by cell: numbers within the tolerance of the
first matching rule of :data:`TOLERANCES`, all else exactly. Every drift is named.

*Statistical* tier: everything downstream of learning (steps 04-07). Learning amplifies
round-off into other per-seed trajectories, so on another CPU these files differ value by
value while the conclusions hold. There the check compares the conclusions
(:data:`CONCLUSIONS`): per agent and condition the share learned within a Wilson interval
of the committed share, the median episodes and final outcome within bootstrap intervals
of the committed medians, the same seeds, estimates within the committed confidence
intervals, and every claim's verdict identical. Values that differ are counted, not
failed; a changed shape or key set fails.
"""

from __future__ import annotations

import io
import json
import math
import subprocess
from dataclasses import dataclass
from fnmatch import fnmatch
from pathlib import Path

import numpy as np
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


CONFIDENCE = 0.99
"""Of the intervals a fresh conclusion must fall in: a rerun on another CPU is close to a
rerun with other seeds, and a family of some hundred intervals at 0.95 would fail by
chance."""


@dataclass(frozen=True)
class Verdicts:
    """Each claim's ``column`` (keyed by ``keys``) must be the committed one."""

    file: str
    keys: tuple[str, ...]
    column: str = "verdict"


@dataclass(frozen=True)
class Outcomes:
    """Per-learner outcomes: per group, the same seeds, the share ``learned`` within a
    Wilson interval of the committed share, each of ``medians`` within a percentile-
    bootstrap interval of the committed median."""

    file: str
    groups: tuple[str, ...]
    seed: str = "seed"
    learned: str = "learned"
    medians: tuple[str, ...] = ("episodes_before_learned", "final_outcome")


@dataclass(frozen=True)
class Estimates:
    """Each row's ``estimate`` within the committed row's ``[low, high]`` (rows keyed by
    ``keys``; NaN bounds: equal to the committed estimate)."""

    files: str
    keys: tuple[str, ...]
    estimate: str
    low: str
    high: str


CONCLUSIONS: tuple[Verdicts | Outcomes | Estimates, ...] = (
    Verdicts("tables/comparison_tests.csv", ("criterion", "claim", "stratum")),
    Verdicts(
        "tables/comparison_sensitivity.csv",
        ("criterion", "threshold", "window", "claim", "stratum"),
    ),
    Verdicts("tables/robustness_verdicts.csv", ("variant", "claim", "stratum")),
    Outcomes("data/comparison_episodes_before_learned.csv", ("agent", "criterion", "condition")),
    Outcomes("data/robustness_learned.csv.gz", ("variant", "arm", "criterion", "condition")),
    Estimates(
        "tables/comparison_aggregates.csv",
        ("statistic", "measure", "agent", "condition", "claim", "stratum", "a", "b"),
        "estimate",
        "low",
        "high",
    ),
    *(
        Estimates(f"tables/{name}.csv", keys, "last_mean", "last_low", "last_high")
        for name, keys in (
            ("reinforce_final", ("condition", "metric")),
            ("nac_final", ("condition", "metric")),
            ("reinforce_sensitivity_learning_rate", ("learning_rate", "condition", "metric")),
            ("nac_batch_size", ("batch_size", "condition", "metric")),
            ("nac_update_rule", ("update", "condition", "metric")),
        )
    ),
)
"""What must reproduce of the statistical tier's files (all others: values counted)."""


def _keyed(table: pd.DataFrame, keys: tuple[str, ...]) -> dict[tuple, pd.Series]:
    return {
        tuple("" if pd.isna(v) else v for v in row[list(keys)]): row for _, row in table.iterrows()
    }


def _verdict_drifts(rule: Verdicts, committed: pd.DataFrame, fresh: pd.DataFrame):
    old, new = _keyed(committed, rule.keys), _keyed(fresh, rule.keys)
    for key in old:
        before = old[key][rule.column]
        after = new[key][rule.column] if key in new else "<absent>"
        yield (
            f"verdict {dict(zip(rule.keys, key, strict=True))}",
            before == after,
            before,
            after,
            "every claim's verdict must reproduce",
        )


def _wilson(learned: pd.Series) -> tuple[float, float]:
    from scipy import stats

    ci = stats.binomtest(int(learned.sum()), len(learned)).proportion_ci(CONFIDENCE, "wilson")
    return ci.low, ci.high


def _outcome_drifts(rule: Outcomes, committed: pd.DataFrame, fresh: pd.DataFrame):
    from ..metrics.stats import median_ci

    fresh_groups = dict(tuple(fresh.groupby(list(rule.groups), dropna=False)))
    for key, old in committed.groupby(list(rule.groups), dropna=False):
        where = f"{dict(zip(rule.groups, key, strict=True))}"
        new = fresh_groups.get(key)
        seeds = sorted(old[rule.seed]), None if new is None else sorted(new[rule.seed])
        yield f"{where} seeds", seeds[0] == seeds[1], seeds[0], seeds[1], "the same learners"
        if new is None or seeds[0] != seeds[1]:
            continue
        low, high = _wilson(old[rule.learned].astype(bool))
        share = float(new[rule.learned].astype(bool).mean())
        yield (
            f"{where} share learned",
            low - 1e-12 <= share <= high + 1e-12,
            f"{old[rule.learned].astype(bool).mean():.3f} (Wilson {CONFIDENCE:.0%} "
            f"[{low:.3f}, {high:.3f}])",
            round(share, 3),
            "share learned within the committed share's interval",
        )
        for column in rule.medians:
            values = old[column].dropna().to_numpy(float)
            if len(values) == 0:
                continue
            median, low, high = median_ci(values, confidence=CONFIDENCE, n_resamples=2000)
            fresh_median = float(new[column].dropna().median())
            yield (
                f"{where} median {column}",
                low - 1e-9 * abs(low) <= fresh_median <= high + 1e-9 * abs(high),
                f"{median:.6g} (bootstrap {CONFIDENCE:.0%} [{low:.6g}, {high:.6g}])",
                fresh_median,
                "median within the committed median's interval",
            )


def _estimate_drifts(rule: Estimates, committed: pd.DataFrame, fresh: pd.DataFrame):
    old, new = _keyed(committed, rule.keys), _keyed(fresh, rule.keys)
    for key, row in old.items():
        where = f"{rule.estimate} {dict(zip(rule.keys, key, strict=True))}"
        estimate = new[key][rule.estimate] if key in new else math.nan
        low, high = row[rule.low], row[rule.high]
        if pd.isna(low) or pd.isna(high):
            ok = _close(float(row[rule.estimate]), float(estimate), TOLERANCES[-1])
        else:
            ok = low - 1e-9 * abs(low) <= estimate <= high + 1e-9 * abs(high)
        yield (
            where,
            ok,
            f"{row[rule.estimate]:.6g} in [{low:.6g}, {high:.6g}]",
            estimate,
            ("estimate within the committed confidence interval"),
        )


def conclusion_drifts(
    file: str, committed: pd.DataFrame, fresh: pd.DataFrame
) -> tuple[int, list[Drift]]:
    """How many conclusions of :data:`CONCLUSIONS` the file holds, and those that failed."""
    checks = {Verdicts: _verdict_drifts, Outcomes: _outcome_drifts, Estimates: _estimate_drifts}
    checked, failed = 0, []
    for rule in CONCLUSIONS:
        if not fnmatch(file, getattr(rule, "file", None) or getattr(rule, "files", "")):
            continue
        for where, ok, before, after, reason in checks[type(rule)](rule, committed, fresh):
            checked += 1
            if not ok:
                failed.append(Drift(file, where, before, after, reason))
    return checked, failed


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
            f"{len(self.statistical)} of {self.conclusions} conclusions failed; "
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
        if relative.endswith(".json"):
            drifts = compare_json(relative, json.loads(blob), json.loads(fresh_path.read_text()))
        else:
            compression = "gzip" if relative.endswith(".gz") else None
            committed = pd.read_csv(io.BytesIO(blob), compression=compression)
            fresh = pd.read_csv(fresh_path, compression=compression)
            drifts = compare_tables(relative, committed, fresh)
        if tier == EXACT:
            report.exact += drifts
            continue
        report.differences[relative], structural = _values_differing(drifts)
        report.statistical += structural
        if committed is not None and not structural:
            checked, failed = conclusion_drifts(relative, committed, fresh)
            report.conclusions += checked
            report.statistical += failed
    return report


def check_results(
    results_dir: Path | None = None, ref: str = "HEAD", repo: Path = REPO_ROOT
) -> list[Drift]:
    """Every failure of both tiers (:func:`check_report`)."""
    return check_report(results_dir, ref, repo).drifts
