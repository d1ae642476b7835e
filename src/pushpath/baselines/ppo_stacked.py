"""The pieces of SB3's PPO that :mod:`.ppo_batched` stacks over learners: VecNormalize's
running statistics, the ``MlpPolicy`` network and its Gaussian, each for ``L`` learners
at once (learner first)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import torch
from torch import nn

from ..tasks import DTYPE

NORM_EPS = 1e-8  # VecNormalize's epsilon
LAYERS = {  # SB3's MlpPolicy: net_arch pi [64, 64], vf [64, 64], tanh; the name prefixes
    "pi": ("mlp_extractor.policy_net.0", "mlp_extractor.policy_net.2", "action_net"),
    "vf": ("mlp_extractor.value_net.0", "mlp_extractor.value_net.2", "value_net"),
}


class RunningMeanStd:
    """VecNormalize's running mean and variance for ``L`` learners at once (float64).

    ``mean``, ``var`` ``(L, *shape)``; every learner sees batches of one size, so ``count``
    is shared. :meth:`update` is SB3's ``RunningMeanStd.update_from_moments``.
    """

    def __init__(self, learners: int, shape: tuple[int, ...] = ()) -> None:
        self.mean = torch.zeros(learners, *shape, dtype=DTYPE)
        self.var = torch.ones(learners, *shape, dtype=DTYPE)
        self.count = 1e-4

    def update(self, batch: torch.Tensor) -> None:
        """Fold in ``batch`` ``(L, n, *shape)``: ``n`` new values per learner."""
        n = batch.shape[1]
        batch_mean, batch_var = batch.mean(1), batch.var(1, correction=0)
        delta = batch_mean - self.mean
        total = self.count + n
        m_2 = self.var * self.count + batch_var * n + delta.square() * self.count * n / total
        self.mean = self.mean + delta * n / total
        self.var = m_2 / total
        self.count = total

    def scale(self) -> torch.Tensor:
        """``sqrt(var + eps)``, VecNormalize's divisor."""
        return torch.sqrt(self.var + NORM_EPS)


class StackedActorCritic(nn.Module):
    """``L`` SB3 ``MlpPolicy`` networks as stacked parameters ``(L, ...)``, float32.

    ``params[name]``: SB3's parameter ``name`` of every learner, stacked; the order of
    SB3's ``policy.parameters()``.
    """

    def __init__(self, policies: Sequence[nn.Module]) -> None:
        super().__init__()
        names = [name for name, _ in policies[0].named_parameters()]
        self.names = names
        self.params = nn.ParameterList(
            nn.Parameter(torch.stack([dict(p.named_parameters())[n].detach() for p in policies]))
            for n in names
        )
        self._index = {name: i for i, name in enumerate(names)}

    def _param(self, name: str) -> torch.Tensor:
        return self.params[self._index[name]]

    def _head(self, obs: torch.Tensor, layers: tuple[str, ...]) -> torch.Tensor:
        hidden = obs
        for i, layer in enumerate(layers):
            weight, bias = self._param(f"{layer}.weight"), self._param(f"{layer}.bias")
            hidden = torch.baddbmm(bias[:, None, :], hidden, weight.transpose(1, 2))
            if i < len(layers) - 1:
                hidden = torch.tanh(hidden)
        return hidden

    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Action means ``(L, N, A)``, their std ``(L, 1, A)`` and values ``(L, N)`` of
        normalised observations ``(L, N, S)``."""
        mean = self._head(obs, LAYERS["pi"])
        std = self._param("log_std").exp()[:, None, :]
        return mean, std, self._head(obs, LAYERS["vf"])[..., 0]

    def norms(self) -> torch.Tensor:
        """Each learner's norm of all its parameters ``(L,)`` (the log's ``param_norm``)."""
        return torch.cat([p.detach().flatten(1) for p in self.params], dim=1).norm(dim=1)

    def clip_grad_norms_(self, max_norm: float) -> None:
        """``torch.nn.utils.clip_grad_norm_`` per learner: each learner's gradient scaled
        to norm at most ``max_norm``."""
        grads = [p.grad for p in self.params if p.grad is not None]
        per_param = torch.stack([g.flatten(1).norm(dim=1) for g in grads])  # (P, L)
        total = per_param.norm(dim=0)  # the norm of the per-parameter norms, as torch does
        coef = (max_norm / (total + 1e-6)).clamp(max=1.0)
        for g in grads:
            g.mul_(coef.view(-1, *[1] * (g.dim() - 1)))


def gaussian_log_prob(actions, mean, std) -> torch.Tensor:
    """``log N(actions; mean, std)`` summed over the action dims, as torch's ``Normal``."""
    log_density = (
        -((actions - mean) ** 2) / (2 * std**2) - std.log() - math.log(math.sqrt(2 * math.pi))
    )
    return log_density.sum(-1)
