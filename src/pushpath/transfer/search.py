"""The best continuous straight push in physics: one executed push, and the sweep and
Nelder-Mead search over ``(theta, alpha)`` at ``P_max``."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.optimize import minimize

from ..metrics.transfer import (
    FROM_GRID,
    FROM_SWEEP,
    SWEEP,
    VISUAL,
    best_push,
    best_straight_push,
)
from ..scene import PushScene

INVALID_PUSH = 1e9
"""What Nelder-Mead minimises for an invalid push (grasp lost): worse than any -r_stepV deg,
finite so the simplex's spread stays a number."""
Bounds = tuple[tuple[float, float], tuple[float, float]]
"""``((theta_low, theta_high), (alpha_low, alpha_high))`` deg."""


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
