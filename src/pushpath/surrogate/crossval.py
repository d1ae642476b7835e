"""Grouped k-fold cross-validation of the RBFN and of standard regressors, on the same folds.

Folds are grouped by push (theta, alpha, P_l), so one push's repeats never
straddle a training and a held-out fold.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd
from sklearn.model_selection import GroupKFold

from .rbfn import RBFNHyper, finetune, fit_rbfn

Predictor = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]
"""fit-and-predict: (x_train (N,3), y_train (N,K), x_test (M,3)) -> predictions (M,K)."""


def push_groups(x: np.ndarray) -> np.ndarray:
    """Group label per row ``(N,)``: rows with the same push parameters share one."""
    _, labels = np.unique(np.round(x, 9), axis=0, return_inverse=True)
    return labels.ravel()


def folds(x: np.ndarray, n_folds: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """(train, test) index pairs of a seeded, push-grouped k-fold split."""
    splitter = GroupKFold(n_splits=n_folds, shuffle=True, random_state=seed)
    return list(splitter.split(x, groups=push_groups(x)))


def out_of_fold(
    predict: Predictor, x: np.ndarray, y: np.ndarray, splits: list[tuple[np.ndarray, np.ndarray]]
) -> np.ndarray:
    """Held-out predictions ``(N, K)``: each row predicted by the model not trained on it.

    Rows that no split holds out stay NaN.
    """
    y = y.reshape(len(x), -1)
    held_out = np.full(y.shape, np.nan)
    for train, test in splits:
        held_out[test] = np.asarray(predict(x[train], y[train], x[test])).reshape(len(test), -1)
    return held_out


def scores(y: np.ndarray, predicted: np.ndarray, names: list[str]) -> pd.DataFrame:
    """Held-out RMSE and R^2 per output: columns ``output, rmse, r2``."""
    y = y.reshape(len(predicted), -1)
    rows = []
    for k, name in enumerate(names):
        residual = y[:, k] - predicted[:, k]
        total = ((y[:, k] - y[:, k].mean()) ** 2).sum()
        rows.append(
            dict(
                output=name,
                rmse=float(np.sqrt((residual**2).mean())),
                r2=float(1.0 - (residual**2).sum() / total) if total > 0 else np.nan,
            )
        )
    return pd.DataFrame(rows)


def rbfn_predictor(
    hyper: RBFNHyper, low: np.ndarray, high: np.ndarray, seed: int, finetune_epochs: int = 0
) -> Predictor:
    """Fit-and-predict with an RBFN of fixed hyper-parameters."""
    import torch

    def predict(x_train, y_train, x_test):
        model = fit_rbfn(x_train, y_train, hyper, low, high, seed)
        finetune(model, x_train, y_train, hyper.ridge, finetune_epochs)
        with torch.no_grad():
            return model(torch.as_tensor(x_test, dtype=torch.float64)).numpy()

    return predict


@dataclass(frozen=True)
class Search:
    """The cross-validation search of one approximator."""

    best: RBFNHyper
    table: pd.DataFrame
    """One row per candidate: n_centres, beta, ridge, cv_rmse (mean over outputs)."""


def search_rbfn(
    x: np.ndarray,
    y: np.ndarray,
    splits,
    low,
    high,
    centre_counts,
    betas,
    ridges,
    seed: int,
    n_scored: int | None = None,
    finetune_epochs: int = 0,
) -> Search:
    """Grid search of (n_centres, beta, ridge) by held-out RMSE, on the given folds.

    Only the first ``n_scored`` rows (default: all) are ever held out and scored. Each
    candidate is fitted as the final model will be (``finetune_epochs`` included).
    """
    n_scored = len(x) if n_scored is None else n_scored
    y = y.reshape(len(x), -1)
    rows = []
    for n_centres, beta, ridge in itertools.product(centre_counts, betas, ridges):
        hyper = RBFNHyper(int(n_centres), float(beta), float(ridge))
        predict = rbfn_predictor(hyper, low, high, seed, finetune_epochs)
        predicted = out_of_fold(predict, x, y, splits)[:n_scored]
        rmse = np.sqrt(((predicted - y[:n_scored]) ** 2).mean(0)).mean()
        rows.append(
            dict(n_centres=hyper.n_centres, beta=hyper.beta, ridge=hyper.ridge, cv_rmse=float(rmse))
        )
    table = pd.DataFrame(rows)
    best = table.loc[table.cv_rmse.idxmin()]
    return Search(RBFNHyper(int(best.n_centres), float(best.beta), float(best.ridge)), table)
