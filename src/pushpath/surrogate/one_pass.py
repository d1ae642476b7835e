"""A regressor simulator's approximator groups evaluated in one pass per call.

A :class:`~pushpath.surrogate.backends.RegressorSimulator` holds one fitted model per group
(visual: roll, pitch, yaw; then pk1, pk2, pk4), all fitted on the same normalised training
inputs (:func:`~pushpath.surrogate.backends.stacked`). Evaluated one after another, the
models repeat work that does not depend on the group:

- thin plate (scipy's ``RBFInterpolator``): the evaluation matrix of the query points
  against the training points (kernel and polynomial terms) depends on the points, kernel,
  epsilon, polynomial degree and the polynomial's shift and scale (derived from the
  points), not on the group's data. :class:`OnePassThinPlate` builds it once per call with
  scipy's own routine and applies each group's coefficients to it, as scipy would.
- GP (scikit-learn's constant x anisotropic RBF + white, :func:`~.baselines.fit_gp`): each
  group has its own length scales, so its own distances (scipy's ``cdist``, as
  scikit-learn's RBF computes them). :class:`OnePassGP` skips the kernel objects' per-call
  copies and constant-filled matrices and takes the exponential of every group's
  distances in one in-place numpy ``exp``, scikit-learn's own steps on the same numbers.
  Torch's ``exp`` would be 2-3 times faster per element on this repo's AVX2 machine, but
  it differs from numpy's by up to one unit in the last place, and the simulator's
  outputs are kept bit for bit (benchmarks/bench_one_pass.py measures both).

Library internals read here, and only here
------------------------------------------
One pass needs what a fitted model keeps privately. :func:`thin_plate_terms`,
:func:`thin_plate_matrix` and :func:`gp_terms` read it (written against scipy 1.17 and
scikit-learn 1.9); tests/surrogate/test_one_pass.py fails, naming the attribute, if an
upgrade moves any of it:

- ``RBFInterpolator``: ``_coeffs`` ``(P + R, K)``, ``_shift`` and ``_scale`` ``(3,)``
  (scipy calls them private "since they do not always exist": they do without
  ``neighbors``, which these fits never set), and the compiled evaluation routine
  ``scipy.interpolate._rbfinterp_pythran._build_evaluation_coefficients`` its ``__call__``
  runs;
- ``GaussianProcessRegressor``: ``_y_train_mean`` and ``_y_train_std`` ``(K,)``, the
  output normalisation ``predict`` undoes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy.spatial.distance import cdist

if TYPE_CHECKING:  # imported where used: a process that never fits nor loads one skips them
    from scipy.interpolate import RBFInterpolator
    from sklearn.gaussian_process import GaussianProcessRegressor

GP_BLOCK_ROWS = 1024
"""Query rows per GP block: bounds the kernel values (4 groups x 1024 rows x ~500 training
points: 16 MB) whatever the batch (CEM asks for 10,000 rows)."""
SCIPY_MEMORY_BUDGET = 1_000_000
"""Floats of evaluation matrix scipy's ``RBFInterpolator.__call__`` builds at once (for
batches below about budget / 3 rows): :class:`OnePassThinPlate` splits a batch into the
same blocks, so every row meets the same BLAS call as in ``model(z)`` and the outputs are
the same bits (measured: benchmarks/bench_one_pass.py). Only the bits depend on it."""


def _private(model, name: str):
    try:
        return getattr(model, name)
    except AttributeError:
        raise AttributeError(
            f"{type(model).__name__} has no {name!r} any more: pushpath.surrogate.one_pass "
            "reads it (written against scipy 1.17 and scikit-learn 1.9); update it"
        ) from None


@dataclass(frozen=True)
class ThinPlateTerms:
    """What a fitted ``RBFInterpolator`` evaluates with (``P`` training points, ``R``
    monomials, ``K`` outputs)."""

    points: np.ndarray
    """``(P, 3)``"""
    kernel: str
    epsilon: float
    powers: np.ndarray
    """``(R, 3)`` int: the monomials' exponents."""
    shift: np.ndarray
    """``(3,)``: the polynomial domain's shift."""
    scale: np.ndarray
    """``(3,)``: and scale."""
    coefficients: np.ndarray
    """``(P + R, K)``: of the kernel terms, then the monomials."""

    def same_matrix(self, other: ThinPlateTerms) -> bool:
        """Whether ``other``'s evaluation matrix is this one's (all but the coefficients)."""
        return (
            self.kernel == other.kernel
            and self.epsilon == other.epsilon
            and all(
                np.array_equal(getattr(self, name), getattr(other, name))
                for name in ("points", "powers", "shift", "scale")
            )
        )


