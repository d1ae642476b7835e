"""The shared-work CV search equals, bit for bit, fitting every candidate on its own.

The reference below is the search as it was before the work was shared: the original
``fit_rbfn`` (k-means, then ``torch.linalg.solve``) behind ``out_of_fold`` for every
candidate of the grid, and a separate search per approximator.
"""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd
import pytest
import torch

from pushpath.surrogate import fit_surrogate
from pushpath.surrogate.crossval import (
    folds,
    out_of_fold,
    rbfn_predictor,
    search_rbfn,
    search_rbfns,
)
from pushpath.surrogate.model import (
    APPROXIMATORS,
    INPUTS,
    anchor_rows,
    anchored_data,
    training_set,
    with_anchors,
)
from pushpath.surrogate.rbfn import RBFN, RBFNHyper, finetune, fit_rbfns, kmeans_centres
from pushpath.surrogate.synthetic import PK_REF, synthetic_frame

LOW, HIGH = np.array([-60.0, -60.0, 0.0]), np.array([60.0, 60.0, 10.0])


def reference_fit_rbfn(x, y, hyper, low, high, seed=0) -> RBFN:
    """``fit_rbfn`` as it was: one candidate, its own k-means and ``torch.linalg.solve``."""
    x_t = torch.as_tensor(x, dtype=torch.float64)
    y_t = torch.as_tensor(y, dtype=torch.float64).reshape(len(x_t), -1)
    probe = RBFN(
        torch.zeros(1, 3), hyper.beta, y_t.shape[1], torch.as_tensor(low), torch.as_tensor(high)
    )
    z = probe.normalise(x_t).numpy()
    model = RBFN(
        torch.as_tensor(kmeans_centres(z, hyper.n_centres, seed)),
        hyper.beta,
        y_t.shape[1],
        probe.low,
        probe.high,
    )
    with torch.no_grad():
        design = torch.cat([model.features(x_t), torch.ones(len(x_t), 1, dtype=torch.float64)], 1)
        penalty = torch.eye(design.shape[1], dtype=torch.float64) * hyper.ridge
        penalty[-1, -1] = 0.0
        solution = torch.linalg.solve(design.T @ design + penalty, design.T @ y_t)
        model.weights.copy_(solution[:-1])
        model.bias.copy_(solution[-1])
    return model


def reference_search(x, y, splits, low, high, grid, seed, n_scored, finetune_epochs=0):
    """(table, best, best's held-out rows): every candidate fitted on its own."""
    y = y.reshape(len(x), -1)
    rows, held_outs = [], []
    for n_centres, beta, ridge in itertools.product(*grid):
        hyper = RBFNHyper(int(n_centres), float(beta), float(ridge))
        predict = rbfn_predictor(hyper, low, high, seed, finetune_epochs, reference_fit_rbfn)
        predicted = out_of_fold(predict, x, y, splits)[:n_scored]
        held_outs.append(predicted)
        rmse = np.sqrt(((predicted - y[:n_scored]) ** 2).mean(0)).mean()
        rows.append(dict(n_centres=n_centres, beta=beta, ridge=ridge, cv_rmse=float(rmse)))
    table = pd.DataFrame(rows)
    best = table.loc[table.cv_rmse.idxmin()]
    hyper = RBFNHyper(int(best.n_centres), float(best.beta), float(best.ridge))
    return table, hyper, held_outs[table.cv_rmse.idxmin()]


@pytest.fixture(scope="module")
def anchored():
    """A small noisy grid (30 deg steps, two repeats) with its zero-push anchor rows last."""
    frame = synthetic_frame(noise=1.0, repeats=2, step=30.0)
    data = anchored_data(training_set(frame, PK_REF), n_folds=3, seed=0)
    assert data.n_measured == 250 and len(data.x) == 250 + 25
    return data.x, data.targets, data.splits, data.n_measured


GRIDS = [
    ([8, 16], [1.0, 2.0], [1e-6, 1e-2]),
    ([4], [0.5], [1e-8, 1e-4, 1e-2, 1.0]),  # one centre count, many ridges
    ([12, 6, 400], [3.0, 0.25], [1e-3]),  # unordered; 400 > distinct rows: inputs as centres
    ([8, 8], [1.0, 1.0], [1e-4, 1e-4]),  # repeated values keep their rows
]


@pytest.mark.parametrize("grid", GRIDS)
def test_search_equals_fitting_each_candidate_on_its_own(anchored, grid):
    x, targets, splits, n_scored = anchored
    searches = search_rbfns(x, targets, splits, LOW, HIGH, *grid, seed=3, n_scored=n_scored)
    assert list(searches) == list(targets)
    for name, y in targets.items():
        table, best, held_out = reference_search(x, y, splits, LOW, HIGH, grid, 3, n_scored)
        search = searches[name]
        assert len(search.table) == np.prod([len(values) for values in grid])
        assert search.table.equals(table), name  # exact: candidates, order and cv_rmse
        assert search.best == best
        assert held_out.shape == (n_scored, y.shape[1]) and np.isfinite(held_out).all()
        assert np.array_equal(search.held_out, held_out), name


