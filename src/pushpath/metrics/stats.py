"""Statistics of the study's claims on 'episodes before learned': one family of tests per reading.

The claims (slides, "Episode Number before Learned"): NAC learns faster than REINFORCE;
visual-haptic rewards learn faster than visual-only; and, for the baselines a user would
pick instead, NAC faster than PPO and than CMA-ES. Each claim is a comparison of two groups
of learners' ``episodes_before_learned`` (one row per learner,
:func:`pushpath.metrics.learned.episodes_before_learned`) within each stratum (per reward
condition for agents, per agent for conditions). Strata are not pooled: an agent's two
conditions share seeds (pooling them would count each seed twice as if independent), and
agents have different budgets.

Censored runs (never learned within the budget):

1. **A common horizon.** Both groups are censored at ``horizon = min`` of their budgets
   (REINFORCE has 2000 episodes, the others 1000): a run that learned after the horizon
   counts as censored at it (:func:`censor_at`). Otherwise the agent with the larger budget
   would lose ties by construction.
2. **The tests use the censoring.** Agents (different learners, unpaired): the **log-rank
   test** (:func:`~pushpath.metrics.survival.log_rank`, right-censored) is the primary
   test; Mann-Whitney U with censored runs at the horizon (tied with the slowest) and the
   rank-biserial r are secondary columns. Conditions (same seeds, paired): the exact
   **sign test** of :mod:`pushpath.metrics.paired` (learned beats censored, both censored
   is a tie and dropped).
3. **Medians**: censored runs enter at the horizon. Every censoring is at the common
   horizon, so this sample median is the Kaplan-Meier median whenever more than half the
   group learned; otherwise it is a lower bound, flagged ``median_censored_*``. Medians
   have percentile-bootstrap CIs (:func:`scipy.stats.bootstrap`, seeded); the median
   difference is ``median(a) - median(b)`` with independent resampling (unpaired) or the
   median of the per-seed differences with seeds resampled jointly (paired).
4. **Holm correction** (:func:`holm`) across the family: every claim test of one criterion
   reading (all claims x strata of one ``criterion`` value of the learned table).

Verdict per claim and stratum (:func:`verdict`), the words of issue 20: ``not testable`` when
either group learned in under half its runs (no test is run: its p is NaN and it is not in
the Holm family; the reason names the group, ``'reinforce [condition=visual] never
learns'``); else ``supported`` when the Holm-adjusted p of the primary test is below alpha in
the claimed direction, ``not reproduced`` when it is below alpha the other way,
``inconclusive`` otherwise.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats

from .bootstrap import CONFIDENCE, N_RESAMPLES, percentile_ci
from .paired import pair_by_seed, paired_median_difference_ci, sign_test
from .survival import censor_at, log_rank

ALPHA = 0.05


@dataclass(frozen=True)
class Claim:
    """``a`` is faster than ``b``: groups by ``column``, compared per ``stratum_by`` value."""

    name: str
    column: str  # 'agent' or 'condition'
    faster: str  # group a
    slower: str  # group b
    stratum_by: str  # the other column: one comparison per value

    @property
    def paired(self) -> bool:
        """Conditions are compared within an agent, whose two conditions share seeds and
        noise: paired; agents are different learners: unpaired."""
        return self.column == "condition"


CLAIMS = (
    Claim("NAC faster than REINFORCE", "agent", "nac", "reinforce", "condition"),
    Claim("visual-haptic faster than visual-only", "condition", "visual_haptic", "visual", "agent"),
)
"""The study's two claims."""
BASELINE_CLAIMS = (
    Claim("NAC faster than PPO", "agent", "nac", "ppo", "condition"),
    Claim("NAC faster than CMA-ES", "agent", "nac", "cmaes", "condition"),
)
"""NAC against the baselines a user would pick instead (issue 11)."""
ALL_CLAIMS = (*CLAIMS, *BASELINE_CLAIMS)
"""One reading's family of claims (claims whose groups are absent are skipped)."""


