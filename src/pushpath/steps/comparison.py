"""Notebook 06: the comparison as an experiment, on the learned simulator.

:func:`run` reads the primary reading of issue 11 (the config's defaults: the return in
rad, the scene's main lobe, the agents' tables) and:

1. trains each study agent under both reward conditions (:func:`~pushpath.readings.cell.
   run_cell`: one batch per agent, evaluation snapshots, both criteria per learner);
2. trains the baselines a user would pick instead on the same simulator, criterion and
   budget: PPO (stable-baselines3, VecNormalize, >= 50 updates) and CMA-ES over the 12
   directions (every candidate an episode);
3. measures "episodes before learned" under the primary criterion (the task outcome of
   the noise-free policy mean) and the study's (the normalised return), and tests the
   claims (:mod:`pushpath.metrics.stats`: log-rank for agents, the paired sign test for
   reward conditions, Holm per criterion), with Kaplan-Meier curves and the aggregates of
   Agarwal et al. (IQM, probability of improvement);
4. checks the verdicts against other thresholds and windows;
5. executes the first ``metrics.n_transfer`` learned paths per condition in the physics
   scene against the best *continuous* straight push found there.

The other readings of the open choices are the sweep (:mod:`pushpath.readings`,
``pushpath sweep``). :func:`figures` redraws every figure from the files :func:`run` wrote.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd

from .. import plotting
from ..agents.registry import agent_spec, known_agents
from ..baselines.blackbox import train_cmaes
from ..baselines.ppo import start_ppo_learners
from ..config import ConfigError, ConfigFamily, PushPathConfig
from ..density import load_dataset
from ..metrics.aggregate import aggregate_table
from ..metrics.learned import (
    episodes_before_learned,
    normalised_curves,
    optimum_table,
    outcome_curves,
    task_outcome_learned,
)
from ..metrics.optimum import Optimum, single_thread
from ..metrics.stats import ALL_CLAIMS, claim_family, claim_rows, comparison_table
from ..metrics.survival import not_yet_learned_curves
from ..metrics.transfer import (
    best_straight_push,
    learned_directions,
    search_for_task,
    transfer_metrics,
    transfer_table,
)
from ..metrics.transfer_figure import plot_straight_pushes
from ..readings.cell import CONDITIONS, Cell, measure, run_cell
from ..results import Results
from ..scene import PushScene
from ..scene.animation import record_path, side_by_side, write_gif
from ..study import EPISODES_BEFORE_LEARNED_RANGE
from ..surrogate import RBFNPushTask, Simulator, load_simulator

AGENTS = ("reinforce", "nac")
"""The study's agents, in the order the tables and figures show them."""
BASELINES = {"ppo": "PPO", "cmaes": "CMA-ES"}
"""The baselines a user would pick instead, and how tables name them."""
PRIMARY = "task_outcome"
"""The primary criterion (:mod:`pushpath.metrics.learned`); 'return' is the study's."""
REFERENCE_COLUMNS = ["r_init", "r_opt", "r_ceiling", "attainable"]
TRANSFER_MEANS = [
    "predicted_r_stepV",
    "achieved_r_stepV",
    "end_straight_r_stepV",
    "same_end_r_stepV",
    "continuous_r_stepV",
    "achieved_minus_end_straight",
    "achieved_minus_continuous",
]


def label(agent: str, condition: str) -> str:
    """How tables and figures name a condition: ``'NAC visual-haptic'`` (one line)."""
    name = BASELINES.get(agent) or agent_spec(agent).label or agent
    return f"{name} {condition.replace('_', '-')}"


def labelled(table: pd.DataFrame) -> pd.DataFrame:
    """``table`` with a ``label`` column from its ``agent`` and ``condition`` columns."""
    return table.assign(
        label=[label(a, c) for a, c in zip(table.agent, table.condition, strict=True)]
    )


def in_label_order(table: pd.DataFrame) -> pd.DataFrame:
    """``table`` (with a ``label`` column) sorted stably by :func:`label_order`, so that
    every figure draws the conditions in one order and colour."""
    rank = {name: i for i, name in enumerate(label_order(table.label))}
    return table.iloc[table.label.map(rank).argsort(kind="stable")].reset_index(drop=True)


def label_order(labels: Sequence[str]) -> list[str]:
    """Condition labels in display order: the study's agents, other agents, the baselines."""
    agents = [*AGENTS, *(a for a in known_agents() if a not in AGENTS), *BASELINES]
    present = set(labels)
    return [name for a in agents for c in CONDITIONS if (name := label(a, c)) in present]


