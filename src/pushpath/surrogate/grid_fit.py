"""Held-out predictions of every closed-form RBFN candidate of a grid, sharing work per fold.

Per training fold, the k-means centres depend only on ``n_centres`` (not on beta, the
ridge or the targets), the design matrix and its Gram matrix only on ``(n_centres, beta)``
and the LU factors only on ``(n_centres, beta, ridge)``: each is computed once, and each
target set is then one right-hand side and one LU solve. Each step is the operation
:func:`~pushpath.surrogate.rbfn.fit_rbfn` performs, on the same arrays, so the predictions
are bit for bit those of fitting every candidate and target set on its own.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np
import torch

from .rbfn import (
    RBFN,
    RBFNHyper,
    design_matrix,
    kmeans_centres,
    normalised_inputs,
    ridge_factor,
    set_ridge_solution,
)


def candidate_grid(centre_counts, betas, ridges) -> list[RBFNHyper]:
    """Every (n_centres, beta, ridge) combination, ridges varying fastest."""
    return [
        RBFNHyper(int(n_centres), float(beta), float(ridge))
        for n_centres, beta, ridge in itertools.product(centre_counts, betas, ridges)
    ]


def closed_form_held_out(
    x: np.ndarray,
    targets: Sequence[np.ndarray],
    splits,
    low: np.ndarray,
    high: np.ndarray,
    centre_counts,
    betas,
    ridges,
    seed: int,
) -> list[list[np.ndarray]]:
    """Per target set, per candidate of :func:`candidate_grid`: held-out predictions ``(N, K)``.

    ``x`` ``(N, 3)`` push parameters; each target set ``(N, K)`` (K may differ between sets)
    is fitted on its own, as ``out_of_fold(rbfn_predictor(candidate), x, y, splits)`` would;
    ``splits`` are (train, test) index pairs. Rows no split holds out stay NaN.
    """
    targets = [y.reshape(len(x), -1) for y in targets]
    held_out = [
        np.full((len(centre_counts), len(betas), len(ridges), *y.shape), np.nan) for y in targets
    ]
    with torch.no_grad():
        for train, test in splits:
            x_train = torch.as_tensor(x[train], dtype=torch.float64)
            x_test = torch.as_tensor(x[test], dtype=torch.float64)
            y_train = [torch.as_tensor(y[train], dtype=torch.float64) for y in targets]
            z_train = normalised_inputs(x[train], low, high)
            for i, n_centres in enumerate(centre_counts):
                centres = torch.as_tensor(kmeans_centres(z_train, int(n_centres), seed))
                for j, beta in enumerate(betas):
                    models = [RBFN(centres, float(beta), y.shape[1], low, high) for y in targets]
                    design = design_matrix(models[0], x_train)
                    gram = design.T @ design
                    rhs = [design.T @ y for y in y_train]
                    test_features = models[0].features(x_test)
                    for k, ridge in enumerate(ridges):
                        factor = ridge_factor(gram, float(ridge))
                        for model, b, out in zip(models, rhs, held_out, strict=True):
                            set_ridge_solution(model, factor, b)
                            predicted = test_features @ model.weights + model.bias
                            out[i, j, k, test] = predicted.numpy()
    return [list(out.reshape(-1, *out.shape[3:])) for out in held_out]