def median_ci(
    values: np.ndarray,
    confidence: float = CONFIDENCE,
    n_resamples: int = N_RESAMPLES,
    seed: int = 0,
) -> tuple[float, float, float]:
    """Median and its percentile-bootstrap CI (seeded). Constant data: a zero-width CI."""
    return percentile_ci((values,), np.median, False, confidence, n_resamples, seed)


def _median_difference(x, y, axis):
    return np.median(x, axis=axis) - np.median(y, axis=axis)


def median_difference_ci(
    a: np.ndarray,
    b: np.ndarray,
    confidence: float = CONFIDENCE,
    n_resamples: int = N_RESAMPLES,
    seed: int = 0,
) -> tuple[float, float, float]:
    """``median(a) - median(b)`` and its percentile-bootstrap CI (independent resampling)."""
    return percentile_ci((a, b), _median_difference, False, confidence, n_resamples, seed)


def mann_whitney(a: np.ndarray, b: np.ndarray) -> dict[str, float]:
    """U of ``a``, two-sided p, one-sided p (``a`` smaller), rank-biserial r (+: a faster)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if np.all(np.concatenate([a, b]) == a[0]):  # all tied: no evidence either way
        u = 0.5 * len(a) * len(b)
        return {"u": u, "p_two_sided": 1.0, "p_one_sided": 1.0, "rank_biserial": 0.0}
    two = stats.mannwhitneyu(a, b, alternative="two-sided")
    one = stats.mannwhitneyu(a, b, alternative="less")
    u = float(two.statistic)
    return {
        "u": u,
        "p_two_sided": float(two.pvalue),
        "p_one_sided": float(one.pvalue),
        "rank_biserial": 1.0 - 2.0 * u / (len(a) * len(b)),
    }


def holm(p_values: Sequence[float]) -> np.ndarray:
    """Holm's step-down adjusted p-values (same order as given; NaN stays NaN, not counted).

    With the ``m`` finite p sorted ascending, ``p_(i)`` becomes
    ``max_{j <= i} min(1, (m - j + 1) p_(j))``; rejecting where adjusted p < alpha controls
    the family-wise error rate at alpha.
    """
    p = np.asarray(p_values, float)
    adjusted = np.full_like(p, np.nan)
    finite = np.flatnonzero(~np.isnan(p))
    order = finite[np.argsort(p[finite], kind="stable")]
    m = len(order)
    scaled = np.minimum(1.0, (m - np.arange(m)) * p[order])
    adjusted[order] = np.maximum.accumulate(scaled)
    return adjusted


def _groups(a: pd.DataFrame, b: pd.DataFrame):
    """Episodes and learned flags of both groups, censored at their common horizon."""
    horizon = int(min(a["budget"].min(), b["budget"].min()))
    a, b = censor_at(a, horizon), censor_at(b, horizon)
    ea, eb = (g["episodes_before_learned"].to_numpy(float) for g in (a, b))
    la, lb = (g["learned"].to_numpy(bool) for g in (a, b))
    return horizon, ea, la, eb, lb


def _medians(ea, la, eb, lb, confidence, n_resamples, seed) -> dict:
    median_a, low_a, high_a = median_ci(ea, confidence, n_resamples, seed)
    median_b, low_b, high_b = median_ci(eb, confidence, n_resamples, seed + 1)
    return {
        "n_a": len(ea),
        "n_b": len(eb),
        "learned_a": float(la.mean()),
        "learned_b": float(lb.mean()),
        "median_a": median_a,
        "ci_low_a": low_a,
        "ci_high_a": high_a,
        "median_censored_a": bool(la.mean() <= 0.5),  # half or fewer learned: a lower bound
        "median_b": median_b,
        "ci_low_b": low_b,
        "ci_high_b": high_b,
        "median_censored_b": bool(lb.mean() <= 0.5),
    }


def compare(
    a: pd.DataFrame,
    b: pd.DataFrame,
    seed: int = 0,
    n_resamples: int = N_RESAMPLES,
    paired: bool = False,
    confidence: float = CONFIDENCE,
) -> dict:
    """The numbers of one comparison of learner rows ``a`` (claimed faster) and ``b``.

    Both are censored at their common horizon first. ``paired``: rows are matched by seed
    (:func:`~pushpath.metrics.paired.pair_by_seed`, unmatched seeds dropped) and tested with
    the sign test; else the log-rank test, with Mann-Whitney as secondary columns.
    Keys: paired, test, horizon, n_a, n_b, learned_*, median_*, ci_low_*, ci_high_*,
    median_censored_*, median_difference, difference_ci_low, difference_ci_high,
    statistic (the primary test's, > 0 when ``a`` is faster: log-rank z, or
    wins_a - wins_b), p (two-sided), effect (rank-biserial r, or the sign effect; + when
    ``a`` is faster); unpaired also u, p_mann_whitney, rank_biserial; paired also
    n_pairs, wins_a, wins_b, ties.
    """
    if paired:
        a, b = pair_by_seed(a, b)
    horizon, ea, la, eb, lb = _groups(a, b)
    row = {"paired": paired, "horizon": horizon}
    row.update(_medians(ea, la, eb, lb, confidence, n_resamples, seed))
    if paired:
        difference = paired_median_difference_ci(ea, eb, confidence, n_resamples, seed)
        signs = sign_test(ea, la, eb, lb)
        tests = {
            "test": "sign test",
            "statistic": float(signs["wins_a"] - signs["wins_b"]),
            "p": signs["p"],
            "effect": signs["sign_effect"],
            **{key: signs[key] for key in ("n_pairs", "wins_a", "wins_b", "ties")},
        }
    else:
        difference = median_difference_ci(ea, eb, confidence, n_resamples, seed)
        z, p = log_rank(ea, la, eb, lb)
        ranks = mann_whitney(ea, eb)
        tests = {
            "test": "log-rank",
            "statistic": z,
            "p": p,
            "effect": ranks["rank_biserial"],
            "u": ranks["u"],
            "p_mann_whitney": ranks["p_two_sided"],
            "rank_biserial": ranks["rank_biserial"],
        }
    row.update(
        dict(
            zip(
                ["median_difference", "difference_ci_low", "difference_ci_high"],
                difference,
                strict=True,
            )
        )
    )
    row.update(tests)
    return row


def claim_groups(results: pd.DataFrame, claims: Sequence[Claim]):
    """Each claim's comparisons: ``(claim, stratum, a_rows, b_rows)`` per value of its
    ``stratum_by`` (sorted; ``stratum`` e.g. ``'condition=visual'``) where both groups have rows."""
    for claim in claims:
        for value in sorted(results[claim.stratum_by].unique()):
            part = results[results[claim.stratum_by] == value]
            a = part[part[claim.column] == claim.faster]
            b = part[part[claim.column] == claim.slower]
            if not (a.empty or b.empty):
                yield claim, f"{claim.stratum_by}={value}", a, b


def claim_rows(
    results: pd.DataFrame,
    claims: Sequence[Claim] = ALL_CLAIMS,
    seed: int = 0,
    n_resamples: int = N_RESAMPLES,
    alpha: float = ALPHA,
    confidence: float = CONFIDENCE,
) -> list[dict]:
    """One dict per (criterion,) claim and stratum (each value of ``stratum_by`` with both
    groups present), Holm-corrected per criterion over the testable ones.

    ``results``: one row per learner (agent, condition, seed, episodes_before_learned,
    learned, budget; optionally ``criterion``: each value is its own family), e.g. of
    several agents concatenated. Keys: [criterion,] claim, stratum, a, b, the numbers of
    :func:`compare`, p_holm, ``verdict`` (a :class:`Verdict`) and reason.
    """
    readings = (
        list(results.groupby("criterion", sort=False))
        if "criterion" in results.columns
        else [(None, results)]
    )
    rows = []
    for criterion, reading in readings:
        family = []
        for claim, stratum, a, b in claim_groups(reading, claims):
            row = {} if criterion is None else {"criterion": criterion}
            row.update(claim=claim.name, stratum=stratum, a=claim.faster, b=claim.slower)
            row.update(compare(a, b, seed, n_resamples, claim.paired, confidence))
            if untestable(row, _names(row)):
                row["p"] = float("nan")  # no test: outside the Holm family
            family.append(row)
        rows += one_family(family, alpha)
    return rows


def one_family(rows: list[dict], alpha: float = ALPHA) -> list[dict]:
    """Comparison rows (:func:`claim_rows`', possibly of several calls) as one family:
    Holm over all their p (NaN: not tested), then each row's ``p_holm``, ``verdict`` and
    ``reason`` anew. Returns ``rows``, updated in place."""
    for row, adjusted in zip(rows, holm([row["p"] for row in rows]), strict=True):
        row["p_holm"] = float(adjusted)
        row["verdict"] = verdict(row, alpha)
        row["reason"] = row["verdict"].reason
    return rows


def _names(row) -> tuple[str, str]:
    """A comparison's two groups by name, with its stratum when it has one."""
    where = f" [{row['stratum']}]" if row.get("stratum") else ""
    return f"{row['a']}{where}", f"{row['b']}{where}"


def claim_family(
    results: pd.DataFrame, claims: Sequence[Claim] = ALL_CLAIMS, **options
) -> pd.DataFrame:
    """:func:`claim_rows` (``options``: its seed, n_resamples, alpha, confidence) as a table,
    the verdict as its outcome (one of :data:`VERDICTS`) beside its
    reason. Columns: [criterion,] claim, stratum, a, b, paired, test, n_a, n_b, horizon,
    learned_a/b, median_a/b with ci_low/ci_high and median_censored, median_difference with
    its CI, statistic, p, p_holm, verdict, reason, effect, then the secondary columns."""
    return outcome_table(claim_rows(results, claims, **options))


def outcome_table(rows: list[dict]) -> pd.DataFrame:
    """Comparison rows (:func:`claim_rows`', :func:`one_family`'s) as :func:`claim_family`'s
    table: the verdict as its outcome, beside its reason."""
    return _table(rows, lambda v: v.outcome)


def comparison_table(
    results: pd.DataFrame, claims: Sequence[Claim] = ALL_CLAIMS, **options
) -> pd.DataFrame:
    """:func:`claim_family`'s table with the verdict rendered with its numbers
    (:meth:`Verdict.text`), as the notebook shows it."""
    return text_table(claim_rows(results, claims, **options))


def text_table(rows: list[dict]) -> pd.DataFrame:
    """Comparison rows as :func:`comparison_table`'s table: the verdict with its numbers."""
    return _table(rows, Verdict.text)


COLUMNS = [
    *["criterion", "claim", "stratum", "a", "b", "paired", "test", "n_a", "n_b", "horizon"],
    *["learned_a", "learned_b", "median_a", "ci_low_a", "ci_high_a", "median_censored_a"],
    *["median_b", "ci_low_b", "ci_high_b", "median_censored_b"],
    *["median_difference", "difference_ci_low", "difference_ci_high"],
    *["statistic", "p", "p_holm", "verdict", "reason", "effect"],
    *["u", "p_mann_whitney", "rank_biserial", "n_pairs", "wins_a", "wins_b", "ties"],
]
"""The claim table's columns in order (secondary last; a table has those its rows have)."""


def _table(rows: list[dict], render) -> pd.DataFrame:
    table = pd.DataFrame([{**row, "verdict": render(row["verdict"])} for row in rows])
    counts = {c: "Int64" for c in ("n_pairs", "wins_a", "wins_b", "ties") if c in table.columns}
    return table[[c for c in COLUMNS if c in table.columns]].astype(counts)


SUPPORTED, NOT_REPRODUCED, INCONCLUSIVE = "supported", "not reproduced", "inconclusive"
NOT_TESTABLE = "not testable"
VERDICTS = (SUPPORTED, NOT_REPRODUCED, INCONCLUSIVE, NOT_TESTABLE)
"""Every verdict a claim test can have, in the order tables count them."""
MIN_SHARE_LEARNED = 0.5
"""A claim is tested only where both groups learned in at least this share of their runs."""


def untestable(numbers, names: tuple[str, str]) -> str:
    """'' when both groups of a comparison (``numbers``: :func:`compare`'s ``learned_a``,
    ``learned_b``) learned in at least :data:`MIN_SHARE_LEARNED` of their runs, else why the
    claim cannot be tested there, naming the group (``names``: a's and b's)."""
    for share, name in zip((numbers["learned_a"], numbers["learned_b"]), names, strict=True):
        if share == 0:
            return f"{name} never learns"
        if share < MIN_SHARE_LEARNED:
            return f"{name} learns in {share:.0%} of runs (under half)"
    return ""


@dataclass(frozen=True)
class Verdict:
    """The verdict on the claim 'a is faster than b', with the numbers it rests on.

    ``outcome``: one of :data:`VERDICTS`; ``reason``: for ``'not testable'``, which group
    learns too rarely (:func:`untestable`), for ``'inconclusive'`` ``'no significant
    difference'``, else empty. ``test`` is the primary test, ``p`` its two-sided p (NaN when
    not testable), ``p_holm`` Holm-adjusted across the family, ``effect`` the rank-biserial
    r or the sign effect (+: a faster). Text only for display: :meth:`label`, :meth:`text`.
    """

    claim: str
    outcome: str
    reason: str
    test: str
    p: float
    p_holm: float
    effect: float
    a: str
    b: str
    median_a: float
    median_b: float
    learned_a: float
    learned_b: float
    horizon: int

    def label(self) -> str:
        """The outcome in words, without the numbers: ``'supported'``, ``'not reproduced'``,
        ``'inconclusive: no significant difference'`` or e.g. ``'not testable: reinforce
        [condition=visual] never learns'``."""
        return f"{self.outcome}: {self.reason}" if self.reason else self.outcome

    def text(self) -> str:
        """The verdict with its numbers, as the tables show it."""
        shares = f"learned {self.learned_a:.0%} vs {self.learned_b:.0%}"
        if self.outcome == NOT_TESTABLE:
            return f"{self.label()} (within {self.horizon} episodes; {shares})"
        return (
            f"{self.label()} ({self.test} p={self.p:.3g}, Holm p={self.p_holm:.3g}, "
            f"{self.a} median {self.median_a:.0f} vs {self.b} median {self.median_b:.0f}, "
            f"effect {self.effect:+.2f}, {shares})"
        )


def verdict(row, alpha: float = ALPHA) -> Verdict:
    """The verdict on 'a is faster than b' from one comparison's numbers (a mapping with the
    keys of :func:`compare`, p_holm, a, b, and optionally stratum, which the reason names).

    - ``not testable``: a group learned in under half its runs (no test);
    - ``supported``: Holm p < alpha and the primary statistic says a is faster;
    - ``not reproduced``: Holm p < alpha and it says b is faster;
    - ``inconclusive``: Holm p >= alpha (reason ``no significant difference``).
    """
    reason = untestable(row, _names(row))
    if reason:
        outcome = NOT_TESTABLE
    elif row["p_holm"] < alpha and row["statistic"] != 0:
        outcome, reason = (SUPPORTED if row["statistic"] > 0 else NOT_REPRODUCED), ""
    else:
        outcome, reason = INCONCLUSIVE, "no significant difference"
    return Verdict(
        claim=row.get("claim", ""),
        outcome=outcome,
        reason=reason,
        test=row["test"],
        p=float(row["p"]),
        p_holm=float(row["p_holm"]),
        effect=float(row["effect"]),
        a=row["a"],
        b=row["b"],
        median_a=float(row["median_a"]),
        median_b=float(row["median_b"]),
        learned_a=float(row["learned_a"]),
        learned_b=float(row["learned_b"]),
        horizon=int(row["horizon"]),
    )
