"""The regressor simulators' one-pass evaluation: the libraries' own predictions, per group."""

from __future__ import annotations

import copy
import pickle
import warnings

import numpy as np
import pytest
import torch
from joblib import Parallel, delayed
from scipy.interpolate import RBFInterpolator, _rbfinterp_pythran
from sklearn.exceptions import ConvergenceWarning
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, Matern, WhiteKernel

from pushpath.config import load_config
from pushpath.surrogate import RegressorSimulator, fit_simulator, one_pass
from pushpath.surrogate.one_pass import (
    OnePassGP,
    OnePassThinPlate,
    gp_terms,
    thin_plate_matrix,
    thin_plate_terms,
)
from pushpath.surrogate.synthetic import PK_REF

KINDS = ("gp", "thin_plate")
NAMES = ("visual", "pk1", "pk2", "pk4")


@pytest.fixture(scope="module")
def simulators(coarse):
    cfg = {kind: load_config(["profile=smoke", f"surrogate={kind}"]) for kind in KINDS}
    return {kind: fit_simulator(cfg[kind], coarse, PK_REF, "synthetic") for kind in KINDS}


def states(simulator, n: int, margin: float = 0.0, seed: int = 0) -> np.ndarray:
    """``(n, 3)`` uniform over the simulator's box widened by ``margin`` of its size per side."""
    unit = np.random.default_rng(seed).uniform(-margin, 1.0 + margin, (n, 3))
    return simulator.low + unit * (simulator.high - simulator.low)


def per_model(simulator, x: np.ndarray) -> np.ndarray:
    """``(B, 6)``: each group's model called as its library documents (scipy's
    ``model(z)``, scikit-learn's ``predict``), one after another."""
    z = simulator._normalise(x)
    outputs = []
    for name in NAMES:
        model = simulator.models[name]
        predicted = model.predict(z) if simulator.kind == "gp" else model(z)
        outputs.append(predicted.reshape(len(z), -1))
    return np.hstack(outputs)


def term_magnitude(simulator, x: np.ndarray) -> np.ndarray:
    """``(B, 6)``: each output as the sum of its terms' absolute values (a GP mean is
    ``std * sum_j c k_j alpha_j``, a thin plate ``sum_j matrix_j coeffs_j``): the scale of a
    last-bit difference in any term (the synthetic data are noise-free, so its GP's terms
    are up to 1e5 times the outputs: large, of both signs, cancelling)."""
    z = simulator._normalise(x)
    magnitudes = []
    for name in NAMES:
        model = simulator.models[name]
        if simulator.kind == "gp":
            terms = gp_terms(model)
            kernel = np.abs(model.kernel_.k1(z, model.X_train_))
            magnitudes.append(terms.output_std * (kernel @ np.abs(terms.weights)))
        else:
            terms = thin_plate_terms(model)
            magnitudes.append(np.abs(thin_plate_matrix(z, terms)) @ np.abs(terms.coefficients))
    return np.hstack(magnitudes)


def assert_close(one: np.ndarray, reference: np.ndarray, magnitude: np.ndarray) -> None:
    """Equal to 1e-12 of the larger of the value and its terms' magnitude (``(B, K)``)."""
    assert one.shape == reference.shape == magnitude.shape
    excess = np.abs(one - reference) / (1e-12 * np.maximum(np.abs(reference), magnitude))
    assert (excess <= 1).all(), f"{excess.max():.3g} x the bound at {np.argmax(excess)}"


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize(
    ("rows", "margin"), [(1, 0.0), (20, 0.0), (4096, 0.0), (20, 0.5), (300, 0.5)]
)
def test_one_pass_is_each_models_own_prediction(simulators, kind, rows, margin):
    simulator = simulators[kind]
    x = states(simulator, rows, margin)
    outcomes = simulator.outcomes(torch.from_numpy(x))
    assert outcomes.dtype == torch.float64 and outcomes.shape == (rows, 6)
    assert_close(outcomes.numpy(), per_model(simulator, x), term_magnitude(simulator, x))


@pytest.mark.parametrize("kind", KINDS)
def test_a_batch_split_into_blocks_is_the_batch_at_once(simulators, kind, monkeypatch):
    simulator = simulators[kind]
    x = states(simulator, 700, margin=0.2)
    whole = simulator.outcomes(torch.from_numpy(x)).numpy()
    monkeypatch.setattr(one_pass, "GP_BLOCK_ROWS", 64)
    monkeypatch.setattr(one_pass, "SCIPY_MEMORY_BUDGET", 64 * 40)
    blocked = RegressorSimulator(
        kind, simulator.models, simulator.low, simulator.high, simulator.pk_ref
    )
    if kind == "thin_plate":
        assert blocked._one_pass.block_rows < 100
    magnitude = term_magnitude(simulator, x)
    assert_close(blocked.outcomes(torch.from_numpy(x)).numpy(), whole, magnitude)
    assert_close(whole, per_model(simulator, x), magnitude)


