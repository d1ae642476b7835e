"""Statistics of the study's two claims on 'episodes before learned'.

The claims (slides, "Episode Number before Learned"): NAC learns faster than
REINFORCE; visual-haptic rewards learn faster than visual-only. Each is a
comparison of two groups of learners' ``episodes_before_learned`` (one row per
learner, :func:`pushpath.metrics.learned.episodes_before_learned`), within each
stratum (per reward condition, resp. per agent) and pooled.

Censored runs (never learned within the budget):

1. **A common horizon.** Both groups are censored at ``horizon = min`` of their
   budgets (REINFORCE has 2000 episodes, eNAC 1000): a run that learned after
   the horizon counts as censored at it. Otherwise the agent with the smaller
   budget would win ties by construction.
2. **Censored = the horizon** in the medians and in the Mann-Whitney U test: a
   censored run ranks at (tied with) the slowest possible value. This is
   conservative for "faster" (a censored run's true time is at least the
   horizon) and makes the medians lower bounds when a group's median is
   censored; the table flags that (``median_censored_*``).
3. The **fraction learned** per group is reported, and the **log-rank test**
   (``scipy.stats.logrank``, right-censored at the horizon), which uses the
   censoring properly, as a second test.

Per comparison: medians with percentile-bootstrap 95% CIs
(``scipy.stats.bootstrap``, seeded), a bootstrap CI of the median difference,
Mann-Whitney U (``scipy.stats.mannwhitneyu``, two-sided; one-sided p for the
claimed direction too) and the rank-biserial correlation
``r = 1 - 2 U_a / (n_a n_b)`` with ``U_a`` the U of the claimed-faster group
``a`` (pairs with ``a > b``, ties half): ``r = P(a < b) - P(a > b)``, positive
when ``a`` is faster, in [-1, 1].
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats

ALPHA = 0.05


@dataclass(frozen=True)
class Claim:
    """``a`` is faster than ``b``: groups by ``column``, compared per ``stratum_by`` value."""

    name: str
    column: str  # 'agent' or 'condition'
    faster: str  # group a
    slower: str  # group b
    stratum_by: str  # the other column: one comparison per value, and one pooled ('all')


CLAIMS = (
    Claim("NAC faster than REINFORCE", "agent", "nac", "reinforce", "condition"),
    Claim("visual-haptic faster than visual-only", "condition", "visual_haptic", "visual", "agent"),
)


def censor_at(results: pd.DataFrame, horizon: int) -> pd.DataFrame:
    """Results re-censored at a common ``horizon``: episodes ``min(e, horizon)``."""
    out = results.copy()
    late = out["episodes_before_learned"] > horizon
    out["learned"] = out["learned"].astype(bool) & ~late
    out["episodes_before_learned"] = out["episodes_before_learned"].clip(upper=horizon)
    return out


def median_ci(
    values: np.ndarray, confidence: float = 0.95, n_resamples: int = 9999, seed: int = 0
) -> tuple[float, float, float]:
    """Median and its percentile-bootstrap CI (seeded). Degenerate data: a zero-width CI."""
    values = np.asarray(values, dtype=float)
    median = float(np.median(values))
    if len(values) < 2 or np.all(values == values[0]):
        return median, median, median
    result = stats.bootstrap(
        (values,),
        np.median,
        confidence_level=confidence,
        n_resamples=n_resamples,
        method="percentile",
        rng=np.random.default_rng(seed),
    )
    return median, float(result.confidence_interval.low), float(result.confidence_interval.high)


def median_difference_ci(
    a: np.ndarray, b: np.ndarray, confidence: float = 0.95, n_resamples: int = 9999, seed: int = 0
) -> tuple[float, float, float]:
    """``median(a) - median(b)`` and its percentile-bootstrap CI (independent resampling)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    difference = float(np.median(a) - np.median(b))
    if len(a) < 2 or len(b) < 2 or np.all(np.concatenate([a, b]) == a[0]):
        return difference, difference, difference

    def statistic(x, y, axis):
        return np.median(x, axis=axis) - np.median(y, axis=axis)

    result = stats.bootstrap(
        (a, b),
        statistic,
        confidence_level=confidence,
        n_resamples=n_resamples,
        method="percentile",
        vectorized=True,
        rng=np.random.default_rng(seed),
    )
    return difference, float(result.confidence_interval.low), float(result.confidence_interval.high)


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


