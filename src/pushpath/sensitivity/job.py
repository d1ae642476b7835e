"""One job of the sweeps: train one learner at one setting and measure both criteria.

:func:`run_job` composes the job's config (the user's overrides, then
:func:`~.plan.job_overrides`), builds the simulator with the job's haptic reference
(:func:`with_haptic_reference`) and trains with :func:`~pushpath.readings.cell.run_cell`,
so a job's rows are those of a sweep cell (:data:`~pushpath.readings.cell.LEARNED_COLUMNS`)
plus the job's own columns (:data:`JOB_COLUMNS`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import pandas as pd
import torch

from ..config import ConfigFamily
from ..metrics.optimum import single_thread, visual_outcome_optimum
from ..readings.cell import run_cell
from ..surrogate import RBFNPushTask, Simulator, configured_simulator
from .plan import Job, Settings, alpha_factor, job_overrides

JOB_COLUMNS = [
    "round",
    "learner",
    "step",
    "alpha_factor",
    "learning_rate",
    "seeds",
    "haptic_weight",
    "haptic_reference",
]
"""What a job adds to each learner's row: its round and setting (``haptic_weight`` NaN when
the reward config's k was used)."""


def optimum_haptic_feature(surrogate: Simulator, cfg) -> torch.Tensor:
    """pK ``(3,)`` (PDC) at the end of the CEM optimum of r_stepV(x_H) on ``cfg``'s task:
    the desired haptic feature, by analogy with the desired rotation V_r'."""
    task = RBFNPushTask.from_config(surrogate, cfg)
    with single_thread():
        optimum = visual_outcome_optimum(task, cfg.metrics)
        outcome = task.approximators(optimum.states[-1:].to(torch.float64))
    return outcome[0, 3:]


def with_haptic_reference(surrogate: Simulator, cfg, reference: str) -> Simulator:
    """The simulator whose pK' is the initial grasp's (``'initial'``, unchanged) or pK at
    the task optimum (``'optimum'``, :func:`optimum_haptic_feature`); the approximators
    are shared, only ``pk_ref`` differs."""
    if reference == "initial":
        return surrogate
    feature = optimum_haptic_feature(surrogate, cfg).numpy()
    return dataclasses.replace(surrogate, pk_ref=feature)


def run_job(
    job: Job,
    settings: Settings,
    overrides: Sequence[str] = (),
    surrogate: Simulator | None = None,
) -> tuple[pd.DataFrame, dict]:
    """The job's learner rows (:data:`~pushpath.readings.cell.LEARNED_COLUMNS` then
    :data:`JOB_COLUMNS`) and a summary (its overrides, pK' in PDC, the CEM optimum of
    r_stepV(x_H) in deg, diverged learners). ``surrogate``: the config's simulator, if
    already loaded (it is loaded from the config's folders otherwise)."""
    family = ConfigFamily([*overrides, *job_overrides(job, settings)])
    cfg = family.cfg
    simulator = with_haptic_reference(
        surrogate if surrogate is not None else configured_simulator(cfg),
        cfg,
        job.haptic_reference,
    )
    cell = run_cell(family, simulator, conditions=job.conditions)
    learned = cell.learned.assign(
        round=job.round,
        learner=job.learner,
        step=job.step,
        alpha_factor=alpha_factor(job.step),
        learning_rate=cfg.agent.learning_rate,
        seeds=job.seeds,
        haptic_weight=float("nan") if job.haptic_weight is None else job.haptic_weight,
        haptic_reference=job.haptic_reference,
    )
    summary = {
        "overrides": list(family.overrides),
        "pk_reference_pdc": [float(v) for v in simulator.pk_ref],
        "visual_optimum_deg": cell.visual_optimum.visual_outcome,
        "n_diverged": len(cell.diverged),
    }
    return learned, summary
