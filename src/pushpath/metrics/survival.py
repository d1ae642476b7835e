"""Kaplan-Meier curves of "not yet learned", and the log-rank test, on 'episodes before learned'.

A learner is an event at ``episodes_before_learned`` when ``learned``, else right-censored
there (its budget, or a common horizon, :func:`pushpath.metrics.stats.censor_at`).
``S(e)`` = the probability that a learner has not yet learned after ``e`` training episodes:
the product-limit estimate ``prod_{t <= e} (1 - d_t / n_t)`` (``d_t`` learned at ``t`` of the
``n_t`` still at risk), by :func:`scipy.stats.ecdf` on :class:`scipy.stats.CensoredData`, with
its pointwise confidence band (Greenwood's variance; ``'log-log'`` by default, which stays
inside (0, 1)).
"""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
from scipy import stats

CURVE_COLUMNS = ["agent", "condition", "episode", "not_yet_learned", "low", "high"]
"""The tidy Kaplan-Meier frame (plus ``criterion`` when the learned table has one)."""


def censor_at(results: pd.DataFrame, horizon: int) -> pd.DataFrame:
    """Results re-censored at a common ``horizon``: episodes ``min(e, horizon)``, and a run
    that learned after the horizon counts as not learned (censored at it)."""
    out = results.copy()
    late = out["episodes_before_learned"] > horizon
    out["learned"] = out["learned"].astype(bool) & ~late
    out["episodes_before_learned"] = out["episodes_before_learned"].clip(upper=horizon)
    return out


def censored_data(episodes: np.ndarray, learned: np.ndarray) -> stats.CensoredData:
    """Episodes before learned as scipy's censored sample: events where ``learned``, the rest
    right-censored at their value."""
    episodes, learned = np.asarray(episodes, float), np.asarray(learned, bool)
    return stats.CensoredData(uncensored=episodes[learned], right=episodes[~learned])


def kaplan_meier(
    episodes: np.ndarray,
    learned: np.ndarray,
    confidence: float = 0.95,
    method: str = "log-log",
) -> pd.DataFrame:
    """The Kaplan-Meier step function of one group: columns episode, not_yet_learned, low, high.

    One row at episode 0 (``S = 1``, before any training), then one per distinct observed
    value (events and censorings; ``S`` holds its value up to the next row), so the last
    row is the group's horizon. Where Greenwood's band is undefined (``S`` = 0 after the
    last learner learned; no event yet) the band is the estimate itself.
    """
    episodes, learned = np.asarray(episodes, float), np.asarray(learned, bool)
    if not learned.any():  # no event: S = 1 throughout, scipy's band is undefined
        times = np.unique(episodes)
        return pd.DataFrame(
            {"episode": np.r_[0.0, times], **dict.fromkeys(["not_yet_learned", "low", "high"], 1.0)}
        )
    sf = stats.ecdf(censored_data(episodes, learned)).sf
    with warnings.catch_warnings():  # undefined where S = 0: filled below
        warnings.filterwarnings("ignore", message="The confidence interval is undefined")
        band = sf.confidence_interval(confidence_level=confidence, method=method)
    estimate = sf.probabilities
    low = np.where(np.isnan(band.low.probabilities), estimate, band.low.probabilities)
    high = np.where(np.isnan(band.high.probabilities), estimate, band.high.probabilities)
    return pd.DataFrame(
        {
            "episode": np.r_[0.0, sf.quantiles],
            "not_yet_learned": np.r_[1.0, estimate],
            "low": np.r_[1.0, low],
            "high": np.r_[1.0, high],
        }
    )


def not_yet_learned_curves(
    learned: pd.DataFrame,
    horizon: int | None = None,
    confidence: float = 0.95,
    method: str = "log-log",
) -> pd.DataFrame:
    """Kaplan-Meier curves per (criterion,) agent and condition: :data:`CURVE_COLUMNS`.

    ``learned``: one row per learner (agent, condition, seed, episodes_before_learned,
    learned, budget[, criterion]). ``horizon``: censor every group there first (the common
    horizon of the groups a figure compares, e.g. 1000 for REINFORCE's 2000-episode budget
    beside eNAC's 1000); ``None``: each group at its own budget.
    """
    if horizon is not None:
        learned = censor_at(learned, horizon)
    keys = [k for k in ("criterion", "agent", "condition") if k in learned.columns]
    curves = []
    for key, group in learned.groupby(keys, sort=False):
        curve = kaplan_meier(group["episodes_before_learned"], group["learned"], confidence, method)
        curves.append(curve.assign(**dict(zip(keys, key, strict=True))))
    columns = [*keys[:-2], *CURVE_COLUMNS]
    return pd.concat(curves, ignore_index=True)[columns]


def log_rank(
    a: np.ndarray, learned_a: np.ndarray, b: np.ndarray, learned_b: np.ndarray
) -> tuple[float, float]:
    """Log-rank test of episodes-to-learned, right-censored where not learned: ``(z, p)``,
    ``z > 0`` when ``a`` learns faster (more events than expected under equal hazards), ``p``
    two-sided; both NaN when no learner of either group learned (no event, no test), and
    ``(0, 1)`` when the test's variance is zero (every learner of both groups learned at one
    episode: the groups cannot be told apart, scipy gives NaN)."""
    if not (np.any(learned_a) or np.any(learned_b)):
        return float("nan"), float("nan")
    result = stats.logrank(censored_data(a, learned_a), censored_data(b, learned_b))
    if not np.isfinite(result.statistic):
        return 0.0, 1.0
    return float(result.statistic), float(result.pvalue)