def log_rank(a: np.ndarray, learned_a: np.ndarray, b: np.ndarray, learned_b: np.ndarray) -> float:
    """Two-sided log-rank p of episodes-to-learned, right-censored where not learned (NaN: no
    event in either group)."""
    learned_a, learned_b = np.asarray(learned_a, bool), np.asarray(learned_b, bool)
    if not (learned_a.any() or learned_b.any()):
        return float("nan")

    def censored(values, learned):
        values = np.asarray(values, float)
        return stats.CensoredData(uncensored=values[learned], right=values[~learned])

    result = stats.logrank(censored(a, learned_a), censored(b, learned_b))
    return float(result.pvalue)


def compare(
    a: pd.DataFrame, b: pd.DataFrame, seed: int = 0, n_resamples: int = 9999
) -> dict[str, float]:
    """The numbers of one comparison of result rows ``a`` (claimed faster) and ``b``.

    Both are censored at their common horizon first (module docstring).
    """
    horizon = int(min(a["budget"].min(), b["budget"].min()))
    a, b = censor_at(a, horizon), censor_at(b, horizon)
    ea, eb = (
        a["episodes_before_learned"].to_numpy(float),
        b["episodes_before_learned"].to_numpy(float),
    )
    la, lb = a["learned"].to_numpy(bool), b["learned"].to_numpy(bool)
    median_a, low_a, high_a = median_ci(ea, n_resamples=n_resamples, seed=seed)
    median_b, low_b, high_b = median_ci(eb, n_resamples=n_resamples, seed=seed + 1)
    diff, diff_low, diff_high = median_difference_ci(ea, eb, n_resamples=n_resamples, seed=seed)
    return {
        "n_a": len(a),
        "n_b": len(b),
        "horizon": horizon,
        "learned_a": float(la.mean()),
        "learned_b": float(lb.mean()),
        "median_a": median_a,
        "ci_low_a": low_a,
        "ci_high_a": high_a,
        "median_censored_a": bool(la.mean() <= 0.5),  # half or fewer: a lower bound
        "median_b": median_b,
        "ci_low_b": low_b,
        "ci_high_b": high_b,
        "median_censored_b": bool(lb.mean() <= 0.5),
        "median_difference": diff,
        "difference_ci_low": diff_low,
        "difference_ci_high": diff_high,
        **mann_whitney(ea, eb),
        "p_logrank": log_rank(ea, la, eb, lb),
    }


def claim_rows(
    results: pd.DataFrame,
    claims: Sequence[Claim] = CLAIMS,
    seed: int = 0,
    n_resamples: int = 9999,
    alpha: float = ALPHA,
) -> list[dict]:
    """One dict per claim and stratum (each value of ``stratum_by``, then 'all').

    ``results``: one row per learner (agent, condition, seed,
    episodes_before_learned, learned, budget), e.g. of several agents concatenated.
    Keys: claim, stratum, a, b, the numbers of :func:`compare`, and ``verdict``, a
    :class:`Verdict`.
    """
    rows = []
    for claim in claims:
        strata = [
            (f"{claim.stratum_by}={value}", results[claim.stratum_by] == value)
            for value in sorted(results[claim.stratum_by].unique())
        ]
        strata.append(("all", pd.Series(True, index=results.index)))
        for stratum, mask in strata:
            part = results[mask]
            a = part[part[claim.column] == claim.faster]
            b = part[part[claim.column] == claim.slower]
            if a.empty or b.empty:
                continue
            row = {"claim": claim.name, "stratum": stratum, "a": claim.faster, "b": claim.slower}
            row.update(compare(a, b, seed=seed, n_resamples=n_resamples))
            row["verdict"] = verdict(row, alpha)
            rows.append(row)
    return rows


