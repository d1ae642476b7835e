"""One cell of the sweep: one agent arm, both reward conditions, one reading of the task.

:func:`run_cell` trains ``n_seeds`` learners of the config's agent under both reward
conditions in one batch (the study's table, with the config's open settings: the return's
``reward.visual_unit``, the task's ``lobe``, the arm's agent setting), keeps evaluation
snapshots (``metrics.eval_every``), and measures both criteria per learner:

- ``task_outcome`` (primary): :func:`~pushpath.metrics.learned.task_outcome_learned`
  against the CEM optimum of r_stepV(x_H) on the simulator;
- ``return`` (the study's): :func:`~pushpath.metrics.learned.episodes_before_learned`
  against each condition's CEM optimum of the return (in the reading's unit).

A learner that diverges (:class:`~pushpath.agents.DivergenceError`) is kept as never
learned (censored at its budget, ``diverged=True``), never dropped. ``final_outcome`` and
``auc_outcome`` (the task outcome, normalised) are read at ``horizon`` (the common budget
of the compared agents) in the rows of both criteria.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import pandas as pd

from ..agents import TrainingResult, evaluation_frame
from ..agents.kept import train_kept
from ..agents.learners import Learners
from ..config import ConfigError, ConfigFamily
from ..metrics.learned import (
    KEYS,
    episodes_before_learned,
    reference_returns,
    task_outcome_learned,
)
from ..metrics.optimum import Optimum, cem_optimum, single_thread, visual_outcome_optimum
from ..surrogate import RBFNPushTask, Simulator
from ..tasks import return_weights
from ..vocabulary import CONDITIONS, CRITERIA, PRIMARY_CRITERION, RETURN_CRITERION
from . import ARMS, axis_values, sweep_axes

CELL_COLUMNS = ["arm", "agent", *sweep_axes(), "criterion"]
"""What names a cell's rows: its arm and agent, its value of every sweep axis, the criterion."""
LEARNED_COLUMNS = [
    *CELL_COLUMNS,
    "condition",
    "seed",
    "episodes_before_learned",
    "learned",
    "budget",
    "diverged",
    "final_outcome",
    "auc_outcome",
]
"""One row per cell, criterion and learner."""


def arm_name(cfg) -> str:
    """The arm (:data:`~pushpath.readings.ARMS`) a composed config trains, or
    ``'<agent>_custom'`` when its agent setting is none of them."""
    for name, (agent, field, value) in ARMS.items():
        if cfg.agent.name == agent and getattr(cfg.agent, field) == value:
            return name
    return f"{cfg.agent.name}_custom"


def arm_of(cfg) -> str:
    """The arm a composed config trains; a ConfigError when it is none of the sweep's."""
    name = arm_name(cfg)
    if name in ARMS:
        return name
    raise ConfigError(
        f"agent {cfg.agent.name} with its settings is none of the sweep's arms "
        f"({', '.join(ARMS)}): choose one with +arm=<name>"
    )


@dataclass
class Cell:
    """What one cell trained and measured."""

    arm: str
    result: TrainingResult | None
    """The learners that did not diverge (None if all did)."""
    diverged: pd.DataFrame
    evaluations: pd.DataFrame
    """:mod:`pushpath.agents.evaluation`'s frame of the learners that did not diverge."""
    learned: pd.DataFrame
    """:data:`LEARNED_COLUMNS`."""
    references: pd.DataFrame
    """R_init, R_opt per learner (the return criterion's)."""
    return_optima: dict[str, Optimum]
    visual_optimum: Optimum
    task: RBFNPushTask


def task_optima(
    task: RBFNPushTask, rewards, gamma: float, metrics
) -> tuple[Optimum, dict[str, Optimum]]:
    """The CEM optimum of r_stepV(x_H) and of each reward condition's return (its unit)."""
    optima = {}
    for reward in rewards:
        k, end_factor = return_weights(reward)
        optima[reward.name] = cem_optimum(task, k, gamma, end_factor, metrics)
    return visual_outcome_optimum(task, metrics), optima