def agent_families(family: ConfigFamily, agents: Sequence[str]) -> dict[str, ConfigFamily]:
    """Each agent's config family (the user's overrides, that agent); a ConfigError unless
    the agents share gamma and H (one return, one optimum)."""
    for agent in agents:
        agent_spec(agent)  # an unknown agent: a ConfigError naming the known ones
    families = {a: ConfigFamily(family.variant_overrides({"agent": a})) for a in agents}
    for key in ("gamma", "horizon"):
        values = {a: getattr(f.cfg.agent, key) for a, f in families.items()}
        if len(set(values.values())) > 1:
            raise ConfigError(
                f"the comparison measures every agent against one optimum of one return, "
                f"but agent.{key} differs: {values}; set them equal"
            )
    return families


@dataclass
class Trained:
    """Every learner of the comparison, measured."""

    cells: dict[str, Cell]
    """The study's agents: agent -> its cell (training result, evaluations, criteria)."""
    learned: pd.DataFrame
    """Both criteria per learner of every agent and baseline (column ``criterion``)."""
    log: pd.DataFrame
    """The tidy learning log of every agent and baseline."""
    references: pd.DataFrame
    evaluations: pd.DataFrame
    visual_optimum: Optimum
    return_optima: dict[str, Optimum]


def train_all(
    family: ConfigFamily, surrogate: Simulator, agents: Sequence[str] = AGENTS, n_jobs: int = 0
) -> Trained:
    """Train the agents (one cell each, sharing the optima) and the two baselines."""
    families = agent_families(family, agents)
    cfg = next(iter(families.values())).cfg
    task = RBFNPushTask.from_config(surrogate, cfg)
    rewards = {name: family.variant(reward=name).reward for name in CONDITIONS}
    gamma, seeds = cfg.agent.gamma, [cfg.seed + i for i in range(cfg.n_seeds)]
    ppo_seeds = [cfg.seed + i for i in range(cfg.ppo.n_seeds)]
    # PPO's jobs run in worker processes from here on, while this process trains the rest
    ppo_result = start_ppo_learners(
        task, rewards, gamma, cfg.ppo, cfg.metrics, ppo_seeds, n_jobs=n_jobs or -1
    )
    cells, optima = {}, None
    for agent, agent_family in families.items():
        cells[agent] = cell = run_cell(agent_family, surrogate, optima)
        optima = (cell.visual_optimum, cell.return_optima)
    with single_thread():
        cmaes = train_cmaes(task, rewards, gamma, cfg.blackbox, cfg.metrics, seeds)
    ppo = ppo_result()
    visual, return_optima = optima
    r_opt = {name: optimum.nominal_return for name, optimum in return_optima.items()}
    baselines = []
    for run in (ppo, cmaes):
        references = run.references.assign(r_opt=run.references.condition.map(r_opt))
        baselines.append((run.log, run.evaluations, references))
    learned = [c.learned.drop(columns=["arm", "visual_unit", "lobe"]) for c in cells.values()]
    learned += [measure(log, ev, refs, visual, cfg.metrics) for log, ev, refs in baselines]
    logs = [c.result.log for c in cells.values() if c.result is not None]
    return Trained(
        cells=cells,
        learned=labelled(pd.concat(learned, ignore_index=True)),
        log=pd.concat([*logs, *(log for log, _, _ in baselines)], ignore_index=True),
        references=pd.concat(
            [*(c.references for c in cells.values()), *(r for _, _, r in baselines)],
            ignore_index=True,
        ),
        evaluations=pd.concat(
            [*(c.evaluations for c in cells.values()), *(e for _, e, _ in baselines)],
            ignore_index=True,
        ),
        visual_optimum=visual,
        return_optima=return_optima,
    )


def summary_table(learned: pd.DataFrame) -> pd.DataFrame:
    """The headline table, one row per criterion, agent and condition: seeds, share learned,
    median episodes before learned (censored runs at their budget), budget, median final
    and area-under-curve normalised task outcome (at the common horizon)."""
    learned = in_label_order(learned)
    learned = learned.iloc[(learned.criterion != PRIMARY).argsort(kind="stable")]
    return (
        learned.groupby(["criterion", "agent", "condition", "label"], sort=False)
        .agg(
            seeds=("seed", "size"),
            learned=("learned", "mean"),
            median=("episodes_before_learned", "median"),
            budget=("budget", "first"),
            final_outcome=("final_outcome", "median"),
            auc_outcome=("auc_outcome", "median"),
        )
        .reset_index()
    )