@pytest.mark.parametrize("kind", KINDS)
def test_groups_alone_are_their_columns_of_all_groups(simulators, kind):
    simulator = simulators[kind]
    x = torch.from_numpy(states(simulator, 50, margin=0.1))
    outcomes = simulator.outcomes(x)
    assert torch.equal(simulator.visual(x), outcomes[:, :3])
    assert torch.equal(simulator.haptic(x), outcomes[:, 3:])
    z = simulator._normalise(x.numpy())
    assert np.array_equal(simulator._one_pass(z, ["pk2"]), outcomes[:, 4:5].numpy())


def test_one_pass_pickles_and_gives_the_same_numbers_in_worker_processes(simulators):
    x = {kind: torch.from_numpy(states(simulators[kind], 300, margin=0.1)) for kind in KINDS}
    here = [simulators[kind].outcomes(x[kind]) for kind in KINDS]
    for kind, outcomes in zip(KINDS, here, strict=True):
        assert torch.equal(pickle.loads(pickle.dumps(simulators[kind])).outcomes(x[kind]), outcomes)
    there = Parallel(n_jobs=2)(delayed(simulators[kind].outcomes)(x[kind]) for kind in KINDS)
    assert all(torch.equal(a, b) for a, b in zip(there, here, strict=True))


# What one pass reads of the libraries' fitted models (pushpath.surrogate.one_pass's
# docstring): these fail, naming the attribute, when an upgrade moves it.


def test_the_thin_plate_internals_one_pass_reads(simulators):
    z = simulators["thin_plate"]._normalise(states(simulators["thin_plate"], 30, margin=0.3))
    for name in NAMES:
        model = simulators["thin_plate"].models[name]
        assert isinstance(model, RBFInterpolator) and model.neighbors is None
        points, width = model.y.shape[0], model.d.reshape(len(model.y), -1).shape[1]
        monomials = model.powers.shape[0]
        assert model._shift.shape == (3,) and model._scale.shape == (3,)
        assert model._coeffs.shape == (points + monomials, width)
        assert callable(_rbfinterp_pythran._build_evaluation_coefficients)
        matrix = thin_plate_matrix(z, thin_plate_terms(model))
        assert matrix.shape == (len(z), points + monomials)
        expected = model(z).reshape(len(z), -1)
        assert_close(matrix @ model._coeffs, expected, np.abs(matrix) @ np.abs(model._coeffs))


def test_the_gp_internals_one_pass_reads(simulators):
    simulator = simulators["gp"]
    z = simulator._normalise(states(simulator, 30, margin=0.3))
    for name in NAMES:
        model = simulator.models[name]
        width = model.alpha_.reshape(len(model.X_train_), -1).shape[1]
        assert np.shape(model._y_train_mean) == (width,)
        assert np.shape(model._y_train_std) == (width,)
        terms = gp_terms(model)
        kernel = model.kernel_.k1(z, model.X_train_)
        expected = model.predict(z).reshape(len(z), -1)
        magnitude = terms.output_std * (np.abs(kernel) @ np.abs(terms.weights))
        assert_close(
            terms.output_std * (kernel @ terms.weights) + terms.output_mean, expected, magnitude
        )


def test_a_missing_internal_names_itself(simulators):
    model = copy.copy(simulators["thin_plate"].models["visual"])
    del model._coeffs
    with pytest.raises(AttributeError, match="no '_coeffs' any more: pushpath.surrogate.one_pass"):
        thin_plate_terms(model)


def test_one_pass_refuses_models_it_cannot_evaluate(simulators):
    z = np.random.default_rng(0).uniform(-1, 1, (40, 3))
    y = np.sin(z).sum(1, keepdims=True)
    with pytest.raises(ValueError, match="neighbors=None"):
        OnePassThinPlate({"a": RBFInterpolator(z, y, neighbors=10)})
    with pytest.raises(ValueError, match="do not share one evaluation matrix"):
        OnePassThinPlate({"a": RBFInterpolator(z, y), "b": RBFInterpolator(z[:-1], y[:-1])})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        matern = GaussianProcessRegressor(ConstantKernel() * Matern() + WhiteKernel()).fit(z, y)
        rbf = GaussianProcessRegressor(ConstantKernel() * RBF([1.0] * 3) + WhiteKernel())
        rbf.fit(z, y)
    with pytest.raises(ValueError, match="constant x RBF \\+ white"):
        OnePassGP({"a": matern})
    expected = rbf.predict(z).reshape(-1, 1)
    kernel = np.abs(rbf.kernel_.k1(z, rbf.X_train_))
    magnitude = gp_terms(rbf).output_std * (kernel @ np.abs(rbf.alpha_))
    assert_close(OnePassGP({"a": rbf})(z, ["a"]), expected, magnitude)
