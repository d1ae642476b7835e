"""Simulators made of standard regressors: a scikit-learn GP or a scipy thin-plate spline.

Fitted as the RBFN is (:func:`~pushpath.surrogate.model.fit_surrogate`): on the valid
pushes plus the zero-push anchor rows, inputs ``[theta, alpha, P_l]`` normalised to
[-1, 1] over the same ``low``/``high``, one regressor per approximator group (visual:
roll, pitch, yaw; then pk1, pk2, pk4). Nothing is saved: they are refitted from the
validated data set (deterministic, tested).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd
import torch

from ..study import HAPTIC
from .baselines import best_smoothing, fit_gp, fit_thin_plate, normaliser
from .model import APPROXIMATORS, simulator_card, training_set


@dataclass
class RegressorSimulator:
    """Fitted regressors standing in for the RBFN (the interface :class:`RBFNPushTask` uses).

    ``models``: approximator name -> a fitted ``GaussianProcessRegressor`` (``kind='gp'``)
    or ``RBFInterpolator`` (``'thin_plate'``) of normalised inputs. ``low``/``high``
    ``(3,)``: the trusted input range; ``pk_ref`` ``(3,)``: pK' (PDC).
    """

    kind: str
    models: dict[str, object]
    low: np.ndarray
    high: np.ndarray
    pk_ref: np.ndarray
    card: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        self._normalise = normaliser(self.low, self.high)

    def predict(self, name: str, x: np.ndarray) -> np.ndarray:
        """Approximator ``name``'s outputs ``(B, K)`` at push parameters ``x (B, 3)``:
        the fitted model's own prediction (the GP's through :func:`gp_mean`)."""
        model, z = self.models[name], self._normalise(x)
        values = gp_mean(model, z) if self.kind == "gp" else model(z)
        return values.reshape(len(x), -1)

    def _torch(self, names, x: torch.Tensor) -> torch.Tensor:
        x = x.detach().numpy()
        return torch.from_numpy(np.hstack([self.predict(name, x) for name in names]))

    def visual(self, x: torch.Tensor) -> torch.Tensor:
        """V_r ``(B, 3)`` (roll, pitch, yaw; deg) of push parameters ``(B, 3)``."""
        return self._torch(["visual"], x)

    def haptic(self, x: torch.Tensor) -> torch.Tensor:
        """pK ``(B, 3)`` (pk1, pk2, pk4; PDC) of push parameters ``(B, 3)``."""
        return self._torch(HAPTIC, x)

    def outcomes(self, states: torch.Tensor) -> torch.Tensor:
        """``[V_r (3), pK (3)]`` ``(B, 6)`` float64 of states ``(B, 3)``."""
        return self._torch(["visual", *HAPTIC], states)


def gp_mean(model, z: np.ndarray) -> np.ndarray:
    """``model.predict(z)`` ``(B, K)`` (predict gives ``(B,)`` when K = 1) of a fitted
    constant x RBF + white GP (:func:`fit_gp`), without predict's per-call input validation
    (about half its time at the learners' batch of 20; benchmarks/bench_surrogates.py): the
    same steps on the same fitted attributes, so the same numbers (tested). The white-noise
    term is left out: between test and training points scikit-learn's ``WhiteKernel(X, Y)``
    is zero."""
    mean = model.kernel_.k1(z, model.X_train_) @ model.alpha_
    return model._y_train_std * mean + model._y_train_mean


def fit_regressor_simulator(
    kind: str, frame: pd.DataFrame, pk_ref: np.ndarray, surrogate_cfg, rbfn_cfg, data_hash: str = ""
) -> RegressorSimulator:
    """Fit a ``kind`` (``'gp'``/``'thin_plate'``) simulator on the valid pushes of ``frame``.

    ``surrogate_cfg``: conf/surrogate/<kind>.yaml; ``rbfn_cfg``: the folds (``folds``,
    ``fit_seed``) a thin plate's smoothing is chosen on, as notebook 03 does.
    """
    data = training_set(frame, pk_ref)
    z_all = normaliser(data.low, data.high)(np.vstack([data.x, data.x_anchor]))
    splits = data.folds(rbfn_cfg.folds, rbfn_cfg.fit_seed)
    models, settings = {}, {}
    for name, columns in APPROXIMATORS.items():
        y, y_anchor = data.targets(columns)
        y_all = np.vstack([y, y_anchor])
        if kind == "gp":
            models[name] = model = fit_gp(z_all, y_all, surrogate_cfg)
            settings[name] = {"kernel": str(model.kernel_)}
        elif kind == "thin_plate":
            smoothing, table = best_smoothing(
                surrogate_cfg.smoothings,
                data.low,
                data.high,
                data.x,
                y,
                data.x_anchor,
                y_anchor,
                splits,
                columns,
            )
            models[name] = fit_thin_plate(z_all, y_all, smoothing)
            settings[name] = {"smoothing": smoothing, "cv_rmse": table.rmse.tolist()}
        else:
            raise ValueError(f"no regressor simulator of kind {kind!r}: 'gp' or 'thin_plate'")
    card = simulator_card(data, pk_ref, data_hash, kind=kind, fitted=settings)
    return RegressorSimulator(kind, models, data.low, data.high, np.asarray(pk_ref, float), card)
