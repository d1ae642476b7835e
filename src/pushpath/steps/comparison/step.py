"""Notebook 06's compute-and-write: :func:`run`, the whole comparison, writes every file."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import pandas as pd

from ...config import ConfigFamily
from ...density import load_dataset
from ...metrics.aggregate import aggregate_table
from ...metrics.learned import (
    normalised_curves,
    optimum_table,
    outcome_curves,
)
from ...metrics.stats import ALL_CLAIMS, claim_family, comparison_table
from ...metrics.survival import not_yet_learned_curves
from ...metrics.transfer import transfer_metrics
from ...results import Results
from ...surrogate import load_simulator
from ...vocabulary import PRIMARY_CRITERION, STUDY_AGENTS
from .fair import FairComparison, as_printed_lines, read_fair_comparison
from .labels import in_label_order, labelled
from .physics import animate, transfer
from .tables import (
    REFERENCE_COLUMNS,
    TRANSFER_MEANS,
    comparison_metrics,
    sensitivity_table,
    summary_table,
    with_ceilings,
)
from .text import verdict_lines
from .training import agent_families, train_all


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
    """The whole comparison (module docstring); writes every file of notebook 06."""
    cfg, metrics = family.cfg, family.cfg.metrics
    fair = read_fair_comparison()  # a missing record fails before any training
    surrogate = load_simulator(cfg, out.input("surrogate"), out.input("data"))
    frame, _ = load_dataset(out.input("data"), cfg)
    trained = train_all(family, surrogate, agents, n_jobs)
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
    tests = claim_family(learned, ALL_CLAIMS, alpha=metrics.test_alpha, **options)
    out.table(tests, "comparison_tests")
    texts = comparison_table(learned, ALL_CLAIMS, alpha=metrics.test_alpha, **options)
    aggregates = aggregate_table(
        learned[learned.criterion == PRIMARY_CRITERION], ALL_CLAIMS, **options
    )
    out.table(aggregates, "comparison_aggregates")
    sensitivity = sensitivity_table(
        trained, metrics.sensitivity_thresholds, metrics.sensitivity_windows, cfg
    )
    out.table(sensitivity, "comparison_sensitivity")
    transferred, search = transfer(cfg, trained, frame)
    out.table(transferred, "comparison_transfer")
    out.data(search, "comparison_straight_search")
    animate(cfg, trained, transferred, frame, out)
    values = comparison_metrics(summary, optima, transfer_metrics(transferred, search), trained)
    out.metrics(values, "comparison")
    printed = {}
    for agent, agent_family in agent_families(family, agents).items():
        settings = agent_family.cfg.agent
        update = getattr(settings, "update", None)
        printed[agent] = (f"{agent}_{update}" if update else agent, settings.learning_rate)
    return ComparisonStep(
        fair=fair,
        as_printed=as_printed_lines(summary, fair.best, printed, cfg.reward.visual_unit),
        header=(
            f"{cfg.n_seeds} seeds per condition (PPO {cfg.ppo.n_seeds}); primary criterion: "
            f"the noise-free policy mean's r_stepV(x_H), evaluated every {metrics.eval_every} "
            f"episodes, normalised to the CEM optimum "
            f"{trained.visual_optimum.visual_outcome:.2f} deg; learned at >= "
            f"{metrics.learned_threshold} kept for {metrics.eval_keep} more evaluations; "
            f"return in {cfg.reward.visual_unit}, lobe {cfg.reward.lobe}"
        ),
        optima=optima,
        references=references,
        learners=trained.log.groupby(["agent", "condition"]).seed.nunique().to_dict(),
        summary=summary.set_index(["criterion", "label"]).drop(columns=["agent", "condition"]),
        tests=texts,
        aggregates=aggregates,
        sensitivity=sensitivity.pivot_table(
            index=["criterion", "claim", "stratum"],
            columns=["threshold", "window"],
            values="verdict",
            aggfunc="first",
            dropna=False,
        ),
        transfer=transferred.groupby("label")[
            [c for c in TRANSFER_MEANS if c in transferred]
        ].mean(),
        verdicts=verdict_lines(texts, transferred, summary, metrics.learned_threshold),
        metrics=values,
    )
