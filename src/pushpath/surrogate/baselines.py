"""Standard regressors, one construction for notebook 03's comparison and the simulators.

scipy's ``RBFInterpolator`` (thin-plate spline) and scikit-learn's
``GaussianProcessRegressor``, both on inputs normalised to [-1, 1] per dimension
(the RBFN's normalisation, over the fit's ``low``/``high``).
"""

from __future__ import annotations

import functools
import warnings
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from .crossval import Predictor, out_of_fold, scores
from .model import with_anchors

if TYPE_CHECKING:  # imported where used: a process that never fits one skips them (~0.7 s)
    from scipy.interpolate import RBFInterpolator
    from sklearn.gaussian_process import GaussianProcessRegressor


def normalised(x: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """``x (N, 3) -> z (N, 3)``: ``low`` maps to -1, ``high`` to 1, per dimension."""
    return 2.0 * (x - low) / (high - low) - 1.0


def normaliser(low: np.ndarray, high: np.ndarray):
    """:func:`normalised` over the range ``low``/``high``, as a picklable one-argument call
    (simulators holding it run in worker processes)."""
    return functools.partial(normalised, low=low, high=high)


def fit_thin_plate(z: np.ndarray, y: np.ndarray, smoothing: float) -> RBFInterpolator:
    """scipy's thin-plate ``RBFInterpolator`` of ``y (N, K)`` at normalised inputs ``z (N, 3)``."""
    from scipy.interpolate import RBFInterpolator

    return RBFInterpolator(z, y, smoothing=smoothing, kernel="thin_plate_spline")


def fit_gp(z: np.ndarray, y: np.ndarray, gp_cfg) -> GaussianProcessRegressor:
    """scikit-learn's GP (``gp_cfg``: conf/surrogate/gp.yaml) fitted by likelihood to
    ``y (N, K)`` at normalised inputs ``z (N, 3)``: constant x anisotropic RBF + white noise."""
    from sklearn.exceptions import ConvergenceWarning
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

    kernel = ConstantKernel(gp_cfg.constant_value) * RBF(
        length_scale=list(gp_cfg.length_scales)
    ) + WhiteKernel(gp_cfg.noise_level)
    model = GaussianProcessRegressor(
        kernel=kernel,
        normalize_y=gp_cfg.normalize_y,
        n_restarts_optimizer=gp_cfg.restarts,
        random_state=gp_cfg.seed,
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)  # bounds hit: reported by score
        return model.fit(z, y)


def rbf_interpolator(smoothing: float, low: np.ndarray, high: np.ndarray) -> Predictor:
    """Fit-and-predict with :func:`fit_thin_plate` of ``smoothing``."""
    normalise = normaliser(low, high)

    def predict(x_train, y_train, x_test):
        return fit_thin_plate(normalise(x_train), y_train, smoothing)(normalise(x_test))

    return predict


def gaussian_process(low: np.ndarray, high: np.ndarray, gp_cfg) -> Predictor:
    """Fit-and-predict with :func:`fit_gp`."""
    normalise = normaliser(low, high)

    def predict(x_train, y_train, x_test):
        return fit_gp(normalise(x_train), y_train, gp_cfg).predict(normalise(x_test))

    return predict


def best_smoothing(
    smoothings, low, high, x, y, x_anchor, y_anchor, splits, columns
) -> tuple[float, pd.DataFrame]:
    """The smoothing with the least mean held-out RMSE on ``splits``, and its scores.

    Every fold trains on the anchor rows ``x_anchor, y_anchor`` too; only ``x, y`` are held
    out. Ties keep the first candidate.
    """
    best = None
    for smoothing in smoothings:
        predict = with_anchors(rbf_interpolator(smoothing, low, high), x_anchor, y_anchor)
        table = scores(y, out_of_fold(predict, x, y, splits), list(columns))
        if best is None or table.rmse.mean() < best[1].rmse.mean():
            best = (float(smoothing), table)
    return best
