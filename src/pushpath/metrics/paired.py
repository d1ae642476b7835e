"""Paired comparison of an agent's two reward conditions: the same seeds, the same noise.

Learner ``i`` of condition ``a`` and learner ``i`` of condition ``b`` share their seed (their
initial parameters and every noise draw), so they are compared as a pair. Both are censored
at the pair's common horizon first (:func:`pushpath.metrics.survival.censor_at`); then the
**order** of a pair is known or it is a tie:

- both learned: the one with fewer episodes before learned is faster; equal: a tie;
- one learned, the other censored: the learned one is faster (it learned within the horizon,
  the other did not);
- both censored: a tie (nothing is known about their order).

**Sign test**: under "neither condition is faster", each pair with a known order is ``a``
faster with probability 1/2; the exact two-sided binomial test (:func:`scipy.stats.binomtest`)
of ``wins_a`` among ``wins_a + wins_b``, ties dropped (p = 1 when no pair has an order).

**Median difference**: the median over seeds of the paired differences ``e_a - e_b``
(censored runs at the horizon, so a difference involving a censored run is a bound, and a
pair censored in both is 0), with a percentile-bootstrap CI that resamples seeds jointly
(:func:`scipy.stats.bootstrap` with ``paired=True``).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats

from .bootstrap import CONFIDENCE, N_RESAMPLES, percentile_ci


def pair_by_seed(a: pd.DataFrame, b: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The rows of ``a`` and ``b`` whose seed is in both, in the same (sorted) seed order.

    A seed twice in one group is a ValueError: the rows are not one agent's learners.
    """
    for name, group in (("a", a), ("b", b)):
        if group["seed"].duplicated().any():
            raise ValueError(f"group {name} has a seed more than once: pairs need one learner each")
    common = sorted(set(a["seed"]) & set(b["seed"]))
    return a.set_index("seed").loc[common].reset_index(), b.set_index("seed").loc[
        common
    ].reset_index()


def pair_order(
    a: np.ndarray, learned_a: np.ndarray, b: np.ndarray, learned_b: np.ndarray
) -> np.ndarray:
    """Per pair: +1 when ``a`` is faster, -1 when ``b`` is, 0 for a tie (module docstring).

    Inputs aligned by seed and censored at the common horizon (a censored run's value is the
    horizon, so "learned beats censored" is the value comparison with the learned flag first).
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    learned_a, learned_b = np.asarray(learned_a, bool), np.asarray(learned_b, bool)
    both = learned_a & learned_b
    return np.where(
        both,
        np.sign(b - a),
        learned_a.astype(int) - learned_b.astype(int),  # one learned: it wins; none: 0
    ).astype(int)


def sign_test(
    a: np.ndarray, learned_a: np.ndarray, b: np.ndarray, learned_b: np.ndarray
) -> dict[str, float]:
    """Exact sign test of "a faster than b" over pairs with a known order (ties dropped).

    Returns n_pairs, wins_a, wins_b, ties, p (two-sided; 1 when no pair has an order),
    and sign_effect = (wins_a - wins_b) / n_pairs in [-1, 1] (+: a faster).
    """
    order = pair_order(a, learned_a, b, learned_b)
    wins_a, wins_b = int((order > 0).sum()), int((order < 0).sum())
    informative = wins_a + wins_b
    p = float(stats.binomtest(wins_a, informative, 0.5).pvalue) if informative else 1.0
    return {
        "n_pairs": len(order),
        "wins_a": wins_a,
        "wins_b": wins_b,
        "ties": len(order) - informative,
        "p": p,
        "sign_effect": (wins_a - wins_b) / len(order) if len(order) else 0.0,
    }


def _median_of_differences(x, y, axis):
    return np.median(x - y, axis=axis)


def paired_median_difference_ci(
    a: np.ndarray,
    b: np.ndarray,
    confidence: float = CONFIDENCE,
    n_resamples: int = N_RESAMPLES,
    seed: int = 0,
) -> tuple[float, float, float]:
    """``median(a - b)`` over pairs and its percentile-bootstrap CI, seeds resampled jointly
    (``paired=True``). Constant differences: a zero-width CI."""
    return percentile_ci((a, b), _median_of_differences, True, confidence, n_resamples, seed)
