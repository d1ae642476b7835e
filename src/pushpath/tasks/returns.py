"""The study's episode return.

    r = sum_{k=1}^{H-1} gamma^(H-k) k^T r_step(x_k) + end_factor * r_stepV(x_H)

with ``r_step(x) = [r_stepV(x), r_stepH(x)]`` the step rewards of the state
after step k, and ``k`` the reward weights (visual only ``[1, 0]``,
visual-haptic ``[1, 1/100]``). Note the slide's discount ``gamma^(H-k)``
weights *late* steps most: the last intermediate step gets ``gamma``, the
first ``gamma^(H-1)``.
"""

from __future__ import annotations

import torch


def return_weights(horizon: int, gamma: float, dtype=torch.float64) -> torch.Tensor:
    """Discount of each step k = 1..H for the intermediate terms: ``(H,)``, last entry 0.

    Entry k-1 is ``gamma^(H-k)`` for k < H; the last step only enters through r_end.
    """
    k = torch.arange(1, horizon + 1, dtype=dtype)
    weights = gamma ** (horizon - k)
    weights[-1] = 0.0
    return weights


def study_return(
    step_rewards: torch.Tensor, k: torch.Tensor, gamma: float, end_factor: float
) -> torch.Tensor:
    """Episode returns ``(...)`` from step rewards ``(..., H, 2)`` and weights ``k`` ``(..., 2)``.

    ``step_rewards[..., t, :]`` are the rewards of the state after step t + 1.
    """
    horizon = step_rewards.shape[-2]
    discount = return_weights(horizon, gamma, step_rewards.dtype)
    weighted = (step_rewards * k.unsqueeze(-2)).sum(-1)  # (..., H): k^T r_step(x_t)
    return (weighted * discount).sum(-1) + end_factor * step_rewards[..., -1, 0]