def run_cell(
    family: ConfigFamily,
    surrogate: Simulator,
    optima: tuple[Optimum, dict[str, Optimum]] | None = None,
    conditions: Sequence[str] = CONDITIONS,
    keep: bool = False,
) -> Cell:
    """Train the family's agent under both conditions (or only ``conditions``) and measure
    both criteria.

    ``optima``: :func:`task_optima` of the same task, rewards and gamma, if already found;
    ``keep``: the training kept on disk for (or loaded from) another step that trains the
    same learners (:mod:`pushpath.agents.kept`).
    """
    with single_thread():  # small batched tensors: one thread is faster and bit-reproducible
        return _run_cell(family, surrogate, optima, conditions, keep)


def _run_cell(family: ConfigFamily, surrogate: Simulator, optima, conditions, keep) -> Cell:
    cfg, metrics = family.cfg, family.cfg.metrics
    arm = arm_name(cfg)
    rewards = [family.variant(reward=name).reward for name in conditions]
    task = RBFNPushTask.from_config(surrogate, cfg)
    learners = Learners.grid([cfg.seed + i for i in range(cfg.n_seeds)], rewards)
    trained = train_kept(task, cfg.agent, learners, keep, eval_every=metrics.eval_every)
    result, diverged = trained.result, trained.diverged
    visual, optima = optima or task_optima(task, rewards, cfg.agent.gamma, metrics)
    frames, evaluations, references = [], pd.DataFrame(), pd.DataFrame()
    if result is not None:
        evaluations = evaluation_frame(result, task)
        references = reference_returns(result, task, optima, cfg.agent.gamma, metrics)
        frames.append(measure(result.log, evaluations, references, visual, metrics))
    frames += [_censored(diverged, cfg, criterion) for criterion in CRITERIA]
    learned = pd.concat([f for f in frames if not f.empty], ignore_index=True)
    learned = learned.assign(
        arm=arm,
        agent=cfg.agent.name,
        **axis_values(cfg),
        diverged=learned.get("diverged", False),
    )
    learned["diverged"] = learned["diverged"].fillna(False).astype(bool)
    learned = learned[LEARNED_COLUMNS].sort_values(["criterion", "condition", "seed"])
    return Cell(
        arm=arm,
        result=result,
        diverged=diverged,
        evaluations=evaluations,
        learned=learned.reset_index(drop=True),
        references=references,
        return_optima=optima,
        visual_optimum=visual,
        task=task,
    )


def measure(
    log: pd.DataFrame,
    evaluations: pd.DataFrame,
    references: pd.DataFrame,
    visual: Optimum,
    metrics,
) -> pd.DataFrame:
    """Both criteria per learner of any agents: rows of ``criterion`` 'task_outcome' (the
    evaluations against ``visual``, the CEM optimum of r_stepV(x_H)) and 'return' (the log
    against the references' R_init, R_opt), each with the task outcome's ``final_outcome``
    and ``auc_outcome`` at ``metrics.outcome_horizon``."""
    outcome = task_outcome_learned(
        evaluations,
        visual.visual_outcome,
        metrics.learned_threshold,
        metrics.eval_keep,
        horizon=metrics.outcome_horizon,
    )
    by_return = episodes_before_learned(log, references, metrics.learned_threshold, metrics.window)
    aggregates = outcome[[*KEYS, "final_outcome", "auc_outcome"]]
    return pd.concat(
        [
            outcome.assign(criterion=PRIMARY_CRITERION),
            by_return.merge(aggregates, on=KEYS).assign(criterion=RETURN_CRITERION),
        ],
        ignore_index=True,
    )


def _censored(diverged: pd.DataFrame, cfg, criterion: str) -> pd.DataFrame:
    """Diverged learners as rows that never learned (censored at the budget, no outcome)."""
    return pd.DataFrame(
        {
            "criterion": criterion,
            "condition": diverged["condition"],
            "seed": diverged["seed"],
            "episodes_before_learned": cfg.agent.max_episodes,
            "learned": False,
            "budget": cfg.agent.max_episodes,
            "diverged": True,
            "final_outcome": float("nan"),
            "auc_outcome": float("nan"),
        }
    )
