"""The learned paths executed in the physics scene, against the RBFN and straight pushes
(the transfer table)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
import torch

from ..agents import TrainingResult, mean_path
from ..metrics.transfer import (
    VISUAL,
    best_straight_push,
)
from ..scene import PushScene
from ..scene.geometry import direction, push_params
from .search import straight_push_outcome


def learned_directions(task, policy, params: torch.Tensor) -> tuple[np.ndarray, np.ndarray]:
    """Directions ``(L, H, 2)`` deg of each learner's mean path, and its final states ``(L, 3)``.

    ``params`` ``(L, P)``; actions are clipped to the task's box as the simulator does.
    Final states are the simulator's ``[theta deg, alpha deg, P_l mm]``.
    """
    path = mean_path(task, policy, params)
    actions = torch.maximum(torch.minimum(path.actions[:, 0], task.action_high), task.action_low)
    return torch.rad2deg(actions).numpy(), path.states[:, 0, -1].numpy()


def cumulative_push(directions_deg: np.ndarray, step_mm: float) -> tuple[float, float, float]:
    """Push parameters ``(theta deg, alpha deg, P_l mm)`` of a path's cumulative displacement."""
    displacement = sum(direction(float(t), float(a)) * step_mm for t, a in directions_deg)
    return push_params(np.asarray(displacement))


def transfer_table(
    scene: PushScene,
    task,
    result: TrainingResult,
    frame: pd.DataFrame,
    learners: Sequence[int] | None = None,
    continuous: Mapping | None = None,
) -> pd.DataFrame:
    """One row per learner: its learned path executed in ``scene`` vs the RBFN and straight pushes.

    ``task``: the :class:`~pushpath.surrogate.RBFNPushTask` the learners trained on;
    ``result``: their :class:`~pushpath.agents.TrainingResult`; ``frame``: the
    density data set (for the best straight push); ``learners``: indices (default all);
    ``continuous``: the best continuous straight push (:attr:`StraightPushSearch.best`),
    which adds the ``continuous_*`` columns. Every row also executes the straight push
    along the path's end direction at ``P_max`` (``end_straight_*``) and the straight push
    to the path's executed end point (``same_end_*``; NaN if that point's direction is
    outside the scene's push range, which only a clipped path can reach).
    """
    index = list(range(len(result.learners))) if learners is None else list(learners)
    directions, finals = learned_directions(task, result.policy, result.params[index])
    desired = task.desired.numpy()
    straight = best_straight_push(frame, desired)
    final_states = torch.as_tensor(finals, dtype=torch.float64)
    predicted = task.surrogate.visual(final_states).numpy()
    physics = scene.cfg.physics
    rows = []
    for row, i in enumerate(index):
        pushed = scene.push_path([tuple(d) for d in directions[row]], task.step_mm)
        achieved = np.asarray(pushed.visual_rotvec_deg, float)
        cumulative = cumulative_push(directions[row], task.step_mm)
        end_straight = straight_push_outcome(
            scene, finals[row, 0], finals[row, 1], task.p_max_mm, desired
        )
        in_range = (
            physics.theta_range_deg[0] <= pushed.theta_deg <= physics.theta_range_deg[1]
            and physics.alpha_range_deg[0] <= pushed.alpha_deg <= physics.alpha_range_deg[1]
        )
        same_end = (
            straight_push_outcome(
                scene, pushed.theta_deg, pushed.alpha_deg, pushed.length_mm, desired
            )
            if in_range
            else {"r_stepV": np.nan, "valid": False}
        )
        rows.append(
            {
                "agent": result.agent,
                "condition": result.learners.conditions[i],
                "seed": result.learners.seeds[i],
                "learner": i,
                "sim_theta_deg": float(finals[row, 0]),
                "sim_alpha_deg": float(finals[row, 1]),
                "sim_length_mm": float(finals[row, 2]),
                "path_theta_deg": pushed.theta_deg,
                "path_alpha_deg": pushed.alpha_deg,
                "path_length_mm": pushed.length_mm,
                "sim_clipped": not np.allclose(finals[row], cumulative, atol=1e-6),
                **{f"predicted_{v}": float(predicted[row, j]) for j, v in enumerate(VISUAL)},
                "predicted_r_stepV": float(predicted[row] @ desired),
                **{f"achieved_{v}": float(achieved[j]) for j, v in enumerate(VISUAL)},
                "achieved_r_stepV": float(achieved @ desired),
                "straight_theta_deg": straight["theta_deg"],
                "straight_alpha_deg": straight["alpha_deg"],
                "straight_r_stepV": straight["r_stepV"],
                "end_straight_theta_deg": end_straight["theta_deg"],
                "end_straight_alpha_deg": end_straight["alpha_deg"],
                "end_straight_length_mm": end_straight["length_mm"],
                "end_straight_r_stepV": end_straight["r_stepV"],
                "end_straight_valid": end_straight["valid"],
                "same_end_r_stepV": same_end["r_stepV"],
                "same_end_valid": same_end["valid"],
                **(
                    {
                        "continuous_theta_deg": float(continuous["theta_deg"]),
                        "continuous_alpha_deg": float(continuous["alpha_deg"]),
                        "continuous_r_stepV": float(continuous["r_stepV"]),
                    }
                    if continuous is not None
                    else {}
                ),
                "valid": pushed.valid,
                "reason": pushed.reason,
            }
        )
    table = pd.DataFrame(rows)
    table["achieved_minus_predicted"] = table["achieved_r_stepV"] - table["predicted_r_stepV"]
    table["achieved_minus_straight"] = table["achieved_r_stepV"] - table["straight_r_stepV"]
    table["achieved_minus_end_straight"] = table["achieved_r_stepV"] - table["end_straight_r_stepV"]
    table["achieved_minus_same_end"] = table["achieved_r_stepV"] - table["same_end_r_stepV"]
    if continuous is not None:
        table["achieved_minus_continuous"] = table["achieved_r_stepV"] - table["continuous_r_stepV"]
        table["end_straight_minus_continuous"] = (
            table["end_straight_r_stepV"] - table["continuous_r_stepV"]
        )
    return table
