"""Radial basis function network: phi_j(x) = exp(-beta ||x - mu_j||^2), y = Phi w + b.

Inputs are push parameters ``[theta_deg, alpha_deg, length_mm]``, normalised
to [-1, 1] per dimension by the measured range before the basis is applied,
so one ``beta`` fits all three. The fit is closed form: k-means centres,
then ridge least squares for the weights and bias; an optional gradient
fine-tuning of all parameters (centres, log beta, weights) follows.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import torch
from scipy.cluster.vq import kmeans2
from torch import nn


class RBFN(nn.Module):
    """An RBF network from push parameters ``(B, 3)`` to outputs ``(B, n_out)``.

    Buffers/parameters: ``low``, ``high`` ``(3,)`` (input range), ``centres``
    ``(J, 3)`` (normalised units), ``log_beta`` ``()``, ``weights`` ``(J, n_out)``,
    ``bias`` ``(n_out,)``. All float64.
    """

    def __init__(
        self, centres: torch.Tensor, beta: float, n_out: int, low: torch.Tensor, high: torch.Tensor
    ) -> None:
        super().__init__()
        dtype = torch.float64
        self.register_buffer("low", torch.as_tensor(low, dtype=dtype).clone())
        self.register_buffer("high", torch.as_tensor(high, dtype=dtype).clone())
        self.centres = nn.Parameter(torch.as_tensor(centres, dtype=dtype).clone())
        self.log_beta = nn.Parameter(torch.tensor(float(np.log(beta)), dtype=dtype))
        self.weights = nn.Parameter(torch.zeros(len(centres), n_out, dtype=dtype))
        self.bias = nn.Parameter(torch.zeros(n_out, dtype=dtype))

    @property
    def beta(self) -> float:
        return float(self.log_beta.exp())

    def normalise(self, x: torch.Tensor) -> torch.Tensor:
        """Push parameters ``(B, 3)`` -> [-1, 1]^3 over the measured range."""
        return 2.0 * (x - self.low) / (self.high - self.low) - 1.0

    def features(self, x: torch.Tensor) -> torch.Tensor:
        """Basis activations ``(B, J)`` of push parameters ``(B, 3)``."""
        z = self.normalise(x)
        # ||z - mu||^2 expanded: cheaper than cdist for small J, and differentiable
        sq = (z * z).sum(-1, keepdim=True) - 2.0 * z @ self.centres.T + (self.centres**2).sum(-1)
        return torch.exp(-self.log_beta.exp() * sq.clamp_min(0.0))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.features(x) @ self.weights + self.bias


@dataclass(frozen=True)
class RBFNHyper:
    """Hyper-parameters of one fit."""

    n_centres: int
    beta: float
    ridge: float


def kmeans_centres(z: np.ndarray, n_centres: int, seed: int) -> np.ndarray:
    """``n_centres`` k-means centres ``(J, 3)`` of normalised inputs ``z`` ``(N, 3)``, seeded.

    With as many centres as distinct inputs, the inputs themselves are the centres.
    """
    unique = np.unique(z, axis=0)
    if n_centres >= len(unique):
        return unique
    centres, _ = kmeans2(z, n_centres, seed=np.random.default_rng(seed), minit="++")
    return centres


def normalised_inputs(x: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Push parameters ``x`` ``(N, 3)`` in the network's [-1, 1]^3 units ``(N, 3)``."""
    probe = RBFN(torch.zeros(1, 3), 1.0, 1, torch.as_tensor(low), torch.as_tensor(high))
    return probe.normalise(torch.as_tensor(x, dtype=torch.float64)).numpy()


def design_matrix(model: RBFN, x: torch.Tensor) -> torch.Tensor:
    """``[Phi, 1]`` ``(N, J + 1)`` of push parameters ``(N, 3)``: basis, then a bias column."""
    return torch.cat([model.features(x), torch.ones(len(x), 1, dtype=torch.float64)], 1)


