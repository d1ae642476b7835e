"""Grouped k-fold cross-validation of the RBFN and of standard regressors, on the same folds.

Folds are grouped by push (theta, alpha, P_l), so one push's repeats never
straddle a training and a held-out fold.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .grid_fit import candidate_grid, closed_form_held_out
from .rbfn import RBFNHyper, finetune, fit_rbfn

Predictor = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]
"""fit-and-predict: (x_train (N,3), y_train (N,K), x_test (M,3)) -> predictions (M,K)."""


def push_groups(x: np.ndarray) -> np.ndarray:
    """Group label per row ``(N,)``: rows with the same push parameters share one."""
    _, labels = np.unique(np.round(x, 9), axis=0, return_inverse=True)
    return labels.ravel()


def folds(x: np.ndarray, n_folds: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """(train, test) index pairs of a seeded, push-grouped k-fold split."""
    from sklearn.model_selection import GroupKFold  # here: a process that never fits skips it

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
    hyper: RBFNHyper,
    low: np.ndarray,
    high: np.ndarray,
    seed: int,
    finetune_epochs: int = 0,
    fit=fit_rbfn,
) -> Predictor:
    """Fit-and-predict with an RBFN of fixed hyper-parameters (``fit``: a closed-form fit
    with :func:`~pushpath.surrogate.rbfn.fit_rbfn`'s signature)."""
    import torch

    def predict(x_train, y_train, x_test):
        model = fit(x_train, y_train, hyper, low, high, seed)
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
    held_out: np.ndarray
    """The best candidate's held-out predictions ``(n_scored, K)`` of the scored rows."""


def search_rbfns(
    x: np.ndarray,
    targets: Mapping[str, np.ndarray],
    splits,
    low,
    high,
    centre_counts,
    betas,
    ridges,
    seed: int,
    n_scored: int | None = None,
    finetune_epochs: int = 0,
) -> dict[str, Search]:
    """Grid search of (n_centres, beta, ridge) by held-out RMSE per target set, same folds.

    Each target set ``(N, K)`` is searched on its own. Only the first ``n_scored`` rows
    (default: all) are ever held out and scored. Each candidate is fitted as the final model
    will be (``finetune_epochs`` included). The closed-form fit (``finetune_epochs == 0``)
    shares centres, Gram matrices and LU factors across candidates and target sets
    (:func:`~pushpath.surrogate.grid_fit.closed_form_held_out`), bit for bit the
    per-candidate fits.
    """
    n_scored = len(x) if n_scored is None else n_scored
    targets = {name: y.reshape(len(x), -1) for name, y in targets.items()}
    candidates = candidate_grid(centre_counts, betas, ridges)
    if finetune_epochs == 0:
        held_outs = closed_form_held_out(
            x, list(targets.values()), splits, low, high, centre_counts, betas, ridges, seed
        )
    else:
        held_outs = per_candidate_held_out(
            x, list(targets.values()), splits, low, high, candidates, seed, finetune_epochs
        )
    return {
        name: best_candidate(candidates, held_out, y[:n_scored])
        for (name, y), held_out in zip(targets.items(), held_outs, strict=True)
    }


def per_candidate_held_out(
    x, targets, splits, low, high, candidates, seed: int, finetune_epochs: int = 0
) -> list[list[np.ndarray]]:
    """Per target set, per candidate: :func:`out_of_fold` of a separate fit of each.

    The shape of :func:`~pushpath.surrogate.grid_fit.closed_form_held_out`'s answer; no
    work is shared (fine-tuning moves the centres, so none can be).
    """
    return [
        [
            out_of_fold(rbfn_predictor(hyper, low, high, seed, finetune_epochs), x, y, splits)
            for hyper in candidates
        ]
        for y in targets
    ]


def search_rbfn(x: np.ndarray, y: np.ndarray, *args, **kwargs) -> Search:
    """:func:`search_rbfns` of one target set ``y`` ``(N, K)``."""
    return search_rbfns(x, {"y": y}, *args, **kwargs)["y"]


def best_candidate(candidates: list[RBFNHyper], held_outs: list[np.ndarray], y) -> Search:
    """The candidate of least held-out RMSE (mean over outputs) on the scored rows ``y``.

    ``held_outs``: one ``(N, K)`` prediction per candidate, of which the first ``len(y)``
    rows are scored.
    """
    rows = []
    for hyper, held_out in zip(candidates, held_outs, strict=True):
        predicted = held_out[: len(y)]
        rmse = np.sqrt(((predicted - y) ** 2).mean(0)).mean()
        rows.append(
            dict(n_centres=hyper.n_centres, beta=hyper.beta, ridge=hyper.ridge, cv_rmse=float(rmse))
        )
    table = pd.DataFrame(rows)
    best = int(table.cv_rmse.idxmin())
    return Search(candidates[best], table, held_outs[best][: len(y)])
