"""Simulators made of standard regressors: a scikit-learn GP or a scipy thin-plate spline.

Fitted as the RBFN is (:func:`~pushpath.surrogate.model.fit_surrogate`): on the valid
pushes plus the zero-push anchor rows, inputs ``[theta, alpha, P_l]`` normalised to
[-1, 1] over the same ``low``/``high``, one regressor per approximator group (visual:
roll, pitch, yaw; then pk1, pk2, pk4). Nothing is saved: they are refitted from the
validated data set (deterministic, tested). The simulator evaluates its groups in one pass
per call (:mod:`.one_pass`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd
import torch

from ..config.surrogate import register_surrogate_schema, unregister_surrogate_schema
from ..study import HAPTIC
from .baselines import best_smoothing, fit_gp, fit_thin_plate, normaliser
from .model import APPROXIMATORS, TrainingSet, simulator_card, training_set
from .one_pass import OnePassGP, OnePassThinPlate, gp_output_scaling


@dataclass
class RegressorSimulator:
    """Fitted regressors standing in for the RBFN (the interface :class:`RBFNPushTask` uses).

    ``models``: approximator name -> a fitted model of normalised inputs (a
    ``GaussianProcessRegressor`` for ``kind='gp'``, an ``RBFInterpolator`` for
    ``'thin_plate'``; :data:`REGRESSORS` says how each kind predicts). ``low``/``high``
    ``(3,)``: the trusted input range; ``pk_ref`` ``(3,)``: pK' (PDC).

    :meth:`visual`, :meth:`haptic` and :meth:`outcomes` evaluate the groups in one pass
    where the kind has one (:attr:`Regressor.one_pass`) and ``one_pass`` is true, else
    model by model (:meth:`predict`; benchmarks/bench_one_pass.py compares the two).
    """

    kind: str
    models: dict[str, object]
    low: np.ndarray
    high: np.ndarray
    pk_ref: np.ndarray
    card: dict = field(default_factory=dict)
    one_pass: bool = True

    def __post_init__(self) -> None:
        self._normalise = normaliser(self.low, self.high)
        one_pass = REGRESSORS[self.kind].one_pass if self.one_pass else None
        self._one_pass = None if one_pass is None else one_pass(self.models)

    def predict(self, name: str, x: np.ndarray) -> np.ndarray:
        """Approximator ``name``'s outputs ``(B, K)`` at push parameters ``x (B, 3)``:
        the fitted model's own prediction (the GP's through :func:`gp_mean`)."""
        model, z = self.models[name], self._normalise(x)
        return REGRESSORS[self.kind].predict(model, z).reshape(len(x), -1)

    def _torch(self, names, x: torch.Tensor) -> torch.Tensor:
        x = x.detach().numpy()
        if self._one_pass is not None:
            return torch.from_numpy(self._one_pass(self._normalise(x), names))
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
    output_mean, output_std = gp_output_scaling(model)
    return output_std * mean + output_mean


@dataclass(frozen=True)
class Regressor:
    """One kind of regressor simulator: how one approximator group is fitted and predicted.

    The simulator fits one model per group (visual: roll, pitch, yaw; then pk1, pk2, pk4) on
    inputs normalised to [-1, 1] over the data's ``low``/``high``, the zero-push anchor rows
    included, as the RBFN is.
    """

    fit: Callable[[TrainingSet, tuple[str, ...], Any, Any], tuple[object, dict]]
    """``fit(data, columns, surrogate_cfg, rbfn_cfg) -> (model, settings)``: a model of the
    group ``columns`` (``surrogate_cfg``: conf/surrogate/<kind>.yaml; ``rbfn_cfg``: the
    folds a choice by cross-validation uses) and what the simulator's card records of it."""
    predict: Callable[[object, np.ndarray], np.ndarray]
    """``predict(model, z (B, 3)) -> (B, K)`` at normalised inputs."""
    one_pass: Callable[[dict], Callable[[np.ndarray, Sequence[str]], np.ndarray]] | None = None
    """``one_pass(models)(z (B, 3), names) -> (B, sum of K)``: the groups ``names`` of the
    fitted ``models`` (name -> model) at normalised inputs in one pass, equal to
    :attr:`predict` per group to rounding; ``None``: model by model."""