def ridge_factor(gram: torch.Tensor, ridge: float) -> tuple[torch.Tensor, torch.Tensor]:
    """LU factors of ``gram + ridge I'`` (``I'``: the identity without its bias entry).

    ``gram`` ``(J + 1, J + 1)`` is ``D^T D`` of a design matrix ``D`` (:func:`design_matrix`);
    the bias is not shrunk. One factorisation serves every target fitted on ``D``.
    """
    with torch.no_grad():
        penalty = torch.eye(gram.shape[1], dtype=torch.float64) * ridge
        penalty[-1, -1] = 0.0
        return torch.linalg.lu_factor(gram + penalty)


def set_ridge_solution(
    model: RBFN, factor: tuple[torch.Tensor, torch.Tensor], rhs: torch.Tensor
) -> RBFN:
    """Set ``model``'s weights and bias to the ridge solution for ``rhs = D^T y`` ``(J + 1, K)``.

    ``factor`` is :func:`ridge_factor`'s; LU-factor then LU-solve is what
    ``torch.linalg.solve`` does, so the weights are those of solving directly.
    """
    with torch.no_grad():
        solution = torch.linalg.lu_solve(*factor, rhs)
        model.weights.copy_(solution[:-1])
        model.bias.copy_(solution[-1])
    return model


def fit_rbfn(
    x: np.ndarray, y: np.ndarray, hyper: RBFNHyper, low: np.ndarray, high: np.ndarray, seed: int = 0
) -> RBFN:
    """Closed-form fit: k-means centres, then ridge least squares of ``[Phi, 1] [w; b] = y``.

    ``x`` ``(N, 3)`` push parameters, ``y`` ``(N, n_out)`` targets. The bias is
    not penalised. Deterministic for a given seed.
    """
    return fit_rbfns(x, {"y": y}, {"y": hyper}, low, high, seed)["y"]


def fit_rbfns(
    x: np.ndarray,
    targets: Mapping[str, np.ndarray],
    hypers: Mapping[str, RBFNHyper],
    low: np.ndarray,
    high: np.ndarray,
    seed: int = 0,
) -> dict[str, RBFN]:
    """:func:`fit_rbfn` of each target set ``(N, K)`` on the same inputs, with its own hyper.

    The k-means centres (which depend only on ``x``, ``n_centres`` and the seed) are
    computed once per distinct ``n_centres``: the networks are those of separate fits.
    """
    x_t = torch.as_tensor(x, dtype=torch.float64)
    z = normalised_inputs(x, low, high)
    centres = {n: kmeans_centres(z, n, seed) for n in {h.n_centres for h in hypers.values()}}
    models = {}
    for name, y in targets.items():
        hyper = hypers[name]
        y_t = torch.as_tensor(y, dtype=torch.float64).reshape(len(x_t), -1)
        model = RBFN(torch.as_tensor(centres[hyper.n_centres]), hyper.beta, y_t.shape[1], low, high)
        with torch.no_grad():
            design = design_matrix(model, x_t)
            factor = ridge_factor(design.T @ design, hyper.ridge)
            models[name] = set_ridge_solution(model, factor, design.T @ y_t)
    return models


def finetune(
    model: RBFN, x: np.ndarray, y: np.ndarray, ridge: float, epochs: int, lr: float = 1e-2
) -> RBFN:
    """Full-batch Adam on all parameters (centres, beta, weights, bias), same ridge on w."""
    if epochs <= 0:
        return model
    x_t = torch.as_tensor(x, dtype=torch.float64)
    y_t = torch.as_tensor(y, dtype=torch.float64).reshape(len(x_t), -1)
    optimiser = torch.optim.Adam(model.parameters(), lr=lr)
    for _ in range(epochs):
        optimiser.zero_grad()
        residual = model(x_t) - y_t
        loss = (residual**2).sum() + ridge * (model.weights**2).sum()
        loss.backward()
        optimiser.step()
    return model