def sensitivity_table(
    trained: Trained, thresholds: Sequence[float], windows: Sequence[int], cfg: PushPathConfig
) -> pd.DataFrame:
    """Each claim's verdict label and medians for every threshold, under both criteria:
    the task outcome (``window`` empty: it has ``metrics.eval_keep`` instead) and the return
    for every moving-average window. Columns: criterion, threshold, window, claim, stratum,
    verdict, median_a, median_b."""
    metrics, visual = cfg.metrics, trained.visual_optimum.visual_outcome
    rows = []
    for threshold in thresholds:
        points = [(PRIMARY, None)] + [("return", window) for window in windows]
        for criterion, window in points:
            if criterion == PRIMARY:
                learned = task_outcome_learned(
                    trained.evaluations, visual, threshold, metrics.eval_keep
                )
            else:
                learned = episodes_before_learned(
                    trained.log, trained.references, threshold, window
                )
            for row in claim_rows(learned, ALL_CLAIMS, seed=cfg.seed, n_resamples=999):
                rows.append(
                    {
                        "criterion": criterion,
                        "threshold": threshold,
                        "window": window,
                        "claim": row["claim"],
                        "stratum": row["stratum"],
                        "verdict": row["verdict"].label(),
                        "median_a": row["median_a"],
                        "median_b": row["median_b"],
                    }
                )
    return pd.DataFrame(rows).astype({"window": "Int64"})


def transfer(
    cfg: PushPathConfig, trained: Trained, frame: pd.DataFrame
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The learned paths of each agent's first ``metrics.n_transfer`` seeds (per condition)
    in the pybullet scene, against the best continuous straight push found there
    (:func:`~pushpath.metrics.transfer.search_for_task`): the table and the search's pushes."""
    last_seed = cfg.seed + min(cfg.n_seeds, cfg.metrics.n_transfer)
    tables = []
    with PushScene(cfg.scene, cfg.sensors) as scene:
        task = next(iter(trained.cells.values())).task
        search = search_for_task(scene, task, frame, cfg.metrics)
        for cell in trained.cells.values():
            if cell.result is None:
                continue
            picks = [i for i, s in enumerate(cell.result.learners.seeds) if s < last_seed]
            tables.append(
                transfer_table(scene, cell.task, cell.result, frame, picks, continuous=search.best)
            )
    return labelled(pd.concat(tables, ignore_index=True)), search.evaluations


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


def verdict_lines(tests: pd.DataFrame, transferred: pd.DataFrame) -> list[str]:
    """The verdicts in words, primary criterion first (per claim and stratum), and the
    physics gain of the learned paths over the best continuous straight push (deg)."""
    lines = []
    for criterion in (PRIMARY, "return"):
        lines.append(f"criterion {criterion}:")
        for row in tests[tests.criterion == criterion].itertuples():
            lines.append(f"  {row.claim} [{row.stratum}]: {row.verdict}")
    gain = transferred.groupby("agent").achieved_minus_continuous.mean()
    lines.append(
        "learned paths vs the best continuous straight push in pybullet (deg): "
        + ", ".join(f"{a} {v:+.2f}" for a, v in gain.items())
    )
    return lines


def comparison_metrics(
    summary: pd.DataFrame, optima: pd.DataFrame, transfer_values: dict, trained: Trained
) -> dict:
    """The numbers ``metrics/comparison.json`` records."""
    values = {"optimum_visual_outcome_deg": trained.visual_optimum.visual_outcome}
    for criterion, part in summary.groupby("criterion", sort=False):
        keys = [f"{a}/{c}" for a, c in zip(part.agent, part.condition, strict=True)]
        values[criterion] = {
            "median_episodes": dict(zip(keys, part["median"].astype(float), strict=True)),
            "fraction_learned": dict(zip(keys, part["learned"].astype(float), strict=True)),
        }
    values["optimum_nominal_return"] = {  # the returns' optima (the task's is in deg, above)
        r.condition: float(r.nominal_return)
        for r in optima.itertuples()
        if r.condition in CONDITIONS
    }
    values["transfer"] = transfer_values
    return values


@dataclass
class ComparisonStep:
    """What notebook 06 displays (every file is written by :func:`run`)."""

    header: str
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
    family: ConfigFamily, out: Results, agents: Sequence[str] = AGENTS, n_jobs: int = 0
) -> ComparisonStep:
    """The whole comparison (module docstring); writes every file of notebook 06."""
    cfg, metrics = family.cfg, family.cfg.metrics
    surrogate = load_simulator(cfg, out.input("surrogate"), out.input("data"))
    frame, _ = load_dataset(out.input("data"), cfg)
    trained = train_all(family, surrogate, agents, n_jobs)
    optima = optimum_table(trained.return_optima)
    optima = pd.concat(
        [optima, optimum_table({"task_outcome": trained.visual_optimum})], ignore_index=True
    )
    out.table(optima, "comparison_optima")
    columns = [c for c in REFERENCE_COLUMNS if c in trained.references]
    references = trained.references.groupby(["agent", "condition"])[columns].mean()
    out.table(references.reset_index(), "comparison_reference_returns")
    learned = trained.learned
    out.data(learned, "comparison_episodes_before_learned")
    summary = summary_table(learned)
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
    aggregates = aggregate_table(learned[learned.criterion == PRIMARY], ALL_CLAIMS, **options)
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
    return ComparisonStep(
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
        verdicts=verdict_lines(texts, transferred),
        metrics=values,
    )


