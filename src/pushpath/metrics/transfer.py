"""Closing the loop: learned push paths executed in the physics scene, against straight pushes.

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
  from the data set (:func:`best_straight_push`);
- ``end_straight``: one straight push at ``P_max`` along the path's end direction
  (the simulator's final ``theta, alpha``), executed in the scene;
- ``same_end``: one straight push to the path's executed end point (its cumulative
  push: same direction *and* length), executed in the scene;
- ``continuous``: the best straight push at ``P_max`` found in physics over continuous
  ``(theta, alpha)`` within the grid's bounds (:func:`best_continuous_straight_push`).

**Path independence of the study's simulator.** The RBFN task's state is the
cumulative push ``[theta, alpha, P_l]`` (:mod:`pushpath.surrogate.simulator`), and a
step only adds ``P_max / H`` along the action's direction to the cumulative
displacement: two action sequences with the same summed displacement reach the same
``x_H`` and so the same ``r_stepV(x_H)`` (tested; only the clip to the measured range,
when active on the way, can make them differ). The task outcome the study optimises is
therefore a function of the path's end point alone; the path shape enters only the
intermediate step rewards. That is the study's design and its limitation: in the
simulator, a path can do no better than the best straight push to a point within
``P_max``. Whether the *physics* rewards path shape is what ``same_end`` (same end
point, straight) and ``end_straight`` (same direction, full ``P_max``) measure.

The simulator's final state is the cumulative displacement converted to push
parameters *and clipped to the measured range after every step*; the scene
executes the unclipped path. They agree unless the clip was active
(``sim_clipped``; only alpha can leave the box, when tilted segments add up).
Units: deg, mm; differences ``a_minus_b`` are ``a - b`` of r_stepV in deg.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import torch
from scipy.optimize import minimize

from ..agents import TrainingResult, mean_path
from ..scene import PushScene
from ..scene.geometry import direction, push_params

VISUAL = ("roll_deg", "pitch_deg", "yaw_deg")
SWEEP, FROM_GRID, FROM_SWEEP = "sweep", "nelder_mead_from_grid", "nelder_mead_from_sweep"
"""The stages of the continuous search, as its evaluations table names them."""
PUSH_COLUMNS = ["theta_deg", "alpha_deg", "length_mm", *VISUAL, "r_stepV", "valid"]
"""One executed straight push (:func:`straight_push_outcome`)."""
INVALID_PUSH = 1e9
"""What Nelder-Mead minimises for an invalid push (grasp lost): worse than any -r_stepV deg,
finite so the simplex's spread stays a number."""
Bounds = tuple[tuple[float, float], tuple[float, float]]
"""``((theta_low, theta_high), (alpha_low, alpha_high))`` deg."""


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


def straight_push_outcome(
    scene: PushScene, theta_deg: float, alpha_deg: float, length_mm: float, desired: np.ndarray
) -> dict:
    """One straight push executed in ``scene`` from the saved grasp: :data:`PUSH_COLUMNS`.

    ``desired``: unit ``V_r'`` ``(3,)``; ``r_stepV = V_r . V_r'`` deg of the scene's visual source.
    """
    pushed = scene.push(float(theta_deg), float(alpha_deg), float(length_mm))
    rotation = np.asarray(pushed.visual_rotvec_deg, float)
    return {
        "theta_deg": float(theta_deg),
        "alpha_deg": float(alpha_deg),
        "length_mm": float(length_mm),
        **{v: float(rotation[j]) for j, v in enumerate(VISUAL)},
        "r_stepV": float(rotation @ desired),
        "valid": bool(pushed.valid),
    }


def sweep_nodes(bounds: Bounds, step_deg: float) -> list[tuple[float, float]]:
    """The ``(theta, alpha)`` lattice from the low bounds by ``step_deg`` (both ends kept)."""
    axes = [np.arange(low, high + 1e-9, step_deg) for low, high in bounds]
    return [(float(t), float(a)) for t in axes[0] for a in axes[1]]


