"""The density push grid: the study's push sequence, one entry per push and repeat."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..config import GridConfig


@dataclass(frozen=True)
class GridPush:
    """One push of the grid. ``index`` is its position in the study's push sequence."""

    index: int
    theta_deg: float
    alpha_deg: float
    length_mm: float
    repeat: int


def axis_values(low: float, high: float, step: float) -> list[float]:
    """``low, low + step, ..., high`` (inclusive, to within 1e-9 of a step)."""
    count = int(np.floor((high - low) / step + 1e-9)) + 1
    return [float(low + i * step) for i in range(count)]


def grid_pushes(grid: GridConfig) -> list[GridPush]:
    """The pushes in the study's order: for P_l, for theta, for alpha (then repeats)."""
    thetas = axis_values(grid.theta_min_deg, grid.theta_max_deg, grid.theta_step_deg)
    alphas = axis_values(grid.alpha_min_deg, grid.alpha_max_deg, grid.alpha_step_deg)
    pushes = []
    for length in grid.lengths_mm:
        for theta in thetas:
            for alpha in alphas:
                for repeat in range(grid.repeats):
                    pushes.append(GridPush(len(pushes), theta, alpha, float(length), repeat))
    return pushes
