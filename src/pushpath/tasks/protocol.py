"""The protocol between a batched push task and the learners.

A task simulates many independent episodes at once; the batch dimension
comes first. The learners (REINFORCE, eNAC) need nothing else, so any task
that follows this protocol works with them: the RBFN simulator of the study,
and the linear-Gaussian test problem of ``pushpath.tasks.lqr``.

All tensors are float64. ``B`` is the batch size (learners x episodes), ``S``
the state size, ``A`` the action size.

=========  ==============================  =====================================
method     input                           output
=========  ==============================  =====================================
reset      noise ``(B, S)``, standard      initial states ``(B, S)``
           normal (the caller draws it,
           so each learner owns its RNG)
step       states ``(B, S)``,              next states ``(B, S)``,
           actions ``(B, A)``              step rewards ``(B, 2)`` =
                                           ``[r_stepV(x'), r_stepH(x')]``
=========  ==============================  =====================================

Optional, together: ``advance(states, actions)``, the next states alone, and
``step_rewards(states)``, the step rewards ``(B, 2)`` of states, for a task whose next state
does not depend on its reward model (the push tasks: the fingertip's kinematics; the
linear-quadratic task). Where only ``r_stepV(x_H)`` counts, a caller then asks the reward
model at ``x_H`` only (:func:`pushpath.metrics.optimum.study_returns`).

Attributes: ``state_dim`` (S), ``action_dim`` (A), ``horizon`` (H steps per
episode), ``state_low`` / ``state_high`` ``(S,)`` (the bounds a policy uses to
normalise its input), ``action_low`` / ``action_high`` ``(A,)`` (actions are
clipped to these by the task; a policy's gradient is that of the unclipped
sample).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import torch

DTYPE = torch.float64
"""The dtype of every tensor a task takes and gives (and so of the learners' parameters)."""


@runtime_checkable
class BatchedTask(Protocol):
    """Many independent episodes of an episodic task, stepped together."""

    state_dim: int
    action_dim: int
    horizon: int
    state_low: torch.Tensor
    state_high: torch.Tensor
    action_low: torch.Tensor
    action_high: torch.Tensor

    def reset(self, noise: torch.Tensor) -> torch.Tensor:
        """Initial states ``(B, S)`` from standard-normal ``noise`` ``(B, S)``."""
        ...

    def step(
        self, states: torch.Tensor, actions: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Next states ``(B, S)`` and step rewards ``(B, 2)`` of the next states."""
        ...
