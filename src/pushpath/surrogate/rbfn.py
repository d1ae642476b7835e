"""Radial basis function network: phi_j(x) = exp(-beta ||x - mu_j||^2), y = Phi w + b.

Inputs are push parameters ``[theta_deg, alpha_deg, length_mm]``, normalised
to [-1, 1] per dimension by the measured range before the basis is applied,
so one ``beta`` fits all three. The fit is closed form: k-means centres,
then ridge least squares for the weights and bias; an optional gradient
fine-tuning of all parameters (centres, log beta, weights) follows.
"""

from __future__ import annotations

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


def fit_rbfn(
    x: np.ndarray, y: np.ndarray, hyper: RBFNHyper, low: np.ndarray, high: np.ndarray, seed: int = 0
) -> RBFN:
    """Closed-form fit: k-means centres, then ridge least squares of ``[Phi, 1] [w; b] = y``.

    ``x`` ``(N, 3)`` push parameters, ``y`` ``(N, n_out)`` targets. The bias is
    not penalised. Deterministic for a given seed.
    """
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
        penalty[-1, -1] = 0.0  # the bias is not shrunk
        solution = torch.linalg.solve(design.T @ design + penalty, design.T @ y_t)
        model.weights.copy_(solution[:-1])
        model.bias.copy_(solution[-1])
    return model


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
