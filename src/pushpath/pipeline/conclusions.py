"""The statistical tier's conclusions (:data:`CONCLUSIONS`): committed learners against fresh
as two samples, decided together under Holm's correction (:func:`decide`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from fnmatch import fnmatch

import numpy as np
import pandas as pd

from ..metrics.stats import NOT_REPRODUCED, SUPPORTED
from .values import TOLERANCES, Drift, _close

FAMILY_ALPHA = 0.01
"""Family-wise error rate of the statistical tier's tests: a rerun on another CPU is close to
a rerun with other per-seed noise, so each conclusion is a two-sample test of committed
against fresh, and Holm's correction across every test of the check keeps the chance that a
faithful rerun fails anywhere at or below 1%."""


@dataclass(frozen=True)
class Verdicts:
    """Each claim's ``column`` (keyed by ``keys``) must be the committed one. A table of
    ``readings`` (the same claims under other thresholds) fails only on a reversal
    (supported against not reproduced); a reading that moves to or from ``inconclusive``
    or ``not testable`` is reported, not failed: near a significance boundary a rerun's
    noise moves it."""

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
    """``not testable: reinforce never learns`` -> ``not testable``."""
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
        reversed_ = classes == {SUPPORTED, NOT_REPRODUCED}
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