def stacked(data: TrainingSet, columns) -> tuple[np.ndarray, np.ndarray]:
    """Normalised inputs ``z (N + M, 3)`` and targets ``(N + M, K)`` of ``columns``: the
    valid pushes, then the anchors."""
    z = normaliser(data.low, data.high)(np.vstack([data.x, data.x_anchor]))
    y, y_anchor = data.targets(columns)
    return z, np.vstack([y, y_anchor])


def _fit_gp(data, columns, surrogate_cfg, rbfn_cfg) -> tuple[object, dict]:
    model = fit_gp(*stacked(data, columns), surrogate_cfg)
    return model, {"kernel": str(model.kernel_)}


def _fit_thin_plate(data, columns, surrogate_cfg, rbfn_cfg) -> tuple[object, dict]:
    y, y_anchor = data.targets(columns)
    smoothing, table = best_smoothing(
        surrogate_cfg.smoothings,
        data.low,
        data.high,
        data.x,
        y,
        data.x_anchor,
        y_anchor,
        data.folds(rbfn_cfg.folds, rbfn_cfg.fit_seed),
        columns,
    )
    model = fit_thin_plate(*stacked(data, columns), smoothing)
    return model, {"smoothing": smoothing, "cv_rmse": table.rmse.tolist()}


REGRESSORS: dict[str, Regressor] = {
    "gp": Regressor(_fit_gp, gp_mean, OnePassGP),
    "thin_plate": Regressor(_fit_thin_plate, lambda model, z: model(z), OnePassThinPlate),
}
"""Regressor simulator kind (``surrogate=<kind>``) -> how it is fitted and predicted; more
by :func:`register_regressor`. The RBFN (``rbfn``) is the study's own, fitted and saved
by notebook 03 (:mod:`.model`)."""


def register_regressor(kind: str, regressor: Regressor, schema: type) -> None:
    """Make ``surrogate=<kind>`` a simulator of ``regressor``, its config checked against
    ``schema`` (a :class:`~pushpath.config.surrogate.SurrogateConfig` subclass, Hydra's
    ``surrogate/<kind>_schema``). Registered in this process: worker processes that load the
    simulator must import the module that registers it."""
    register_surrogate_schema(kind, schema)
    REGRESSORS[kind] = regressor


def unregister_regressor(kind: str) -> None:
    """Forget a registered kind (tests add toy simulators and remove them again)."""
    if kind in ("gp", "thin_plate"):
        raise ValueError(f"{kind!r} is a built-in simulator")
    REGRESSORS.pop(kind, None)
    unregister_surrogate_schema(kind)


def fit_regressor_simulator(
    kind: str, frame: pd.DataFrame, pk_ref: np.ndarray, surrogate_cfg, rbfn_cfg, data_hash: str = ""
) -> RegressorSimulator:
    """Fit a ``kind`` simulator (:data:`REGRESSORS`) on the valid pushes of ``frame``.

    ``surrogate_cfg``: conf/surrogate/<kind>.yaml; ``rbfn_cfg``: the folds (``folds``,
    ``fit_seed``) a thin plate's smoothing is chosen on, as notebook 03 does.
    """
    if kind not in REGRESSORS:
        raise ValueError(
            f"no regressor simulator of kind {kind!r}: known are {sorted(REGRESSORS)} "
            "(register one with pushpath.surrogate.register_regressor)"
        )
    data = training_set(frame, pk_ref)
    models, settings = {}, {}
    for name, columns in APPROXIMATORS.items():
        models[name], settings[name] = REGRESSORS[kind].fit(data, columns, surrogate_cfg, rbfn_cfg)
    card = simulator_card(data, pk_ref, data_hash, kind=kind, fitted=settings)
    return RegressorSimulator(kind, models, data.low, data.high, np.asarray(pk_ref, float), card)