def initial_simplex(start: Sequence[float], bounds: Bounds, step_deg: float) -> np.ndarray:
    """Nelder-Mead's first simplex ``(3, 2)``: ``start`` and one step along each angle,
    inwards where the outward step would leave ``bounds``."""
    simplex = np.array([start, start, start], float)
    for axis, (low, high) in enumerate(bounds):
        outward = simplex[0, axis] + step_deg
        simplex[axis + 1, axis] = outward if outward <= high else simplex[0, axis] - step_deg
        simplex[axis + 1, axis] = min(max(simplex[axis + 1, axis], low), high)
    return simplex


class _OutOfPushes(Exception):
    """A Nelder-Mead start used its ``straight_max_pushes``."""


def search_straight_push(
    evaluate: Callable[[float, float], dict], bounds: Bounds, start: Sequence[float], settings
) -> pd.DataFrame:
    """Every push of the continuous search for the largest ``r_stepV`` over ``(theta, alpha)``.

    ``evaluate(theta_deg, alpha_deg)`` executes one push and returns a row with at
    least ``r_stepV`` (deg) and ``valid``. First a sweep of ``bounds`` at
    ``settings.straight_sweep_step_deg``; then Nelder-Mead (scipy, bounded), once from
    ``start`` (the grid's best node) and once from the sweep's best node if that
    differs, each capped at exactly ``settings.straight_max_pushes`` pushes. Why: the
    physics response is piecewise smooth with kinks where the contacts change mode (on
    the main lobe r_stepV drops by 0.5 deg within 2.5 deg of theta past its peak), so a
    derivative-free simplex refines and the sweep guards against a basin the 15 deg grid
    misses; pushes cost ~0.02 s, so both are cheap. Invalid pushes (grasp lost) count as
    :data:`INVALID_PUSH`. Returns one row per push, in order: ``stage`` (:data:`SWEEP`,
    :data:`FROM_GRID`, :data:`FROM_SWEEP`), ``push`` (0, 1, ...) and the row's keys.
    """
    rows: list[dict] = []
    cap = settings.straight_max_pushes

    def run(stage: str, theta: float, alpha: float) -> float:
        if stage != SWEEP and sum(r["stage"] == stage for r in rows) >= cap:
            raise _OutOfPushes
        row = {"stage": stage, "push": len(rows), **evaluate(float(theta), float(alpha))}
        rows.append(row)
        return -row["r_stepV"] if row["valid"] else INVALID_PUSH

    for theta, alpha in sweep_nodes(bounds, settings.straight_sweep_step_deg):
        run(SWEEP, theta, alpha)
    swept = pd.DataFrame(rows)
    best_swept = swept.loc[swept.r_stepV.where(swept.valid).idxmax()]
    starts = {FROM_GRID: (float(start[0]), float(start[1]))}
    sweep_start = (float(best_swept.theta_deg), float(best_swept.alpha_deg))
    if not np.allclose(sweep_start, starts[FROM_GRID]):
        starts[FROM_SWEEP] = sweep_start
    for stage, point in starts.items():
        try:
            minimize(
                lambda x, stage=stage: run(stage, x[0], x[1]),
                np.asarray(point),
                method="Nelder-Mead",
                bounds=bounds,
                options={
                    "initial_simplex": initial_simplex(
                        point, bounds, settings.straight_initial_step_deg
                    ),
                    "maxfev": cap,
                    "xatol": settings.straight_xatol_deg,
                    "fatol": settings.straight_fatol_deg,
                },
            )
        except _OutOfPushes:  # scipy's maxfev is checked per iteration: the cap is exact here
            pass
    return pd.DataFrame(rows)


def best_push(evaluations: pd.DataFrame) -> dict:
    """The valid push of largest ``r_stepV`` among a search's evaluations: :data:`PUSH_COLUMNS`."""
    valid = evaluations[evaluations["valid"].astype(bool)]
    best = valid.loc[valid["r_stepV"].idxmax()]
    return {key: bool(best[key]) if key == "valid" else float(best[key]) for key in PUSH_COLUMNS}


