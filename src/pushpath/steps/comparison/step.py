"""Notebook 06's compute-and-write: :func:`run`, the whole comparison, writes every file."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import pandas as pd
from joblib import delayed

from ...config import ConfigFamily
from ...density import load_dataset
from ...jobs import start_jobs
from ...metrics.aggregate import aggregate_table
from ...metrics.learned import (
    normalised_curves,
    optimum_table,
    outcome_curves,
)
from ...metrics.stats import ALL_CLAIMS, claim_rows, outcome_table, text_table
from ...metrics.survival import not_yet_learned_curves
from ...metrics.transfer import transfer_metrics
from ...results import Results
from ...surrogate import load_simulator
from ...vocabulary import PRIMARY_CRITERION, STUDY_AGENTS
from .fair import FairComparison, as_printed_lines, read_fair_comparison
from .labels import in_label_order, labelled
from .physics import in_physics, straight_search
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


@dataclass
class ComparisonStep:
    """What notebook 06 displays (every file is written by :func:`run`)."""

    header: str
    fair: FairComparison
    """The fair comparison (``pushpath sensitivity``'s committed record): shown first."""
    as_printed: list[str]
    """This run (the tables' step sizes) per agent and condition, beside its tuned step."""
    optima: pd.DataFrame
    references: pd.DataFrame
    """Means per agent and condition of :data:`REFERENCE_COLUMNS` (the return criterion)."""
    learners: dict
    summary: pd.DataFrame
    tests: pd.DataFrame
    aggregates: pd.DataFrame
    sensitivity: pd.DataFrame
    transfer: pd.DataFrame
    """Means per condition label of :data:`TRANSFER_MEANS`."""
    verdicts: list[str]
    metrics: dict


def run(
    family: ConfigFamily, out: Results, agents: Sequence[str] = STUDY_AGENTS, n_jobs: int = 0
) -> ComparisonStep:
    """The whole comparison (module docstring); writes every file of notebook 06.

    ``n_jobs``: worker processes (:func:`~pushpath.jobs.start_jobs`; 1: all in this one)
    for the baselines and the straight-push search while this process trains the agents,
    then for the physics while it tests the claims.
    """
    cfg, metrics = family.cfg, family.cfg.metrics
    fair = read_fair_comparison()  # a missing record fails before any training
    surrogate = load_simulator(cfg, out.input("surrogate"), out.input("data"))
    frame, _ = load_dataset(out.input("data"), cfg)
    search = delayed(straight_search)(cfg, surrogate, frame)  # needs no learner
    trained = train_all(family, surrogate, agents, n_jobs, alongside={"straight search": search})
    search = trained.alongside["straight search"]
    physics = delayed(in_physics)(cfg, trained, frame, search, out)
    # an error in either fails the step; one here kills the physics worker at once
    with start_jobs({"physics": physics}, n_jobs) as executed:
        tables = _statistics(cfg, trained, out)
        transferred = executed()["physics"]
    out.table(transferred, "comparison_transfer")
    out.data(search.evaluations, "comparison_straight_search")
    transferred_values = transfer_metrics(transferred, search.evaluations)
    values = comparison_metrics(tables.summary, tables.optima, transferred_values, trained)
    out.metrics(values, "comparison")
    printed = {}
    for agent, agent_family in agent_families(family, agents).items():
        settings = agent_family.cfg.agent
        update = getattr(settings, "update", None)
        printed[agent] = (f"{agent}_{update}" if update else agent, settings.learning_rate)
    return ComparisonStep(
        fair=fair,
        as_printed=as_printed_lines(tables.summary, fair.best, printed, cfg.reward.visual_unit),
        header=(
            f"{cfg.n_seeds} seeds per condition (PPO {cfg.ppo.n_seeds}); primary criterion: "
            f"the noise-free policy mean's r_stepV(x_H), evaluated every {metrics.eval_every} "
            f"episodes, normalised to the CEM optimum "
            f"{trained.visual_optimum.visual_outcome:.2f} deg; learned at >= "
            f"{metrics.learned_threshold} kept for {metrics.eval_keep} more evaluations; "
            f"return in {cfg.reward.visual_unit}, lobe {cfg.reward.lobe}"
        ),
        optima=tables.optima,
        references=tables.references,
        learners=trained.log.groupby(["agent", "condition"]).seed.nunique().to_dict(),
        summary=tables.summary.set_index(["criterion", "label"]).drop(
            columns=["agent", "condition"]
        ),
        tests=tables.texts,
        aggregates=tables.aggregates,
        sensitivity=tables.sensitivity.pivot_table(
            index=["criterion", "claim", "stratum"],
            columns=["threshold", "window"],
            values="verdict",
            aggfunc="first",
            dropna=False,
        ),
        transfer=transferred.groupby("label")[
            [c for c in TRANSFER_MEANS if c in transferred]
        ].mean(),
        verdicts=verdict_lines(
            tables.texts, transferred, tables.summary, metrics.learned_threshold
        ),
        metrics=values,
    )


@dataclass
class _Tables:
    """What :func:`_statistics` wrote, for :class:`ComparisonStep`."""

    optima: pd.DataFrame
    references: pd.DataFrame
    summary: pd.DataFrame
    texts: pd.DataFrame
    aggregates: pd.DataFrame
    sensitivity: pd.DataFrame


def _statistics(cfg, trained: Trained, out: Results) -> _Tables:
    """The optima, references, criteria, claim tests, aggregates and sensitivity of the
    trained learners, each written to its file."""
    metrics = cfg.metrics
    optima = optimum_table(trained.return_optima)
    optima = pd.concat(
        [optima, optimum_table({PRIMARY_CRITERION: trained.visual_optimum})], ignore_index=True
    )
    out.table(optima, "comparison_optima")
    columns = [c for c in REFERENCE_COLUMNS if c in trained.references]
    references = trained.references.groupby(["agent", "condition"])[columns].mean()
    out.table(references.reset_index(), "comparison_reference_returns")
    learned = trained.learned
    out.data(learned, "comparison_episodes_before_learned")
    out.data(trained.references, "comparison_references")  # R_init, R_opt per learner
    summary = with_ceilings(summary_table(learned), trained.references, metrics.learned_threshold)
    out.table(summary, "comparison_summary")
    curves = not_yet_learned_curves(
        learned, horizon=metrics.outcome_horizon, confidence=metrics.confidence
    )
    out.data(in_label_order(labelled(curves)), "comparison_not_yet_learned")
    outcome = outcome_curves(trained.evaluations, trained.visual_optimum.visual_outcome)
    out.data(in_label_order(labelled(outcome)), "comparison_task_outcome_curves")
    returns = normalised_curves(trained.log, trained.references, metrics.window)
    out.data(in_label_order(labelled(returns)), "comparison_learning_curves")
    out.data(
        pd.DataFrame(
            {
                "learned_threshold": [metrics.learned_threshold],
                "window": [metrics.window],
                "eval_every": [metrics.eval_every],
                "eval_keep": [metrics.eval_keep],
                "outcome_horizon": [metrics.outcome_horizon],
            }
        ),
        "comparison_criterion",
    )
    options = dict(
        seed=cfg.seed,
        n_resamples=metrics.bootstrap_resamples,
        confidence=metrics.confidence,
    )
    rows = claim_rows(learned, ALL_CLAIMS, alpha=metrics.test_alpha, **options)
    out.table(outcome_table(rows), "comparison_tests")
    aggregates = aggregate_table(
        learned[learned.criterion == PRIMARY_CRITERION], ALL_CLAIMS, **options
    )
    out.table(aggregates, "comparison_aggregates")
    sensitivity = sensitivity_table(
        trained, metrics.sensitivity_thresholds, metrics.sensitivity_windows, cfg
    )
    out.table(sensitivity, "comparison_sensitivity")
    return _Tables(optima, references, summary, text_table(rows), aggregates, sensitivity)
