"""Standard regressors on the same folds as the RBFN: scipy's RBFInterpolator and a GP."""

from __future__ import annotations

import warnings

import numpy as np
from scipy.interpolate import RBFInterpolator
from sklearn.exceptions import ConvergenceWarning
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

from .crossval import Predictor


def _normaliser(low: np.ndarray, high: np.ndarray):
    return lambda x: 2.0 * (x - low) / (high - low) - 1.0


def rbf_interpolator(smoothing: float, low: np.ndarray, high: np.ndarray) -> Predictor:
    """scipy ``RBFInterpolator`` (thin-plate spline) with ``smoothing``, on normalised inputs."""
    normalise = _normaliser(low, high)

    def predict(x_train, y_train, x_test):
        model = RBFInterpolator(
            normalise(x_train), y_train, smoothing=smoothing, kernel="thin_plate_spline"
        )
        return model(normalise(x_test))

    return predict


def gaussian_process(low: np.ndarray, high: np.ndarray, seed: int) -> Predictor:
    """scikit-learn GP: constant x anisotropic RBF + white noise, hyper-parameters by likelihood."""
    normalise = _normaliser(low, high)

    def predict(x_train, y_train, x_test):
        kernel = ConstantKernel(1.0) * RBF(length_scale=[0.5, 0.5, 0.5]) + WhiteKernel(1e-2)
        model = GaussianProcessRegressor(kernel=kernel, normalize_y=True, random_state=seed)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)  # bounds hit: reported by score
            model.fit(normalise(x_train), y_train)
        return model.predict(normalise(x_test))

    return predict
