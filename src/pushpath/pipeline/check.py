"""``pushpath check``: compare a fresh ``results/`` with the committed one, in two tiers.

*Exact* tier: the physics data, the simulator and every table that does not pass through
learning (steps 00-03, and the physics-only files of steps 06-07; :data:`TIERS`). Tables
(CSV) and metrics (JSON) are compared cell by cell: numbers within the tolerance of the
first matching rule of :data:`TOLERANCES`, all else exactly. Every drift is named.

*Statistical* tier: everything downstream of learning (steps 04-07). Learning amplifies
round-off into other per-seed trajectories, so on another CPU these files differ value by
value while the conclusions hold. There the check compares the conclusions
(:data:`CONCLUSIONS`) as two samples, committed learners against fresh: per agent and
condition the same seeds, the share learned (Fisher's exact test), episodes before learned
and final outcome (Mann-Whitney U), estimates against the committed ones (z tests from
both confidence intervals), Holm-corrected across the whole check at a family-wise
:data:`FAMILY_ALPHA`; every claim's verdict identical, and a sensitivity reading never
reversed. Values that differ are counted, not failed; a changed shape or key set fails.
"""

from __future__ import annotations

import io
import json
import math
import subprocess
from dataclasses import dataclass, field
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
    Tolerance(
        "*/rbfn_*",
        "*",
        1e-7,
        1e-10,
        "the RBFN fit: its ridge solves amplify round-off (another BLAS branch moved values "
        "by up to 1.8e-8 relative, 6e-12 absolute)",
    ),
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


FAMILY_ALPHA = 0.01
"""Family-wise error rate of the statistical tier's tests: a rerun on another CPU is close to
a rerun with other per-seed noise, so each conclusion is a two-sample test of committed
against fresh, and Holm's correction across every test of the check keeps the chance that a
faithful rerun fails anywhere at or below 1%."""


@dataclass(frozen=True)
class Verdicts:
    """Each claim's ``column`` (keyed by ``keys``) must be the committed one. A table of
    ``readings`` (the same claims under other thresholds) fails only on a reversal
    (supported against contradicted); a reading that moves to or from ``inconclusive``
    is reported, not failed: near a significance boundary a rerun's noise moves it."""

    file: str
    keys: tuple[str, ...]
    column: str = "verdict"
    readings: bool = False


@dataclass(frozen=True)
class Outcomes:
    """Per-learner outcomes: per group, the same seeds; the share ``learned`` tested with
    Fisher's exact test and each of ``values`` with a Mann-Whitney U test, committed
    learners against fresh (a run that never learned carries its budget: it ranks last)."""

    file: str
    groups: tuple[str, ...]
    seed: str = "seed"
    learned: str = "learned"
    values: tuple[str, ...] = ("episodes_before_learned", "final_outcome")


@dataclass(frozen=True)
class Estimates:
    """Each row's ``estimate`` against the committed one: a two-sided z test whose standard
    errors come from each row's ``[low, high]`` at ``level`` (rows keyed by ``keys``; where
    the bounds are NaN the estimate must equal the committed one to round-off)."""

    files: str
    keys: tuple[str, ...]
    estimate: str
    low: str
    high: str
    level: float = 0.95


@dataclass(frozen=True)
class VaryingRows:
    """A statistical file whose row count follows the data (``reason``): its columns and its
    set of ``keys`` must match; rows that differ are counted."""

    file: str
    keys: tuple[str, ...]
    reason: str


VARYING_ROWS: tuple[VaryingRows, ...] = (
    VaryingRows(
        "data/comparison_not_yet_learned.csv",
        ("criterion", "agent", "condition"),
        "Kaplan-Meier curves: one row per distinct event time",
    ),
)


