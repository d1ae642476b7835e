"""Aggregate task outcomes as Agarwal et al. (2021) recommend: IQM and probability of improvement.

"Deep RL at the edge of the statistical precipice" (NeurIPS 2021) reports, over runs, the
**interquartile mean** (the mean of the middle 50% of runs, robust to outlying runs yet
using more of them than the median) and the **probability of improvement**
``P(X > Y) + 0.5 P(X = Y)`` of a run of one algorithm over a run of another, each with a
bootstrap CI. Their ``rliable`` package fails to import with the locked pandas 3; this is
the same with scipy: :func:`scipy.stats.trim_mean` (``proportiontocut = 0.25``) and
percentile :func:`scipy.stats.bootstrap` CIs, seeded.

The measures are per learner, in the normalised task outcome (0: the initial policy,
1: the offline optimum; higher is better): ``final_outcome`` (the last evaluation) and
``auc_outcome`` (the mean over the evaluation schedule: the area under the learning curve
per episode). They do not depend on the learned criterion. Probabilities of improvement
follow the claims (:mod:`pushpath.metrics.stats`): ``a`` the claimed-faster group; an
agent's two conditions share seeds, so their ``X``, ``Y`` are the pairs' (``P(X_i > Y_i)``
over seeds, seeds resampled jointly); different agents' are all pairs of runs
(Mann-Whitney's ``U / (n_x n_y)``, groups resampled independently).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from scipy import stats as sps

from .bootstrap import CONFIDENCE, N_RESAMPLES, percentile_ci
from .learned import KEYS
from .paired import pair_by_seed
from .stats import ALL_CLAIMS, Claim, claim_groups

MEASURES = ("final_outcome", "auc_outcome")


def iqm(values: np.ndarray, axis: int = -1) -> np.ndarray:
    """Interquartile mean along ``axis``: the mean after cutting 25% from each end."""
    return sps.trim_mean(values, 0.25, axis=axis)


def probability_of_improvement(
    x: np.ndarray, y: np.ndarray, paired: bool = False, axis: int = -1
) -> np.ndarray:
    """``P(X > Y) + 0.5 P(X = Y)`` along ``axis``: over the pairs ``(x_i, y_i)`` when
    ``paired``, else over all pairs ``(x_i, y_j)``. 1: every x above, 0: every x below."""
    x, y = np.moveaxis(np.asarray(x, float), axis, -1), np.moveaxis(np.asarray(y, float), axis, -1)
    if not paired:
        x, y = x[..., :, None], y[..., None, :]
    score = (x > y) + 0.5 * (x == y)
    return score.mean(axis=(-2, -1) if not paired else -1)


def iqm_ci(
    values: np.ndarray,
    confidence: float = CONFIDENCE,
    n_resamples: int = N_RESAMPLES,
    seed: int = 0,
) -> tuple[float, float, float]:
    """IQM of ``values`` and its percentile-bootstrap CI."""
    return percentile_ci((values,), iqm, False, confidence, n_resamples, seed)


def probability_of_improvement_ci(
    x: np.ndarray,
    y: np.ndarray,
    paired: bool = False,
    confidence: float = CONFIDENCE,
    n_resamples: int = N_RESAMPLES,
    seed: int = 0,
) -> tuple[float, float, float]:
    """:func:`probability_of_improvement` and its percentile-bootstrap CI (``paired``: the
    pairs resampled jointly; else each group independently)."""

    def statistic(a, b, axis):
        return probability_of_improvement(a, b, paired, axis)

    return percentile_ci((x, y), statistic, paired, confidence, n_resamples, seed)


def per_learner(learned: pd.DataFrame, measures: Sequence[str] = MEASURES) -> pd.DataFrame:
    """One row per learner (agent, condition, seed): the learned table has one per criterion,
    whose measures must agree (they are the task outcome's, not the criterion's)."""
    rows = learned.drop_duplicates([*KEYS, *measures])
    if rows.duplicated(KEYS).any():
        raise ValueError(f"a learner's {list(measures)} differ between criteria")
    return rows


def iqm_table(
    learned: pd.DataFrame,
    measures: Sequence[str] = MEASURES,
    seed: int = 0,
    n_resamples: int = N_RESAMPLES,
    confidence: float = CONFIDENCE,
) -> pd.DataFrame:
    """IQM with CI per agent, condition and measure: columns agent, condition, measure, n,
    estimate, low, high."""
    rows = []
    for (agent, condition), group in per_learner(learned, measures).groupby(["agent", "condition"]):
        for measure in measures:
            estimate, low, high = iqm_ci(group[measure], confidence, n_resamples, seed)
            rows.append(
                dict(agent=agent, condition=condition, measure=measure, n=len(group))
                | dict(estimate=estimate, low=low, high=high)
            )
    return pd.DataFrame(rows)


def improvement_table(
    learned: pd.DataFrame,
    claims: Sequence[Claim] = ALL_CLAIMS,
    measures: Sequence[str] = MEASURES,
    seed: int = 0,
    n_resamples: int = N_RESAMPLES,
    confidence: float = CONFIDENCE,
) -> pd.DataFrame:
    """Probability of improvement of the claimed-faster group ``a`` over ``b`` with CI, per
    claim, stratum and measure: columns claim, stratum, a, b, paired, measure, n_a, n_b,
    estimate, low, high (paired: the seeds in both groups)."""
    rows = []
    for claim, stratum, a, b in claim_groups(per_learner(learned, measures), claims):
        if claim.paired:
            a, b = pair_by_seed(a, b)
        for measure in measures:
            estimate, low, high = probability_of_improvement_ci(
                a[measure], b[measure], claim.paired, confidence, n_resamples, seed
            )
            rows.append(
                dict(claim=claim.name, stratum=stratum, a=claim.faster, b=claim.slower)
                | dict(paired=claim.paired, measure=measure, n_a=len(a), n_b=len(b))
                | dict(estimate=estimate, low=low, high=high)
            )
    return pd.DataFrame(rows)


def aggregate_table(
    learned: pd.DataFrame,
    claims: Sequence[Claim] = ALL_CLAIMS,
    seed: int = 0,
    n_resamples: int = N_RESAMPLES,
    confidence: float = CONFIDENCE,
    measures: Sequence[str] = MEASURES,
) -> pd.DataFrame:
    """The IQM rows (:func:`iqm_table`, ``statistic = 'IQM'``) then the probability-of-
    improvement rows (:func:`improvement_table`, ``statistic = 'P(a > b)'``) in one tidy
    table: statistic, measure, agent, condition, n (IQM rows), claim, stratum, a, b, paired,
    n_a, n_b (P rows), estimate, low, high."""
    options = dict(measures=measures, seed=seed, n_resamples=n_resamples, confidence=confidence)
    iqms = iqm_table(learned, **options).assign(statistic="IQM")
    improvements = improvement_table(learned, claims, **options).assign(statistic="P(a > b)")
    columns = ["statistic", "measure", "agent", "condition", "n", "claim", "stratum", "a", "b"]
    columns += ["paired", "n_a", "n_b", "estimate", "low", "high"]
    table = pd.concat([iqms, improvements], ignore_index=True).reindex(columns=columns)
    return table.astype({"n": "Int64", "n_a": "Int64", "n_b": "Int64"})