def thin_plate_terms(model: RBFInterpolator) -> ThinPlateTerms:
    """The evaluation terms of a fitted global (``neighbors=None``) interpolant."""
    if model.neighbors is not None:
        raise ValueError("one pass evaluates global interpolants only (neighbors=None)")
    return ThinPlateTerms(
        points=model.y,
        kernel=model.kernel,
        epsilon=model.epsilon,
        powers=model.powers,
        shift=_private(model, "_shift"),
        scale=_private(model, "_scale"),
        coefficients=_private(model, "_coeffs"),
    )


def thin_plate_matrix(z: np.ndarray, terms: ThinPlateTerms) -> np.ndarray:
    """scipy's evaluation matrix ``(B, P + R)`` of query points ``z (B, 3)``: the kernel of
    each training point, then each monomial; the interpolant is it times the coefficients."""
    from scipy.interpolate import _rbfinterp_pythran

    return _rbfinterp_pythran._build_evaluation_coefficients(
        z, terms.points, terms.kernel, terms.epsilon, terms.powers, terms.shift, terms.scale
    )


@dataclass(frozen=True)
class GPTerms:
    """What a fitted constant x RBF + white GP's mean is made of (``N`` training points,
    ``K`` outputs): ``output_std * (constant * exp(-d / 2) @ weights) + output_mean``, ``d``
    the squared distances ``(B, N)`` of the inputs divided by the length scales."""

    train_inputs: np.ndarray
    """``(N, 3)``"""
    constant: float
    length_scales: np.ndarray
    """``(3,)``, or ``()`` for an isotropic RBF."""
    weights: np.ndarray
    """``(N, K)``: ``alpha_``."""
    output_mean: np.ndarray
    """``(K,)``"""
    output_std: np.ndarray
    """``(K,)``"""


def gp_output_scaling(model: GaussianProcessRegressor) -> tuple[np.ndarray, np.ndarray]:
    """``(mean, std)`` ``(K,)``: ``predict`` returns ``std * normalised mean + mean``."""
    return _private(model, "_y_train_mean"), _private(model, "_y_train_std")


def gp_terms(model: GaussianProcessRegressor) -> GPTerms:
    """The mean's terms of a GP fitted by :func:`~.baselines.fit_gp`; other kernels raise."""
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, Product, Sum, WhiteKernel

    kernel = model.kernel_
    try:
        parts = (kernel, kernel.k1, kernel.k1.k1, kernel.k1.k2, kernel.k2)
    except AttributeError:  # not a sum of two kernels, the first a product
        parts = ()
    # types exactly: scikit-learn's Matern is a subclass of RBF
    if tuple(type(part) for part in parts) != (Sum, Product, ConstantKernel, RBF, WhiteKernel):
        raise ValueError(f"one pass evaluates a constant x RBF + white kernel, not {kernel}")
    mean, std = gp_output_scaling(model)
    return GPTerms(
        train_inputs=model.X_train_,
        constant=float(kernel.k1.k1.constant_value),
        length_scales=np.squeeze(kernel.k1.k2.length_scale).astype(float),  # as sklearn's RBF
        weights=model.alpha_.reshape(len(model.X_train_), -1),
        output_mean=np.atleast_1d(mean),
        output_std=np.atleast_1d(std),
    )


