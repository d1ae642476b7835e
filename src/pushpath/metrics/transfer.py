"""Closing the loop: learned push paths executed in the physics scene.

The study's frame is experiments -> data -> simulator -> RL -> back to the
manipulation system. For each learner, the noise-free push path of its policy
mean on the RBFN simulator (:func:`pushpath.agents.mean_path`) is H directions
``(theta, alpha)``; each is clipped to the task's action box (as the simulator
does), converted to deg and followed for ``P_max / H`` mm in the pybullet
scene (:meth:`pushpath.scene.PushScene.push_path`). Compared per learner:

- ``achieved``: the scene's ``V_r`` after the path and ``r_stepV = V_r . V_r'``;
- ``predicted``: the RBFN's ``V_r`` and ``r_stepV`` at the simulator's final state;
- ``straight``: the best straight push of the density grid, the largest
  ``r_stepV`` over valid grid pushes at the longest length (mean over repeats),
  from the data set (:func:`best_straight_push`).

The simulator's final state is the cumulative displacement converted to push
parameters *and clipped to the measured range after every step*; the scene
executes the unclipped path. They agree unless the clip was active
(``sim_clipped``; only alpha can leave the box, when tilted segments add up).
Units: deg, mm.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
import torch

from ..agents import TrainingResult, mean_path
from ..scene import PushScene
from ..scene.geometry import direction, push_params

VISUAL = ("roll_deg", "pitch_deg", "yaw_deg")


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


def best_straight_push(frame: pd.DataFrame, desired_rotation: Sequence[float]) -> dict:
    """The density grid's best straight push for ``V_r'``: theta, alpha, length, V_r, r_stepV.

    ``frame``: the density-push data set (theta_deg, alpha_deg, length_mm,
    roll/pitch/yaw_deg, valid). Valid pushes at the longest length, averaged
    over repeats; the direction with the largest ``V_r . V_r'`` (unit ``V_r'``).
    """
    desired = np.asarray(desired_rotation, float)
    desired = desired / np.linalg.norm(desired)
    valid = frame[frame["valid"].astype(bool)]
    longest = valid[valid["length_mm"] == valid["length_mm"].max()]
    means = longest.groupby(["theta_deg", "alpha_deg", "length_mm"], as_index=False)[
        list(VISUAL)
    ].mean()
    means["r_stepV"] = means[list(VISUAL)].to_numpy() @ desired
    best = means.loc[means["r_stepV"].idxmax()]
    return {
        key: float(best[key]) for key in ("theta_deg", "alpha_deg", "length_mm", *VISUAL, "r_stepV")
    }


def transfer_table(
    scene: PushScene,
    task,
    result: TrainingResult,
    frame: pd.DataFrame,
    learners: Sequence[int] | None = None,
) -> pd.DataFrame:
    """One row per learner: its learned path executed in ``scene`` vs the RBFN and the grid.

    ``task``: the :class:`~pushpath.surrogate.RBFNPushTask` the learners trained on;
    ``result``: their :class:`~pushpath.agents.TrainingResult`; ``frame``: the
    density data set (for the best straight push); ``learners``: indices (default all).
    """
    index = list(range(len(result.learners))) if learners is None else list(learners)
    directions, finals = learned_directions(task, result.policy, result.params[index])
    desired = task.desired.numpy()
    straight = best_straight_push(frame, desired)
    final_states = torch.as_tensor(finals, dtype=torch.float64)
    predicted = task.surrogate.visual(final_states).numpy()
    rows = []
    for row, i in enumerate(index):
        pushed = scene.push_path([tuple(d) for d in directions[row]], task.step_mm)
        achieved = np.asarray(pushed.visual_rotvec_deg, float)
        cumulative = cumulative_push(directions[row], task.step_mm)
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
                "valid": pushed.valid,
                "reason": pushed.reason,
            }
        )
    table = pd.DataFrame(rows)
    table["achieved_minus_predicted"] = table["achieved_r_stepV"] - table["predicted_r_stepV"]
    table["achieved_minus_straight"] = table["achieved_r_stepV"] - table["straight_r_stepV"]
    return table
