"""Notebook 06 in the physics scene: the best continuous straight push, the learned paths
executed there, and the animation."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from ...config import PushPathConfig
from ...metrics.transfer import best_straight_push
from ...results import Results
from ...scene import PushScene
from ...scene.animation import record_path, side_by_side, write_gif
from ...surrogate import RBFNPushTask, Simulator
from ...transfer import StraightPushSearch, learned_directions, search_for_task, transfer_table
from .labels import labelled
from .training import Trained


def straight_search(
    cfg: PushPathConfig, surrogate: Simulator, frame: pd.DataFrame
) -> StraightPushSearch:
    """The best continuous straight push at ``P_max`` in the pybullet scene
    (:func:`~pushpath.transfer.search_for_task`) for the task of ``cfg``: it needs no
    learner, so it runs beside the training. It reads the task's ``V_r'``
    (``reward.desired_rotation``), ``P_max`` and bounds (the simulator's), none of which
    an agent override changes, so ``cfg`` may be any agent's of the comparison."""
    task = RBFNPushTask.from_config(surrogate, cfg)
    with PushScene(cfg.scene, cfg.sensors) as scene:
        return search_for_task(scene, task, frame, cfg.metrics)


def transfer(
    cfg: PushPathConfig, trained: Trained, frame: pd.DataFrame, search: StraightPushSearch
) -> pd.DataFrame:
    """The learned paths of each agent's first ``metrics.n_transfer`` seeds (per condition)
    in the pybullet scene, against the best continuous straight push ``search`` found
    there (:func:`straight_search`): the table."""
    last_seed = cfg.seed + min(cfg.n_seeds, cfg.metrics.n_transfer)
    tables = []
    with PushScene(cfg.scene, cfg.sensors) as scene:
        for cell in trained.cells.values():
            if cell.result is None:
                continue
            picks = [i for i, s in enumerate(cell.result.learners.seeds) if s < last_seed]
            tables.append(
                transfer_table(scene, cell.task, cell.result, frame, picks, continuous=search.best)
            )
    return labelled(pd.concat(tables, ignore_index=True))


def in_physics(
    cfg: PushPathConfig,
    trained: Trained,
    frame: pd.DataFrame,
    search: StraightPushSearch,
    out: Results,
) -> pd.DataFrame:
    """:func:`transfer`, then :func:`animate` from its table: the table (the GIF written)."""
    transferred = transfer(cfg, trained, frame, search)
    animate(cfg, trained, transferred, frame, out)
    return transferred


ANIMATION = "push_animation"
"""``figures/push_animation.gif``: the best transferred learned path beside the grid's
best straight push, in the physics scene."""


def animate(
    cfg: PushPathConfig,
    trained: Trained,
    transferred: pd.DataFrame,
    frame: pd.DataFrame,
    out: Results,
) -> Path:
    """Render the learned path that achieved the most in physics and the grid's best
    straight push from the animation camera, side by side (:mod:`pushpath.scene.animation`)."""
    best = transferred.loc[transferred.achieved_r_stepV.idxmax()]
    cell = trained.cells[best.agent]
    result, task = cell.result, cell.task
    directions, _ = learned_directions(task, result.policy, result.params[[int(best.learner)]])
    straight = best_straight_push(frame, task.desired.numpy())
    with PushScene(cfg.scene, cfg.sensors) as scene:
        clips = [
            record_path(
                scene,
                [tuple(d) for d in directions[0]],
                task.step_mm,
                cfg.animation,
                f"{best.label} (seed {int(best.seed)})",
            ),
            record_path(
                scene,
                [(straight["theta_deg"], straight["alpha_deg"])],
                straight["length_mm"],
                cfg.animation,
                f"straight push ({straight['theta_deg']:g}, {straight['alpha_deg']:g}) deg",
            ),
        ]
    return write_gif(
        side_by_side(clips, cfg.animation), out.root / "figures" / f"{ANIMATION}.gif", cfg.animation
    )