def _in_blocks(z: np.ndarray, rows: int, width: int, evaluate) -> np.ndarray:
    """``evaluate(block (b, 3)) -> (b, width)`` over ``z (B, 3)``, ``rows`` rows at a time."""
    z = np.ascontiguousarray(z, dtype=np.float64)
    if len(z) <= rows:
        return evaluate(z)
    out = np.empty((len(z), width))
    for start in range(0, len(z), rows):
        out[start : start + rows] = evaluate(z[start : start + rows])
    return out


class OnePassThinPlate:
    """Every group's thin-plate interpolant from one evaluation matrix per call.

    ``models``: group name -> fitted ``RBFInterpolator`` ``(3,) -> (K,)``, all with one
    evaluation matrix (the simulator's: the same training points and kernel); each group's
    output is that matrix times its own coefficients, the product scipy's ``__call__``
    computes on the blocks it computes them on (:data:`SCIPY_MEMORY_BUDGET`), so equal to
    ``model(z)`` (tests/surrogate/test_one_pass.py; bit for bit as measured by
    benchmarks/bench_one_pass.py).
    """

    def __init__(self, models: dict[str, RBFInterpolator]) -> None:
        terms = {name: thin_plate_terms(model) for name, model in models.items()}
        self.matrix_terms = next(iter(terms.values()))
        if not all(t.same_matrix(self.matrix_terms) for t in terms.values()):
            raise ValueError("the interpolants do not share one evaluation matrix")
        self.coefficients = {name: t.coefficients for name, t in terms.items()}
        matrix_columns = len(self.matrix_terms.points) + len(self.matrix_terms.powers)
        self.block_rows = SCIPY_MEMORY_BUDGET // matrix_columns + 1  # scipy's chunk

    def __call__(self, z: np.ndarray, names: Sequence[str]) -> np.ndarray:
        """The outputs ``(B, sum of K)`` of groups ``names`` (in order) at normalised inputs
        ``z (B, 3)``."""
        coefficients = [self.coefficients[name] for name in names]

        def evaluate(block: np.ndarray) -> np.ndarray:
            matrix = thin_plate_matrix(block, self.matrix_terms)
            return np.hstack([matrix @ c for c in coefficients])

        return _in_blocks(z, self.block_rows, sum(c.shape[1] for c in coefficients), evaluate)


class OnePassGP:
    """Every group's GP mean with one ``exp`` over all groups' kernel values per call.

    ``models``: group name -> ``GaussianProcessRegressor`` fitted by
    :func:`~.baselines.fit_gp` ``(3,) -> (K,)``. Each group's mean is scikit-learn's steps
    on its fitted terms (:class:`GPTerms`), its training inputs divided by its length
    scales once here; the kernel's ``exp`` is numpy's, as scikit-learn's.
    """

    def __init__(self, models: dict[str, GaussianProcessRegressor]) -> None:
        self.terms = {name: gp_terms(model) for name, model in models.items()}
        self.scaled_train_inputs = {
            name: t.train_inputs / t.length_scales for name, t in self.terms.items()
        }

    def __call__(self, z: np.ndarray, names: Sequence[str]) -> np.ndarray:
        """The means ``(B, sum of K)`` of groups ``names`` (in order) at normalised inputs
        ``z (B, 3)``."""
        groups = [(self.terms[name], self.scaled_train_inputs[name]) for name in names]
        constants = np.array([t.constant for t, _ in groups])[:, None, None]

        def evaluate(block: np.ndarray) -> np.ndarray:
            # (G, b, N): each group's squared scaled distances, then its kernel values in place
            kernel = np.empty((len(groups), len(block), len(groups[0][1])))
            for values, (terms, train) in zip(kernel, groups, strict=True):
                cdist(block / terms.length_scales, train, "sqeuclidean", out=values)
            np.multiply(kernel, -0.5, out=kernel)
            np.exp(kernel, out=kernel)
            np.multiply(kernel, constants, out=kernel)  # the constant kernel's product
            means = [
                t.output_std * (k @ t.weights) + t.output_mean
                for (t, _), k in zip(groups, kernel, strict=True)
            ]
            return np.hstack(means)

        width = sum(t.weights.shape[1] for t, _ in groups)
        return _in_blocks(z, GP_BLOCK_ROWS, width, evaluate)