def figures(out: Results) -> dict[str, plt.Figure]:
    """Every figure of notebook 06, drawn from the files :func:`run` wrote."""
    data, tables = out.root / "data", out.root / "tables"
    learned = pd.read_csv(data / "comparison_episodes_before_learned.csv")
    primary = learned[learned.criterion == PRIMARY]
    km = pd.read_csv(data / "comparison_not_yet_learned.csv")
    outcome = pd.read_csv(data / "comparison_task_outcome_curves.csv")
    curves = pd.read_csv(data / "comparison_learning_curves.csv")
    criterion = pd.read_csv(data / "comparison_criterion.csv").iloc[0]
    transferred = pd.read_csv(tables / "comparison_transfer.csv")
    figs = {
        "comparison_episodes_before_learned": plotting.plot_episodes_before_learned(
            primary, EPISODES_BEFORE_LEARNED_RANGE, label_order(primary.label)
        ),
        "comparison_not_yet_learned": plotting.plot_not_yet_learned(
            km[km.criterion == PRIMARY], label_order(km.label)
        ),
        "comparison_task_outcome": plotting.plot_median_curves(
            outcome, "normalised", "normalised task outcome (noise-free policy mean)"
        ),
        "comparison_learning_curves": plotting.plot_median_curves(
            curves, "normalised_ma", "normalised return (moving avg)"
        ),
        "comparison_transfer": plot_transfer(transferred),
        "comparison_straight_pushes": plot_straight_pushes(
            transferred, pd.read_csv(data / "comparison_straight_search.csv")
        ),
    }
    figs["comparison_episodes_before_learned"].axes[0].set_title(
        "Primary criterion: task outcome", fontsize=9
    )
    for name in ("comparison_task_outcome", "comparison_learning_curves"):
        figs[name].axes[0].axhline(criterion.learned_threshold, color="grey", ls="--", lw=0.8)
    return figs


def plot_transfer(transferred: pd.DataFrame) -> plt.Figure:
    """Achieved (pybullet) against predicted (RBFN) r_stepV per learned path, the diagonal,
    and the best continuous straight push found in physics. Conditions of one agent often
    learn the same path: colour is the agent, the marker the condition, points are open."""
    fig, ax = plt.subplots(figsize=(6.0, 4.5), layout="constrained")
    for (agent, condition), part in transferred.groupby(["agent", "condition"], sort=False):
        ax.scatter(
            part.predicted_r_stepV,
            part.achieved_r_stepV,
            s=70 if condition == "visual" else 28,
            marker="o" if condition == "visual" else "D",
            facecolors="none",
            edgecolors=f"C{sorted(set(transferred.agent)).index(agent)}",
            linewidths=1.3,
            label=label(agent, condition),
        )
    values = [transferred.predicted_r_stepV, transferred.achieved_r_stepV]
    low = min(v.min() for v in values)
    high = max(*(v.max() for v in values), transferred.continuous_r_stepV.max())
    ax.plot([low, high], [low, high], color="grey", lw=0.8, label="y = x (achieved = predicted)")
    ax.axhline(
        transferred.continuous_r_stepV.iloc[0],
        color="goldenrod",
        ls="--",
        lw=1,
        label="best continuous straight push (physics)",
    )
    ax.set_xlabel("RBFN prediction r_stepV (deg)")
    ax.set_ylabel("achieved in pybullet (deg)")
    ax.legend(fontsize=7)
    return fig
