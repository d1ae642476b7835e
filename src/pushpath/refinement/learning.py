"""Learning on a simulator and executing what was learned in physics.

:func:`learn_arms` trains each arm's learners on one simulator (as
:func:`pushpath.robustness.jobs.train_reading`, but keeping every arm's learned mean
paths and the CEM optimum of r_stepV(x_H)); :func:`execute_paths` runs those paths in the
pybullet scene and reads the physics outcome ``r_stepV = V_r . desired`` (deg).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..config import ConfigFamily, variant_overrides
from ..metrics.optimum import Optimum
from ..readings import ARMS
from ..readings.cell import run_cell
from ..robustness.jobs import LearnedPaths, learned_paths
from ..transfer import cumulative_push


@dataclass
class Learned:
    """What the arms learned on one simulator."""

    rows: pd.DataFrame
    """:data:`pushpath.readings.cell.LEARNED_COLUMNS` of every arm."""
    optimum: Optimum
    """The CEM optimum of r_stepV(x_H) on the simulator (its ``states[-1]``: the end point
    ``[theta deg, alpha deg, P_l mm]``)."""
    paths: dict[str, LearnedPaths]
    """Arm name -> its learners' noise-free mean paths (deg, mm)."""


def learn_arms(
    overrides: Sequence[str], simulator, arms: Sequence[str], n_seeds: int, condition: str
) -> Learned:
    """Every arm's ``n_seeds`` learners under ``condition`` on ``simulator``; the CEM optima
    are found once for arms of the same gamma."""
    frames, shared, paths = [], None, {}
    selected_agent = ConfigFamily(list(overrides)).cfg.agent.name
    for arm in arms:
        agent = ARMS[arm][0]
        arm_overrides = variant_overrides(
            overrides, {"agent": agent}, selected_agent=selected_agent
        )
        family = ConfigFamily([*arm_overrides, f"+arm={arm}", f"n_seeds={n_seeds}"])
        gamma = family.cfg.agent.gamma
        optima = shared[1] if shared and shared[0] == gamma else None
        cell = run_cell(family, simulator, optima, (condition,))
        shared = (gamma, (cell.visual_optimum, cell.return_optima))
        frames.append(cell.learned)
        if cell.result is not None:  # every learner diverged: no path to execute
            paths[arm] = learned_paths(cell, agent, condition)
    return Learned(pd.concat(frames, ignore_index=True), shared[1][0], paths)


def execute_paths(scene, paths: dict[str, LearnedPaths], desired: np.ndarray) -> pd.DataFrame:
    """Every learned mean path executed in ``scene``: one row per arm and seed with the
    path's cumulative end point (theta, alpha deg, P_l mm), the simulator's predicted and
    the physics r_stepV (deg), ``valid`` and ``reason``."""
    rows = []
    for arm, learned in paths.items():
        for seed, directions, predicted in zip(
            learned.seeds, learned.directions_deg, learned.predicted_r_stepV_deg, strict=True
        ):
            pushed = scene.push_path([tuple(d) for d in directions], learned.step_mm)
            end = cumulative_push(directions, learned.step_mm)
            rows.append(
                {
                    "arm": arm,
                    "seed": int(seed),
                    "end_theta_deg": float(end[0]),
                    "end_alpha_deg": float(end[1]),
                    "end_length_mm": float(end[2]),
                    "predicted_r_stepV": float(predicted),
                    "physics_r_stepV": float(np.asarray(pushed.visual_rotvec_deg) @ desired),
                    "valid": bool(pushed.valid),
                    "reason": pushed.reason,
                }
            )
    return pd.DataFrame(rows)