@dataclass(frozen=True)
class StraightPushSearch:
    """The best continuous straight push at ``P_max`` found in physics, and how."""

    evaluations: pd.DataFrame
    """Every push executed (:func:`search_straight_push`): one row each, in order."""
    grid_best: dict
    """The density grid's best straight push (:func:`best_straight_push`), the first start."""
    seconds: float
    """Wall-clock seconds of the search (not written to any table: it is not reproducible)."""

    @property
    def best(self) -> dict:
        """The best valid push found (:func:`best_push`)."""
        return best_push(self.evaluations)

    @property
    def seconds_per_push(self) -> float:
        return self.seconds / len(self.evaluations)


def best_continuous_straight_push(
    scene: PushScene,
    desired_rotation: Sequence[float],
    p_max_mm: float,
    bounds: Bounds,
    frame: pd.DataFrame,
    settings,
) -> StraightPushSearch:
    """Search ``scene`` for the straight push at ``p_max_mm`` with the largest ``r_stepV``.

    ``bounds``: the grid's ``(theta, alpha)`` range, deg; ``frame``: the density data set,
    whose best straight push (:func:`best_straight_push`) starts Nelder-Mead;
    ``settings``: the ``metrics`` config (``straight_*``). The physics is deterministic
    given the scene's reset to the saved grasp, so no push is repeated (tested).
    """
    desired = np.asarray(desired_rotation, float)
    desired = desired / np.linalg.norm(desired)
    grid_best = best_straight_push(frame, desired)
    started = time.perf_counter()
    evaluations = search_straight_push(
        lambda theta, alpha: straight_push_outcome(scene, theta, alpha, p_max_mm, desired),
        bounds,
        (grid_best["theta_deg"], grid_best["alpha_deg"]),
        settings,
    )
    return StraightPushSearch(evaluations, grid_best, time.perf_counter() - started)


def task_bounds(task) -> Bounds:
    """The ``(theta, alpha)`` bounds deg of an RBFN task: the grid's measured range."""
    low, high = task.state_low.tolist(), task.state_high.tolist()
    return (low[0], high[0]), (low[1], high[1])


def search_for_task(scene: PushScene, task, frame: pd.DataFrame, settings) -> StraightPushSearch:
    """:func:`best_continuous_straight_push` for an RBFN task's ``V_r'``, ``P_max`` and bounds."""
    return best_continuous_straight_push(
        scene, task.desired.numpy(), task.p_max_mm, task_bounds(task), frame, settings
    )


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


SUMMARY_MEANS = [
    "achieved_r_stepV",
    "same_end_r_stepV",
    "end_straight_r_stepV",
    "continuous_r_stepV",
    "straight_r_stepV",
    "achieved_minus_same_end",
    "achieved_minus_end_straight",
    "achieved_minus_continuous",
    "end_straight_minus_continuous",
]
"""The columns :func:`transfer_summary` averages (deg)."""


def transfer_summary(table: pd.DataFrame) -> pd.DataFrame:
    """Per agent and condition: paths, and means of :data:`SUMMARY_MEANS` (deg) present in
    ``table`` (a :func:`transfer_table` or several, concatenated)."""
    columns = [c for c in SUMMARY_MEANS if c in table]
    grouped = table.groupby(["agent", "condition"], sort=False)
    return grouped[columns].mean().assign(paths=grouped.size()).reset_index()


def transfer_metrics(table: pd.DataFrame, evaluations: pd.DataFrame) -> dict:
    """The transfer's numbers (deg): the grid's and the continuous best straight push, the
    search's pushes, and per ``agent/condition`` the means of :func:`transfer_summary`."""
    summary = transfer_summary(table)
    keys = [f"{a}/{c}" for a, c in zip(summary.agent, summary.condition, strict=True)]
    best = best_push(evaluations)
    first = table.iloc[0]
    return {
        "grid_straight": {
            "theta_deg": float(first.straight_theta_deg),
            "alpha_deg": float(first.straight_alpha_deg),
            "r_stepV": float(first.straight_r_stepV),
        },
        "continuous_straight": {k: float(best[k]) for k in ("theta_deg", "alpha_deg", "r_stepV")},
        "search_pushes": {
            str(stage): int(n)
            for stage, n in evaluations.groupby("stage", sort=False).size().items()
        },
        **{
            column: dict(zip(keys, summary[column].astype(float), strict=True))
            for column in SUMMARY_MEANS
            if column in summary and column not in ("continuous_r_stepV", "straight_r_stepV")
        },
    }
