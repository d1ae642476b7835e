"""Percentile-bootstrap confidence intervals, seeded: the one way every CI here is computed."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from scipy import stats

CONFIDENCE = 0.95
N_RESAMPLES = 9999
BATCH = 1000
"""Resamples evaluated at once (bounds the memory of all-pairs statistics)."""


def percentile_ci(
    samples: Sequence[np.ndarray],
    statistic: Callable[..., np.ndarray],
    paired: bool = False,
    confidence: float = CONFIDENCE,
    n_resamples: int = N_RESAMPLES,
    seed: int = 0,
) -> tuple[float, float, float]:
    """``(estimate, low, high)``: ``statistic(*samples, axis=-1)`` and its percentile-bootstrap
    CI (:func:`scipy.stats.bootstrap`, ``rng = default_rng(seed)``). ``paired``: the samples'
    observations are resampled jointly (same indices), else each sample independently.

    ``statistic`` takes the samples and ``axis`` (vectorised). A sample of fewer than two
    values: a zero-width CI (nothing to resample); constant data give one by themselves.
    """
    samples = tuple(np.asarray(sample, float) for sample in samples)
    estimate = float(statistic(*samples, axis=-1))
    if min(len(sample) for sample in samples) < 2:
        return estimate, estimate, estimate
    result = stats.bootstrap(
        samples,
        statistic,
        paired=paired,
        vectorized=True,
        confidence_level=confidence,
        n_resamples=n_resamples,
        batch=BATCH,
        method="percentile",
        rng=np.random.default_rng(seed),
    )
    return estimate, float(result.confidence_interval.low), float(result.confidence_interval.high)