def test_one_target_search_is_the_same_search(anchored):
    x, targets, splits, n_scored = anchored
    grid = GRIDS[0]
    one = search_rbfn(x, targets["visual"], splits, LOW, HIGH, *grid, 0, n_scored=n_scored)
    table, best, held_out = reference_search(
        x, targets["visual"], splits, LOW, HIGH, grid, 0, n_scored
    )
    assert one.table.equals(table)
    assert one.best == best and np.array_equal(one.held_out, held_out)


def test_finetuned_search_still_fits_each_candidate(anchored):
    x, targets, splits, n_scored = anchored
    grid = ([8], [1.0], [1e-4, 1e-2])
    y = {"pk1": targets["pk1"]}
    search = search_rbfns(x, y, splits, LOW, HIGH, *grid, 0, n_scored, finetune_epochs=3)["pk1"]
    table, best, held_out = reference_search(
        x, y["pk1"], splits, LOW, HIGH, grid, 0, n_scored, finetune_epochs=3
    )
    closed_form = search_rbfns(x, y, splits, LOW, HIGH, *grid, 0, n_scored)["pk1"]
    assert not np.array_equal(search.table.cv_rmse, closed_form.table.cv_rmse)  # it did tune
    assert search.table.equals(table)
    assert search.best == best and np.array_equal(search.held_out, held_out)


def test_fits_sharing_centres_equal_separate_fits(anchored):
    x, targets, _, _ = anchored
    hypers = {
        "visual": RBFNHyper(16, 2.0, 1e-4),
        "pk1": RBFNHyper(16, 1.0, 1e-6),
        "pk2": RBFNHyper(8, 2.0, 1e-4),
    }
    models = fit_rbfns(x, {n: targets[n] for n in hypers}, hypers, LOW, HIGH, seed=1)
    for name, hyper in hypers.items():
        reference = reference_fit_rbfn(x, targets[name], hyper, LOW, HIGH, seed=1)
        for key, value in reference.state_dict().items():
            assert torch.equal(models[name].state_dict()[key], value), (name, key)


@pytest.mark.parametrize("epochs", [0, 2])
def test_fit_surrogate_equals_the_per_candidate_fit(epochs):
    """Hyper-parameters, CV table, held-out predictions and weights of the fit as it was."""
    from pushpath.config import load_config

    rbfn_cfg = load_config(["profile=smoke", f"rbfn.finetune_epochs={epochs}"]).rbfn
    frame = synthetic_frame(noise=1.0, repeats=2, step=30.0)
    frame.loc[[5, 77], "valid"] = False  # invalid pushes are left out
    surrogate, report = fit_surrogate(frame, PK_REF, rbfn_cfg)

    valid = frame[frame.valid].reset_index(drop=True)
    anchors = anchor_rows(valid, PK_REF)
    x, x_anchor = valid[list(INPUTS)].to_numpy(float), anchors[list(INPUTS)].to_numpy(float)
    low, high = np.array([x[:, 0].min(), x[:, 1].min(), 0.0]), x.max(0)
    splits = folds(x, rbfn_cfg.folds, rbfn_cfg.fit_seed)
    x_all = np.vstack([x, x_anchor])
    anchored_splits = [
        (np.concatenate([tr, np.arange(len(x), len(x_all))]), te) for tr, te in splits
    ]
    grid = (rbfn_cfg.centre_counts, rbfn_cfg.betas, rbfn_cfg.ridges)
    seed = rbfn_cfg.fit_seed
    for name, columns in APPROXIMATORS.items():
        y, y_anchor = valid[list(columns)].to_numpy(float), anchors[list(columns)].to_numpy(float)
        y_all = np.vstack([y, y_anchor])
        table, best, _ = reference_search(
            x_all, y_all, anchored_splits, low, high, grid, seed, len(x), epochs
        )
        search = report.searches[name]
        assert search.best == best and search.table.equals(table)
        predict = with_anchors(
            rbfn_predictor(best, low, high, seed, epochs, reference_fit_rbfn), x_anchor, y_anchor
        )
        held_out = out_of_fold(predict, x, y, splits)
        rows = report.held_out[report.held_out.output.isin(columns)]
        assert np.array_equal(rows.predicted.to_numpy(), held_out.T.ravel())
        reference = reference_fit_rbfn(x_all, y_all, best, low, high, seed)
        finetune(reference, x_all, y_all, best.ridge, epochs)
        for key, value in reference.state_dict().items():
            assert torch.equal(surrogate.models[name].state_dict()[key], value), (name, key)