def comparison_table(results: pd.DataFrame, claims: Sequence[Claim] = CLAIMS, **options):
    """:func:`claim_rows` (``options``: its ``seed``, ``n_resamples``, ``alpha``) as a
    table, the verdict rendered as text (:meth:`Verdict.text`).

    Columns: claim, stratum, a, b, the numbers of :func:`compare`, verdict.
    """
    rows = claim_rows(results, claims, **options)
    return pd.DataFrame([{**row, "verdict": row["verdict"].text()} for row in rows])


SUPPORTED, NOT_SUPPORTED, INCONCLUSIVE = "supported", "not supported", "inconclusive"


@dataclass(frozen=True)
class Verdict:
    """The verdict on the claim 'a is faster than b', with the numbers it rests on.

    ``outcome``: ``'supported'``, ``'not supported'`` or ``'inconclusive'``; ``reason``
    says why when it is not plain support (``'the opposite is significant'``, ``'no
    significant difference'``, ``'no run learned'``, ``'both medians censored'``);
    ``statistic`` is Mann-Whitney's U of ``a``, ``p`` its two-sided p, ``effect`` the
    rank-biserial r (+: a faster). Text only for display: :meth:`label`, :meth:`text`.
    """

    claim: str
    outcome: str
    reason: str
    statistic: float
    p: float
    effect: float
    a: str
    b: str
    median_a: float
    median_b: float
    learned_a: float
    learned_b: float
    horizon: int

    def label(self) -> str:
        """The outcome in words, without the numbers: e.g. ``'not supported: no significant
        difference'`` (inconclusive verdicts give their reason with the numbers)."""
        if self.outcome == NOT_SUPPORTED:
            return f"{self.outcome}: {self.reason}"
        return self.outcome

    def text(self) -> str:
        """The verdict with its numbers, as the tables show it."""
        numbers = (
            f"p={self.p:.3g}, {self.a} median {self.median_a:.0f} vs "
            f"{self.b} median {self.median_b:.0f}, r={self.effect:+.2f}, "
            f"learned {self.learned_a:.0%} vs {self.learned_b:.0%}"
        )
        if self.reason == "no run learned":
            return f"{self.outcome} (no run learned in either group within {self.horizon} episodes)"
        if self.reason == "both medians censored":
            return f"{self.outcome} (both medians censored at {self.horizon}: {numbers})"
        return f"{self.label()} ({numbers})"


def verdict(row, alpha: float = ALPHA) -> Verdict:
    """The verdict on 'a is faster than b' from one comparison's numbers (a mapping).

    - ``inconclusive``: no run learned in either group, or both medians censored
      (fewer than half learned in each group: the test mostly compares ties at the horizon);
    - ``supported``: two-sided Mann-Whitney p < alpha and r > 0 (a needs fewer episodes);
    - ``not supported``: p >= alpha (no significant difference), or significant the
      other way (said so).
    """
    if row["learned_a"] == 0 and row["learned_b"] == 0:
        outcome, reason = INCONCLUSIVE, "no run learned"
    elif row["median_censored_a"] and row["median_censored_b"]:
        outcome, reason = INCONCLUSIVE, "both medians censored"
    elif row["p_two_sided"] < alpha and row["rank_biserial"] > 0:
        outcome, reason = SUPPORTED, ""
    elif row["p_two_sided"] < alpha:
        outcome, reason = NOT_SUPPORTED, "the opposite is significant"
    else:
        outcome, reason = NOT_SUPPORTED, "no significant difference"
    return Verdict(
        claim=row.get("claim", ""),
        outcome=outcome,
        reason=reason,
        statistic=float(row["u"]),
        p=float(row["p_two_sided"]),
        effect=float(row["rank_biserial"]),
        a=row["a"],
        b=row["b"],
        median_a=float(row["median_a"]),
        median_b=float(row["median_b"]),
        learned_a=float(row["learned_a"]),
        learned_b=float(row["learned_b"]),
        horizon=int(row["horizon"]),
    )


def claim_verdicts(table: pd.DataFrame) -> dict[str, str]:
    """The headline verdict of each claim: its pooled ('all') comparison."""
    pooled = table[table["stratum"] == "all"]
    return dict(zip(pooled["claim"], pooled["verdict"], strict=True))
