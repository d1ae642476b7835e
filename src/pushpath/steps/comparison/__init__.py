"""Notebook 06: the comparison as an experiment, on the learned simulator.

:func:`run` first reads the fair comparison, ``pushpath sensitivity``'s committed record
(:mod:`.fair`: each learner at its own step size; the haptic weight), then runs the tables
as printed, the primary reading of issue 11 (the config's defaults: the return in deg, the
scene's main lobe, the agents' tables), and:

1. trains each study agent under both reward conditions (:func:`~pushpath.readings.cell.
   run_cell`: one batch per agent, evaluation snapshots, both criteria per learner);
2. trains the baselines a user would pick instead on the same simulator, criterion and
   budget: PPO (stable-baselines3, VecNormalize, >= 50 updates) and CMA-ES over the 12
   directions (every candidate an episode);
3. measures "episodes before learned" under the primary criterion (the task outcome of
   the noise-free policy mean) and the study's (the normalised return), and tests the
   claims (:mod:`pushpath.metrics.stats`: log-rank for agents, the paired sign test for
   reward conditions, Holm per criterion; not testable where a group learns in under half
   its runs), with each criterion's ceiling, Kaplan-Meier curves and the aggregates of
   Agarwal et al. (IQM, probability of improvement);
4. checks the verdicts against other thresholds and windows;
5. executes the first ``metrics.n_transfer`` learned paths per condition in the physics
   scene against the best *continuous* straight push found there.

Where it runs: the baselines and the straight-push search (which needs no learner) in
worker processes while this process trains the agents; then the learned paths in physics
and the animation in a worker while this process tests the claims.

The other readings of the open choices are the sweep (:mod:`pushpath.readings`,
``pushpath sweep``). :func:`figures` redraws every figure from the files :func:`run` wrote.

The step's parts, one module each: :mod:`.fair` (the sensitivity record, the tables as
printed beside it), :mod:`.labels` (names and display order), :mod:`.training`
(the learners, trained and measured), :mod:`.tables` (summary, sensitivity, metrics),
:mod:`.physics` (the learned paths in the pybullet scene, the animation), :mod:`.text` (the
verdicts in words), :mod:`.step` (:func:`run`, the compute-and-write the pipeline calls) and
:mod:`.plots` (:func:`figures`).
"""

from ...vocabulary import PRIMARY_CRITERION as PRIMARY
from .labels import BASELINES, in_label_order, label, label_order, labelled
from .physics import ANIMATION, animate, in_physics, straight_search, transfer
from .plots import figures, plot_transfer
from .step import ComparisonStep, run
from .tables import (
    REFERENCE_COLUMNS,
    TRANSFER_MEANS,
    comparison_metrics,
    sensitivity_table,
    summary_table,
    with_ceilings,
)
from .text import verdict_lines
from .training import Trained, agent_families, train_all

__all__ = [
    "ANIMATION",
    "BASELINES",
    "PRIMARY",
    "REFERENCE_COLUMNS",
    "TRANSFER_MEANS",
    "ComparisonStep",
    "Trained",
    "agent_families",
    "animate",
    "comparison_metrics",
    "figures",
    "in_label_order",
    "in_physics",
    "label",
    "label_order",
    "labelled",
    "plot_transfer",
    "run",
    "sensitivity_table",
    "straight_search",
    "summary_table",
    "with_ceilings",
    "train_all",
    "transfer",
    "verdict_lines",
]
