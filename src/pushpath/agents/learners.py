"""A batch of independent learners, their per-episode log, and divergence checks.

Learners differ by seed and by reward condition (reward weights ``k``); all
of them share the agent's hyperparameters and advance together as the
leading tensor dimension ``L``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
import torch

from ..files import write_csv_atomic
from ..tasks.returns import return_weights
from .policies import DTYPE, GaussianPolicy

LOG_COLUMNS = {
    "agent": "the agent's registered name ('reinforce', 'nac', ...)",
    "condition": "reward condition ('visual', 'visual_haptic')",
    "seed": "the learner's seed (its torch.Generator's)",
    "learner": "index of the learner in its batch",
    "episode": "episode number, 1-based",
    "update": "index of the parameter update the episode fed (REINFORCE: = episode)",
    "return": "the study's return of the episode",
    "visual_outcome": "r_stepV(x_H): the visual task outcome at the end of the episode",
    "haptic_outcome": "r_stepH(x_H): the haptic step reward at the end of the episode",
    "haptic_term": "the haptic part of the return, sum_k gamma^(H-k) k_H r_stepH(x_k)",
    "baseline": "REINFORCE: running-mean b after (incl.) the episode, see agents.reinforce; "
    "eNAC: the batch's b",
    "param_norm": "||theta|| of the parameters the episode was run with",
    "mean_action_<i>": "policy mean action i at the nominal start x_0 (rad on push tasks)",
}
"""The tidy log: one row per learner and episode; what each column holds."""


class DivergenceError(RuntimeError):
    """A learner's return or parameters became non-finite or exploded.

    Fields: ``learner`` (index in its batch), ``seed``, ``condition``, ``episode``
    (1-based, the episode the quantity belongs to), ``quantity`` (what diverged, e.g.
    ``'return'``, ``'parameter norm'``, ``'eligibility'``), ``value`` and, when a bound
    was passed, ``bound``; the message is rendered from them.
    """

    def __init__(
        self,
        learner: int,
        seed: int,
        condition: str,
        episode: int,
        quantity: str,
        value: float,
        bound: float | None = None,
    ):
        self.learner, self.seed, self.condition = learner, seed, condition
        self.episode, self.quantity, self.value, self.bound = episode, quantity, value, bound
        super().__init__(
            f"learner {learner} (seed {seed}, condition {condition!r}) diverged at "
            f"episode {episode}: {self.reason}"
        )

    @property
    def reason(self) -> str:
        """What diverged, as text: ``'return nan'``, ``'parameter norm 1.2e+03 ...'``."""
        if self.bound is None:
            return f"{self.quantity} {self.value}"
        return (
            f"{self.quantity} {self.value:.4g} after the update "
            f"(bound max_param_norm={self.bound:g})"
        )


@dataclass(frozen=True)
class Learners:
    """``L`` independent learners: seeds ``(L,)``, conditions ``(L,)``, ``k`` ``(L, 2)``."""

    seeds: tuple[int, ...]
    conditions: tuple[str, ...]
    reward_weights: torch.Tensor  # (L, 2)
    end_factor: float

    def __post_init__(self):
        if not len(self.seeds) == len(self.conditions) == self.reward_weights.shape[0]:
            raise ValueError("seeds, conditions and reward_weights must have one entry a learner")

    def __len__(self) -> int:
        return len(self.seeds)

    @classmethod
    def grid(cls, seeds: Sequence[int], rewards: Sequence) -> Learners:
        """Every seed under every reward condition (``RewardConfig``-like: name, k, end_factor,
        visual_unit; ``k`` and ``end_factor`` in the unit, :func:`~pushpath.tasks.return_weights`).

        Condition-major: the learners of ``rewards[0]`` first. All conditions
        must share ``end_factor`` (in the return's unit).
        """
        weights = [return_weights(r) for r in rewards]
        factors = {end_factor for _, end_factor in weights}
        if len(factors) != 1:
            raise ValueError(
                f"reward conditions must share end_factor and visual_unit, got {sorted(factors)}"
            )
        seeds = [int(s) for s in seeds]
        return cls(
            seeds=tuple(seeds * len(rewards)),
            conditions=tuple(r.name for r in rewards for _ in seeds),
            reward_weights=torch.tensor([k for k, _ in weights for _ in seeds], dtype=DTYPE),
            end_factor=factors.pop(),
        )

    def subset(self, index: Sequence[int]) -> Learners:
        """The learners at ``index``, as their own batch."""
        index = list(index)
        return Learners(
            seeds=tuple(self.seeds[i] for i in index),
            conditions=tuple(self.conditions[i] for i in index),
            reward_weights=self.reward_weights[index],
            end_factor=self.end_factor,
        )

    def generators(self) -> list[torch.Generator]:
        """One fresh ``torch.Generator`` per learner, seeded with its seed."""
        return [torch.Generator().manual_seed(seed) for seed in self.seeds]


@dataclass
class TrainingResult:
    """A finished batch: the tidy per-episode log and the parameters (inference tensors:
    the trainers run in torch's inference mode; clone one to update it in place or to
    differentiate through it)."""

    agent: str
    learners: Learners
    policy: GaussianPolicy
    initial_params: torch.Tensor  # (L, P)
    params: torch.Tensor  # (L, P) after the last update
    log: pd.DataFrame  # one row per learner and episode, LOG_COLUMNS
    snapshot_episodes: tuple[int, ...] = ()
    """Episodes of the parameter snapshots (trained with ``eval_every``; see .evaluation)."""
    snapshots: torch.Tensor | None = None
    """``(n, L, P)``: the parameters in force after each of ``snapshot_episodes``."""

    def learner(self, i: int) -> pd.DataFrame:
        """The log rows of learner ``i``."""
        return self.log[self.log["learner"] == i].reset_index(drop=True)


class EpisodeLog:
    """Preallocated per-episode columns ``(L, n_episodes)``, filled as training runs."""

    FIELDS = (
        "update",
        "return",
        "visual_outcome",
        "haptic_outcome",
        "haptic_term",
        "baseline",
        "param_norm",
    )

    def __init__(self, n_learners: int, n_episodes: int, action_dim: int):
        self.columns = {
            name: torch.full((n_learners, n_episodes), math.nan, dtype=DTYPE)
            for name in (*self.FIELDS, *(f"mean_action_{i}" for i in range(action_dim)))
        }
        self.action_dim = action_dim

    def record(
        self,
        episodes: slice,
        update: int,
        returns: torch.Tensor,
        step_rewards: torch.Tensor,
        haptic_term: torch.Tensor,
        baseline: torch.Tensor,
        params: torch.Tensor,
        start_action: torch.Tensor,
    ) -> None:
        """Store the E episodes at ``episodes``.

        Returns ``(L, E)``, step rewards ``(L, E, H, 2)``, haptic terms ``(L, E)``,
        baseline ``(L,)``, params ``(L, P)``, policy mean at the nominal start ``(L, A)``.
        """
        c = self.columns
        c["update"][:, episodes] = update
        c["return"][:, episodes] = returns
        c["visual_outcome"][:, episodes] = step_rewards[:, :, -1, 0]
        c["haptic_outcome"][:, episodes] = step_rewards[:, :, -1, 1]
        c["haptic_term"][:, episodes] = haptic_term
        c["baseline"][:, episodes] = baseline.unsqueeze(1)
        c["param_norm"][:, episodes] = torch.linalg.vector_norm(params, dim=1).unsqueeze(1)
        for i in range(self.action_dim):
            c[f"mean_action_{i}"][:, episodes] = start_action[:, i].unsqueeze(1)

    def frame(self, agent: str, learners: Learners) -> pd.DataFrame:
        """The tidy DataFrame: one row per learner and episode, learner-major."""
        n, n_episodes = self.columns["return"].shape
        index = torch.arange(n).repeat_interleave(n_episodes)
        data = {
            "agent": agent,
            "condition": [learners.conditions[i] for i in index.tolist()],
            "seed": [learners.seeds[i] for i in index.tolist()],
            "learner": index.numpy(),
            "episode": torch.arange(1, n_episodes + 1).repeat(n).numpy(),
        }
        for name, values in self.columns.items():
            data[name] = values.reshape(-1).numpy()
        frame = pd.DataFrame(data)
        frame["update"] = frame["update"].astype("int64")
        return frame


def check_divergence(
    learners: Learners,
    first_episode: int,
    returns: torch.Tensor,
    params: torch.Tensor,
    max_param_norm: float,
    eligibility: torch.Tensor | None = None,
) -> None:
    """Raise :class:`DivergenceError` naming the learner, seed, episode and quantity.

    ``returns (L, E)`` are episodes ``first_episode .. first_episode + E - 1``;
    ``params (L, P)`` are the parameters after the update that followed them;
    ``eligibility (L, E, P)``, when given, the episodes' summed scores (a non-finite
    one diverged too: eNAC's Fisher solve would otherwise report it as singular).
    """
    bad_return = ~torch.isfinite(returns)
    bad_eligibility = (
        torch.zeros_like(bad_return)
        if eligibility is None
        else ~torch.isfinite(eligibility).all(dim=-1)
    )
    norms = torch.linalg.vector_norm(params, dim=1)
    bad_params = ~torch.isfinite(params).all(dim=1) | (norms > max_param_norm)
    bound = None
    if bad_return.any():
        learner, offset = (int(v) for v in torch.nonzero(bad_return)[0])
        quantity, value = "return", returns[learner, offset].item()
    elif bad_eligibility.any():
        learner, offset = (int(v) for v in torch.nonzero(bad_eligibility)[0])
        quantity = "eligibility"
        value = torch.linalg.vector_norm(eligibility[learner, offset]).item()
    elif bad_params.any():
        learner, offset = int(torch.nonzero(bad_params)[0]), returns.shape[1] - 1
        quantity, value, bound = "parameter norm", norms[learner].item(), max_param_norm
    else:
        return
    raise DivergenceError(
        learner,
        learners.seeds[learner],
        learners.conditions[learner],
        first_episode + offset,
        quantity,
        value,
        bound,
    )


def save_log(log: pd.DataFrame, path: str | Path) -> Path:
    """Write the tidy log as CSV, atomically (a partial file never appears)."""
    return write_csv_atomic(Path(path), log)
