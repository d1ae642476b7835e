"""The study's episode return, in one place: :class:`StudyReturn`.

    r = sum_{t=1}^{H-1} gamma^(H-t) k^T r_step(x_t) + end_factor * r_stepV(x_H)

with ``r_step(x) = [r_stepV(x), r_stepH(x)]`` the step rewards of the state
after step t, and ``k`` the reward weights (visual only ``[1, 0]``,
visual-haptic ``[1, 1/100]``). Note the slide's discount ``gamma^(H-t)``
weights *late* steps most: the last intermediate step gets ``gamma``, the
first ``gamma^(H-1)``.

The learners, the envs (one reward a step), the offline optimum, PPO's
evaluation and the reports all read the return from here: its total
(:meth:`StudyReturn.total`), the reward an env hands out at step t
(:meth:`StudyReturn.step_reward`, which sums over an episode to the total) and
its three terms (:meth:`StudyReturn.terms`: visual intermediate, haptic
intermediate, end).

Units. The tasks hand out ``r_stepV`` in degrees (the AprilTag's and the RBFN's unit) and
``r_stepH`` in PDC counts. A reward config's ``visual_unit`` says in which unit ``r_stepV``
enters the return: ``'deg'`` (the default, the data's unit) leaves ``k_V`` and
``end_factor``; ``'rad'`` multiplies them by pi/180 (:func:`return_weights`). REINFORCE's and
eNAC's ``alpha g_n`` updates are linear in the return, so for the visual reward the unit is
a step size in disguise: returns in rad train exactly as returns in deg with alpha / 57.3.
Build a return from a reward config only through :meth:`StudyReturn.of_reward` (or
:func:`return_weights`), so the unit is never forgotten.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import torch

from .protocol import DTYPE

VISUAL_UNITS = {"deg": 1.0, "rad": math.pi / 180.0}
"""Factor from the tasks' r_stepV (deg) to each ``reward.visual_unit``."""


def return_weights(reward: Any) -> tuple[list[float], float]:
    """``(k, end_factor)`` of a reward config with ``r_stepV`` in ``reward.visual_unit``.

    ``reward``: a :class:`~pushpath.config.RewardConfig` (``k``, ``end_factor``,
    ``visual_unit``); for 'rad', ``[k_V, k_H] -> [k_V pi/180, k_H]`` and ``end_factor ->
    end_factor pi/180`` (the haptic term is in PDC counts in either reading).
    """
    try:
        scale = VISUAL_UNITS[reward.visual_unit]
    except KeyError:
        raise ValueError(
            f"reward.visual_unit={reward.visual_unit!r}: use one of {sorted(VISUAL_UNITS)}"
        ) from None
    k_visual, k_haptic = (float(v) for v in reward.k)
    return [scale * k_visual, k_haptic], scale * float(reward.end_factor)


@dataclass(frozen=True)
class ReturnTerms:
    """The three terms of the study's return ``(...)``; their sum is the total (up to round-off).

    ``visual = sum_{t<H} gamma^(H-t) k_V r_stepV(x_t)``,
    ``haptic = sum_{t<H} gamma^(H-t) k_H r_stepH(x_t)``,
    ``end = end_factor r_stepV(x_H)``.
    """

    visual: torch.Tensor
    haptic: torch.Tensor
    end: torch.Tensor


@dataclass(frozen=True)
class StudyReturn:
    """The study's return for reward weights ``k``, discount ``gamma`` and ``end_factor``.

    ``k`` is ``(2,)`` = ``[k_V, k_H]`` for one reward condition, or ``(*batch, 2)``
    for one condition per batch entry, broadcast against the leading dimensions
    ``step_rewards.shape[:-2]`` of the step rewards it is applied to (e.g.
    ``(L, 1, 2)`` for ``L`` learners' ``(L, E, H, 2)`` episodes). Float64.
    """

    k: torch.Tensor
    gamma: float
    end_factor: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "k", torch.as_tensor(self.k, dtype=DTYPE))
        object.__setattr__(self, "gamma", float(self.gamma))
        object.__setattr__(self, "end_factor", float(self.end_factor))

    @classmethod
    def from_config(cls, cfg: Any) -> StudyReturn:
        """The return of a composed config: its reward (:meth:`of_reward`) and ``agent.gamma``."""
        return cls.of_reward(cfg.reward, cfg.agent.gamma)

    @classmethod
    def of_reward(cls, reward: Any, gamma: float) -> StudyReturn:
        """The return of a reward config (:func:`return_weights`: its unit applied)."""
        k, end_factor = return_weights(reward)
        return cls(k, gamma, end_factor)

    def weights(self, horizon: int) -> torch.Tensor:
        """Discount of each step t = 1..H for the intermediate terms: ``(H,)``, last entry 0.

        Entry t-1 is ``gamma^(H-t)`` for t < H; the last step only enters through r_end.
        """
        t = torch.arange(1, horizon + 1, dtype=DTYPE)
        weights = self.gamma ** (horizon - t)
        weights[-1] = 0.0
        return weights

    def total(self, step_rewards: torch.Tensor) -> torch.Tensor:
        """Episode returns ``(...)`` of step rewards ``(..., H, 2)``.

        ``step_rewards[..., t, :]`` are ``[r_stepV, r_stepH]`` of the state after step t + 1.
        """
        discount = self.weights(step_rewards.shape[-2]).to(step_rewards.dtype)
        weighted = (step_rewards * self.k.unsqueeze(-2)).sum(-1)  # (..., H): k^T r_step(x_t)
        return (weighted * discount).sum(-1) + self.end_factor * step_rewards[..., -1, 0]

    def terms(self, step_rewards: torch.Tensor) -> ReturnTerms:
        """The visual, haptic and end terms ``(...)`` of step rewards ``(..., H, 2)``."""
        discount = self.weights(step_rewards.shape[-2]).to(step_rewards.dtype)

        def intermediate(i: int) -> torch.Tensor:
            return self.k[..., i] * (step_rewards[..., i] * discount).sum(-1) + 0.0  # no -0.0

        return ReturnTerms(
            visual=intermediate(0),
            haptic=intermediate(1),
            end=self.end_factor * step_rewards[..., -1, 0],
        )

    def step_reward(self, step: int, horizon: int, rewards: torch.Tensor) -> torch.Tensor:
        """The reward ``(...)`` an env hands out at ``step`` (1-based) of ``horizon``.

        ``rewards`` ``(..., 2)`` = ``[r_stepV, r_stepH]`` of the state after the step:
        ``gamma^(H-t) k^T r_step(x_t)`` for t < H, ``end_factor r_stepV(x_H)`` at t = H,
        so that the undiscounted sum over an episode's H steps is :meth:`total`.
        """
        if not 1 <= step <= horizon:
            raise ValueError(f"step {step} is outside 1..{horizon}")
        rewards = torch.as_tensor(rewards, dtype=DTYPE)
        if step == horizon:
            return self.end_factor * rewards[..., 0]
        return self.weights(horizon)[step - 1] * (rewards * self.k).sum(-1)