CONCLUSIONS: tuple[Verdicts | Outcomes | Estimates, ...] = (
    Verdicts("tables/comparison_tests.csv", ("criterion", "claim", "stratum")),
    Verdicts(
        "tables/comparison_sensitivity.csv",
        ("criterion", "threshold", "window", "claim", "stratum"),
        readings=True,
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


@dataclass(frozen=True)
class Conclusion:
    """One conclusion of a statistical file: decided (``ok``) or a test's ``p`` (decided by
    Holm's correction across the check); ``moved``: a reading reported, not failed."""

    file: str
    where: str
    committed: object
    fresh: object
    reason: str
    ok: bool = True
    p: float | None = None
    moved: bool = False


def _keyed(table: pd.DataFrame, keys: tuple[str, ...]) -> dict[tuple, pd.Series]:
    return {
        tuple("" if pd.isna(v) else v for v in row[list(keys)]): row for _, row in table.iterrows()
    }


def _verdict_class(verdict: object) -> str:
    """``inconclusive: both medians censored`` -> ``inconclusive``."""
    return str(verdict).split(":")[0].strip()


def _verdict_conclusions(rule: Verdicts, file: str, committed, fresh):
    old, new = _keyed(committed, rule.keys), _keyed(fresh, rule.keys)
    for key in old:
        before = old[key][rule.column]
        after = new[key][rule.column] if key in new else "<absent>"
        where = f"verdict {dict(zip(rule.keys, key, strict=True))}"
        if not rule.readings or after == "<absent>":
            yield Conclusion(
                file,
                where,
                before,
                after,
                "every claim's verdict must reproduce",
                ok=before == after,
            )
            continue
        classes = {_verdict_class(before), _verdict_class(after)}
        reversed_ = classes == {"supported", "contradicted"}
        yield Conclusion(
            file,
            where,
            before,
            after,
            "a reading must not reverse" if reversed_ else "reading moved (not a failure)",
            ok=not reversed_,
            moved=not reversed_ and len(classes) == 2,
        )


def _same_values(a: np.ndarray, b: np.ndarray) -> bool:
    return len(a) == len(b) and bool(np.array_equal(np.sort(a), np.sort(b)))


def _outcome_conclusions(rule: Outcomes, file: str, committed, fresh):
    from scipy import stats

    fresh_groups = dict(tuple(fresh.groupby(list(rule.groups), dropna=False)))
    for key, old in committed.groupby(list(rule.groups), dropna=False):
        where = f"{dict(zip(rule.groups, key, strict=True))}"
        new = fresh_groups.get(key)
        seeds = sorted(old[rule.seed]), None if new is None else sorted(new[rule.seed])
        yield Conclusion(
            file, f"{where} seeds", *seeds, "the same learners", ok=seeds[0] == seeds[1]
        )
        if new is None or seeds[0] != seeds[1]:
            continue
        k_old, k_new = (int(t[rule.learned].astype(bool).sum()) for t in (old, new))
        n = len(old)
        p = (
            1.0
            if k_old == k_new
            else stats.fisher_exact([[k_old, n - k_old], [k_new, n - k_new]]).pvalue
        )
        yield Conclusion(
            file,
            f"{where} share learned",
            f"{k_old}/{n}",
            f"{k_new}/{n}",
            "Fisher's exact test",
            p=float(p),
        )
        for column in rule.values:
            a, b = (t[column].dropna().to_numpy(float) for t in (old, new))
            if len(a) == 0 and len(b) == 0:
                continue
            if _same_values(a, b):
                p = 1.0
            elif len(a) == 0 or len(b) == 0:
                p = 0.0  # values appeared or vanished
            else:
                p = stats.mannwhitneyu(a, b, alternative="two-sided").pvalue
            yield Conclusion(
                file,
                f"{where} {column}",
                f"median {np.median(a):.6g}" if len(a) else "none",
                f"median {np.median(b):.6g}" if len(b) else "none",
                "Mann-Whitney U test",
                p=float(p),
            )


def _with_interval(row: pd.Series, rule: Estimates) -> str:
    return f"{row[rule.estimate]:.6g} [{row[rule.low]:.6g}, {row[rule.high]:.6g}]"


def _estimate_conclusions(rule: Estimates, file: str, committed, fresh):
    from scipy import stats

    z_level = stats.norm.ppf(0.5 + rule.level / 2)
    old, new = _keyed(committed, rule.keys), _keyed(fresh, rule.keys)
    for key, row in old.items():
        where = f"{rule.estimate} {dict(zip(rule.keys, key, strict=True))}"
        before = _with_interval(row, rule)
        if key not in new:
            yield Conclusion(file, where, before, "<absent>", "every estimate must exist", ok=False)
            continue
        fresh_row = new[key]
        after = _with_interval(fresh_row, rule)
        bounds = [row[rule.low], row[rule.high], fresh_row[rule.low], fresh_row[rule.high]]
        difference = float(fresh_row[rule.estimate]) - float(row[rule.estimate])
        if any(pd.isna(b) for b in bounds):
            ok = _close(float(row[rule.estimate]), float(fresh_row[rule.estimate]), TOLERANCES[-1])
            yield Conclusion(file, where, before, after, "no interval: equal to round-off", ok=ok)
            continue
        se = math.hypot(
            *((float(hi) - float(lo)) / (2 * z_level) for lo, hi in (bounds[:2], bounds[2:]))
        )
        if _close(float(row[rule.estimate]), float(fresh_row[rule.estimate]), TOLERANCES[-1]):
            p = 1.0  # round-off: no evidence, even where both intervals have zero width
        else:
            p = 0.0 if se == 0 else float(2 * stats.norm.sf(abs(difference) / se))
        yield Conclusion(file, where, before, after, "z test from both intervals", p=p)


def conclusions_of(file: str, committed: pd.DataFrame, fresh: pd.DataFrame) -> list[Conclusion]:
    """The conclusions of :data:`CONCLUSIONS` that ``file`` holds (tests not yet decided)."""
    checks = {
        Verdicts: _verdict_conclusions,
        Outcomes: _outcome_conclusions,
        Estimates: _estimate_conclusions,
    }
    return [
        conclusion
        for rule in CONCLUSIONS
        if fnmatch(file, getattr(rule, "file", None) or getattr(rule, "files", ""))
        for conclusion in checks[type(rule)](rule, file, committed, fresh)
    ]


def decide(conclusions: list[Conclusion], alpha: float = FAMILY_ALPHA) -> list[Drift]:
    """The failed conclusions: decided ones that failed, and tests whose Holm-adjusted p
    (across every test in ``conclusions``) is below ``alpha``."""
    from ..metrics.stats import holm

    tests = [c for c in conclusions if c.p is not None]
    adjusted = dict(zip(map(id, tests), holm([c.p for c in tests]), strict=True))
    failed = []
    for c in conclusions:
        if c.p is None:
            if not c.ok:
                failed.append(Drift(c.file, c.where, c.committed, c.fresh, c.reason))
        elif adjusted[id(c)] < alpha:
            reason = f"{c.reason}: p={c.p:.2g}, Holm p={adjusted[id(c)]:.2g} < {alpha:g}"
            failed.append(Drift(c.file, c.where, c.committed, c.fresh, reason))
    return failed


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


def compare_varying_rows(
    rule: VaryingRows, committed: pd.DataFrame, fresh: pd.DataFrame
) -> tuple[int, list[Drift]]:
    """Rows of ``fresh`` not in ``committed`` and back (counted), and a structural drift when
    the columns or the key sets differ."""
    keys = [
        sorted(set(map(tuple, t[list(rule.keys)].astype(str).to_numpy())))
        for t in (committed, fresh)
    ]
    if list(committed.columns) != list(fresh.columns) or keys[0] != keys[1]:
        where = "shape" if list(committed.columns) != list(fresh.columns) else "key sets"
        return 0, [Drift(rule.file, where, keys[0], keys[1], f"{where} must match ({rule.reason})")]
    rows = [pd.util.hash_pandas_object(t, index=False).value_counts() for t in (committed, fresh)]
    counts = rows[0].sub(rows[1], fill_value=0).abs()
    return int(counts.sum()), []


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
