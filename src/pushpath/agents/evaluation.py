"""The task outcome of the noise-free policy mean on a fixed schedule: the primary criterion.

During training a :class:`Snapshots` keeps each learner's parameters after every
``every`` training episodes (and the initial ones, at 0). After training,
:func:`evaluation_frame` runs each kept policy's MEAN (no exploration noise) from the
nominal start ``x_0 = reset(0)``, one episode per learner and snapshot, and reads the
task outcome ``r_stepV(x_H)`` (deg). Evaluations are not training episodes: they draw no
noise and change nothing a learner does.

The evaluation at episode ``e`` is the policy in force after ``e`` training episodes:
REINFORCE updates after every episode; eNAC after every batch of ``m``, so a schedule
point inside a batch sees the parameters from before that batch's update.

The frame (one row per learner and evaluation):

=============  ======================================================================
column         meaning
=============  ======================================================================
agent          the agent's registered name
condition      reward condition
seed           the learner's seed
episode        training episodes completed when the evaluated policy was in force
visual_outcome r_stepV(x_H) of the noise-free mean path, deg (along V_r')
=============  ======================================================================
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import torch

from ..tasks import BatchedTask
from .rollout import mean_path

EVALUATION_COLUMNS = ["agent", "condition", "seed", "episode", "visual_outcome"]


def evaluation_episodes(every: int, budget: int) -> list[int]:
    """The schedule 0, every, 2 every, ... <= budget (empty for ``every = 0``)."""
    if every < 0:
        raise ValueError(f"eval_every={every} must be >= 0 (0: no evaluations)")
    return list(range(0, budget + 1, every)) if every else []


class Snapshots:
    """Parameters ``(L, P)`` of every learner at episodes 0, every, 2 every, ... <= budget."""

    def __init__(self, every: int, budget: int, initial_params: torch.Tensor) -> None:
        self.episodes = evaluation_episodes(every, budget)
        self.taken: list[torch.Tensor] = [initial_params.clone()] if every else []

    def advance(
        self, done_before: int, done_after: int, before: torch.Tensor, after: torch.Tensor
    ) -> None:
        """Training went from ``done_before`` to ``done_after`` episodes and the parameters
        from ``before`` to ``after`` (one update at the end of those episodes)."""
        for episode in self.episodes[len(self.taken) :]:
            if episode > done_after:
                break
            # inside the batch the old parameters were still in force
            self.taken.append((after if episode == done_after else before).clone())


def snapshot_fields(snapshots: Snapshots) -> dict:
    """The :class:`TrainingResult` fields of the snapshots kept: ``snapshot_episodes``
    and ``snapshots`` ``(n, L, P)`` (None when none were kept)."""
    if not snapshots.taken:
        return {"snapshot_episodes": (), "snapshots": None}
    return {
        "snapshot_episodes": tuple(snapshots.episodes[: len(snapshots.taken)]),
        "snapshots": torch.stack(snapshots.taken),
    }


@torch.inference_mode()  # nothing here is differentiated: skip autograd's bookkeeping
def evaluation_frame(result, task: BatchedTask) -> pd.DataFrame:
    """The evaluations of a :class:`~.learners.TrainingResult` trained with ``eval_every``
    (columns :data:`EVALUATION_COLUMNS`).

    Raises ValueError when the result was trained without ``eval_every``.
    """
    if result.snapshots is None:
        raise ValueError(
            f"{result.agent}: trained without evaluations; pass eval_every=metrics.eval_every "
            "to the trainer"
        )
    n_evals, n_learners = result.snapshots.shape[:2]
    flat = result.snapshots.reshape(n_evals * n_learners, -1)
    outcome = mean_path(task, result.policy, flat).step_rewards[:, 0, -1, 0]  # (n * L,)
    learners = result.learners
    return pd.DataFrame(
        {
            "agent": result.agent,
            "condition": list(learners.conditions) * n_evals,
            "seed": list(learners.seeds) * n_evals,
            "episode": np.repeat(np.asarray(result.snapshot_episodes, dtype=np.int64), n_learners),
            "visual_outcome": outcome.numpy(),
        }
    ).sort_values(["condition", "seed", "episode"], ignore_index=True)
