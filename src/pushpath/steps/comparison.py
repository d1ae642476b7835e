"""Notebook 06: the study's comparison, end to end on the learned simulator.

:func:`run` trains every agent under both reward conditions (each agent's two conditions
in one batch, the study's tables; agents from the registry), finds each condition's
offline optimum (CEM), computes every learner's R_init and R_opt, trains PPO on the same
simulator as the modern baseline, measures "episodes before learned" and tests the
study's two claims (:mod:`pushpath.metrics.stats`), per stratum and pooled, then over the
``metrics.sensitivity_thresholds`` x ``metrics.sensitivity_windows`` grid; finally it
executes the first ``metrics.n_transfer`` seeds' learned paths in the physics scene
(:mod:`pushpath.metrics.transfer`). :func:`figures` redraws every figure from the files.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd

from .. import plotting
from ..agents import Learners, TrainingResult
from ..agents.registry import agent_spec, known_agents
from ..config import ConfigError, ConfigFamily, PushPathConfig, RewardConfig
from ..density import load_dataset
from ..metrics.learned import (
    episodes_before_learned,
    normalised_curves,
    optimum_table,
    reference_returns,
    visual_outcome_summary,
)
from ..metrics.optimum import Optimum, cem_optimum, single_thread
from ..metrics.stats import CLAIMS, Claim, claim_rows, comparison_table
from ..metrics.transfer import best_straight_push, learned_directions, transfer_table
from ..results import Results
from ..scene import PushScene
from ..scene.animation import record_path, side_by_side, write_gif
from ..study import EPISODES_BEFORE_LEARNED_RANGE
from ..surrogate import RBFNPushTask, Surrogate
from ..tasks import return_weights

AGENTS = ("reinforce", "nac")
"""The study's agents, in the order the tables and figures show them."""
CONDITIONS = ("visual", "visual_haptic")
BASELINE = "ppo"
CLAIMS_WITH_PPO = (*CLAIMS, Claim("NAC faster than PPO", "agent", "nac", "ppo", "condition"))
REFERENCE_COLUMNS = ["r_init", "r_opt", "r_ceiling", "attainable"]
TRANSFER_MEANS = [
    "predicted_r_stepV",
    "achieved_r_stepV",
    "straight_r_stepV",
    "achieved_minus_predicted",
    "achieved_minus_straight",
]


def label(agent: str, condition: str) -> str:
    """How tables and figures name a condition: ``'NAC visual-haptic'`` (the registry's
    label; one line, so CSV cells hold no newline)."""
    name = "PPO" if agent == BASELINE else (agent_spec(agent).label or agent)
    return f"{name} {condition.replace('_', '-')}"


def labelled(table: pd.DataFrame) -> pd.DataFrame:
    """``table`` with a ``label`` column from its ``agent`` and ``condition`` columns."""
    return table.assign(
        label=[label(a, c) for a, c in zip(table.agent, table.condition, strict=True)]
    )


@dataclass
class Comparison:
    """Everything the agents' part of the comparison measured."""

    results: dict[str, TrainingResult]
    """Agent name -> its batched training result (both conditions, all seeds)."""
    optima: dict[str, Optimum]
    """Condition -> CEM optimum on the simulator."""
    log: pd.DataFrame
    """Tidy learning log of all agents (one row per agent, condition, seed, episode)."""
    references: pd.DataFrame
    """R_init, R_opt per learner (columns agent, condition, seed, r_init, r_opt, ...)."""
    tasks: dict[str, RBFNPushTask]


def condition_rewards(family: ConfigFamily) -> dict[str, RewardConfig]:
    """The reward config of each condition under the user's overrides."""
    return {name: family.variant(reward=name).reward for name in CONDITIONS}


def agent_configs(family: ConfigFamily, agents: Sequence[str]) -> dict[str, PushPathConfig]:
    """Each agent's composed config; a ConfigError unless they share gamma and H (both are
    normalised against one optimum of one return)."""
    for agent in agents:
        agent_spec(agent)  # an unknown agent: a ConfigError naming the known ones
    configs = {agent: family.variant(agent=agent) for agent in agents}
    for key in ("gamma", "horizon"):
        values = {agent: getattr(cfg.agent, key) for agent, cfg in configs.items()}
        if len(set(values.values())) > 1:
            raise ConfigError(
                f"the comparison normalises both agents against one optimum of one "
                f"return, but agent.{key} differs: {values}; set them equal"
            )
    return configs


def train_agents(
    family: ConfigFamily,
    surrogate: Surrogate,
    agents: Sequence[str] = AGENTS,
    progress: bool = False,
) -> Comparison:
    """Train every agent under both conditions, find the optima, compute R_init and R_opt."""
    with single_thread():  # small tensors: a second thread only adds contention
        rewards = condition_rewards(family)
        configs = agent_configs(family, agents)
        results, tasks, references, logs = {}, {}, [], []
        optima: dict[str, Optimum] = {}
        for agent, cfg in configs.items():
            task = tasks[agent] = RBFNPushTask.from_config(surrogate, cfg)
            if not optima:
                for name, reward in rewards.items():
                    k, end_factor = return_weights(reward)
                    optima[name] = cem_optimum(task, k, cfg.agent.gamma, end_factor, cfg.metrics)
            seeds = [cfg.seed + i for i in range(cfg.n_seeds)]
            learners = Learners.grid(seeds, list(rewards.values()))
            results[agent] = agent_spec(agent).train(task, cfg.agent, learners, progress)
            logs.append(results[agent].log)
            references.append(
                reference_returns(results[agent], task, optima, cfg.agent.gamma, cfg.metrics)
            )
    return Comparison(
        results,
        optima,
        pd.concat(logs, ignore_index=True),
        pd.concat(references, ignore_index=True),
        tasks,
    )


def _ppo_job(cfg: PushPathConfig, surrogate: Surrogate, reward: RewardConfig, seed: int):
    from ..baselines.ppo import train_ppo

    task = RBFNPushTask.from_config(surrogate, cfg)
    metrics = cfg.metrics
    return train_ppo(
        task, reward, cfg.agent.gamma, cfg.ppo, [seed], metrics.eval_episodes, metrics.eval_seed
    )


def run_ppo(
    family: ConfigFamily,
    surrogate: Surrogate,
    optima: dict[str, Optimum],
    n_jobs: int = 0,
    agents: Sequence[str] = AGENTS,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """PPO learners (``ppo.n_seeds`` per condition), one process per job (joblib).

    PPO gets the agents' gamma and H (their config; the comparison checks they agree).
    Returns the tidy log and the references (R_init of each initial PPO policy, R_opt
    of the condition's CEM optimum). Each learner is seeded: the same numbers for
    any ``n_jobs`` (0: one per core). The jobs get composed configs: none composes.
    """
    from joblib import Parallel, delayed

    cfg = agent_configs(family, agents)[agents[-1]]
    rewards = condition_rewards(family)
    jobs = [(name, cfg.seed + i) for name in CONDITIONS for i in range(cfg.ppo.n_seeds)]
    runs = Parallel(n_jobs=n_jobs or -1)(
        delayed(_ppo_job)(cfg, surrogate, rewards[name], seed) for name, seed in jobs
    )
    log = pd.concat([run.log for run in runs], ignore_index=True)
    references = pd.concat([run.initial_returns for run in runs], ignore_index=True)
    references["r_opt"] = references.condition.map(
        {name: optimum.nominal_return for name, optimum in optima.items()}
    )
    return log, references


def summary_table(learned: pd.DataFrame) -> pd.DataFrame:
    """The headline table, one row per agent and condition: seeds, fraction learned, median
    episodes before learned (censored runs at their budget), budget, median final
    normalised return. ``learned``: :func:`episodes_before_learned`'s rows."""
    return (
        learned.groupby(["agent", "condition"])
        .agg(
            seeds=("seed", "size"),
            learned=("learned", "mean"),
            median=("episodes_before_learned", "median"),
            budget=("budget", "first"),
            final_normalised=("final_normalised", "median"),
        )
        .reset_index()
    )


def sensitivity_table(
    log: pd.DataFrame,
    references: pd.DataFrame,
    thresholds: Sequence[float],
    windows: Sequence[int],
    claims: Sequence[Claim] = CLAIMS_WITH_PPO,
    seed: int = 0,
) -> pd.DataFrame:
    """Each claim's verdict (its :meth:`~pushpath.metrics.stats.Verdict.label`) and medians
    for every learned threshold and window: columns threshold, window, claim, stratum,
    verdict, median_a, median_b."""
    rows = []
    for threshold in thresholds:
        for window in windows:
            learned = episodes_before_learned(log, references, threshold, window)
            for row in claim_rows(learned, claims=claims, seed=seed):
                rows.append(
                    {
                        "threshold": threshold,
                        "window": window,
                        "claim": row["claim"],
                        "stratum": row["stratum"],
                        "verdict": row["verdict"].label(),
                        "median_a": row["median_a"],
                        "median_b": row["median_b"],
                    }
                )
    return pd.DataFrame(rows)


def transfer(cfg: PushPathConfig, comparison: Comparison, frame: pd.DataFrame) -> pd.DataFrame:
    """The learned paths of each agent's first ``metrics.n_transfer`` seeds (per condition)
    executed in the pybullet scene (:func:`~pushpath.metrics.transfer.transfer_table`)."""
    last_seed = cfg.seed + min(cfg.n_seeds, cfg.metrics.n_transfer)
    tables = []
    with PushScene(cfg.scene, cfg.sensors) as scene:
        for agent, result in comparison.results.items():
            picks = [i for i, s in enumerate(result.learners.seeds) if s < last_seed]
            tables.append(transfer_table(scene, comparison.tasks[agent], result, frame, picks))
    return labelled(pd.concat(tables, ignore_index=True))


ANIMATION = "push_animation"
"""``figures/push_animation.gif``: the best transferred learned path beside the best
straight push of the grid, in the physics scene."""


def animate(
    cfg: PushPathConfig,
    comparison: Comparison,
    transferred: pd.DataFrame,
    frame: pd.DataFrame,
    out: Results,
) -> Path:
    """Render the learned path that achieved the most in physics and the grid's best
    straight push from the animation camera, side by side (:mod:`pushpath.scene.animation`)."""
    best = transferred.loc[transferred.achieved_r_stepV.idxmax()]
    result, task = comparison.results[best.agent], comparison.tasks[best.agent]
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
    """The verdicts in words: per claim, each stratum's and the pooled; and the physics gain
    of the learned paths over the best straight push (deg)."""
    lines = []
    for claim, part in tests.groupby("claim", sort=False):
        lines.append(f"{claim}:")
        lines += [f"  {row.stratum}: {row.verdict}" for row in part.itertuples()]
    gain = transferred.groupby("agent").achieved_minus_straight.mean()
    lines.append(
        "learned paths vs the best straight push in pybullet (deg): "
        + ", ".join(f"{a} {v:+.2f}" for a, v in gain.items())
    )
    return lines


def comparison_metrics(
    summary: pd.DataFrame, optima: pd.DataFrame, transferred: pd.DataFrame
) -> dict:
    """The numbers ``metrics/comparison.json`` records."""
    keys = [f"{a}/{c}" for a, c in zip(summary.agent, summary.condition, strict=True)]
    achieved = transferred.groupby("agent").achieved_r_stepV.mean()
    return {
        "median_episodes": dict(zip(keys, summary["median"].astype(float), strict=True)),
        "fraction_learned": dict(zip(keys, summary["learned"].astype(float), strict=True)),
        "optimum_nominal_return": {
            r.condition: float(r.nominal_return) for r in optima.itertuples()
        },
        "transfer_achieved_r_stepV": {k: float(v) for k, v in achieved.items()},
    }


@dataclass
class ComparisonStep:
    """What notebook 06 displays (every file is written by :func:`run`)."""

    header: str
    optima: pd.DataFrame
    references: pd.DataFrame
    """Means per agent and condition of :data:`REFERENCE_COLUMNS`."""
    learners: dict
    summary: pd.DataFrame
    visual: pd.DataFrame
    """Medians per agent and condition of the first/last visual outcome."""
    tests: pd.DataFrame
    sensitivity: pd.DataFrame
    transfer: pd.DataFrame
    """Means per condition label of :data:`TRANSFER_MEANS`."""
    verdicts: list[str]
    metrics: dict


def run(
    family: ConfigFamily, out: Results, agents: Sequence[str] = AGENTS, n_jobs: int = 0
) -> ComparisonStep:
    """The whole comparison: train, PPO, episodes before learned, claims, physics; writes
    every table, data and metrics file of notebook 06."""
    cfg, metrics = family.cfg, family.cfg.metrics
    surrogate = Surrogate.load(out.input("surrogate"))
    frame, _ = load_dataset(out.input("data"), cfg)
    comparison = train_agents(family, surrogate, agents)
    optima = optimum_table(comparison.optima)
    out.table(optima, "comparison_optima")
    references = comparison.references.groupby(["agent", "condition"])[REFERENCE_COLUMNS].mean()
    out.table(references.reset_index(), "comparison_reference_returns")

    ppo_log, ppo_refs = run_ppo(family, surrogate, comparison.optima, n_jobs, agents)
    log = pd.concat([comparison.log, ppo_log], ignore_index=True)
    refs = pd.concat([comparison.references, ppo_refs], ignore_index=True)
    threshold, window = metrics.learned_threshold, metrics.window
    learned = labelled(episodes_before_learned(log, refs, threshold, window))
    out.data(learned, "comparison_episodes_before_learned")
    summary = summary_table(learned)
    out.table(summary, "comparison_summary")
    out.data(labelled(normalised_curves(log, refs, window)), "comparison_learning_curves")
    out.data(
        pd.DataFrame({"learned_threshold": [threshold], "window": [window]}), "comparison_criterion"
    )
    visual = visual_outcome_summary(log, window)
    out.table(visual, "comparison_visual_outcome")

    tests = comparison_table(learned, claims=CLAIMS_WITH_PPO, seed=cfg.seed)
    out.table(tests, "comparison_tests")
    sensitivity = sensitivity_table(
        log, refs, metrics.sensitivity_thresholds, metrics.sensitivity_windows, seed=cfg.seed
    )
    out.table(sensitivity, "comparison_sensitivity")
    transferred = transfer(cfg, comparison, frame)
    out.table(transferred, "comparison_transfer")
    animate(cfg, comparison, transferred, frame, out)
    values = comparison_metrics(summary, optima, transferred)
    out.metrics(values, "comparison")
    return ComparisonStep(
        header=f"{cfg.n_seeds} seeds per condition; learned: moving average (window {window}) "
        f"of the normalised return >= {threshold}",
        optima=optima,
        references=references,
        learners=log.groupby(["agent", "condition"]).seed.nunique().to_dict(),
        summary=summary.set_index(["agent", "condition"]),
        visual=visual.groupby(["agent", "condition"])[["initial", "final", "change"]].median(),
        tests=tests,
        sensitivity=sensitivity.pivot_table(
            index=["claim", "stratum"],
            columns=["threshold", "window"],
            values="verdict",
            aggfunc="first",
        ),
        transfer=transferred.groupby("label")[TRANSFER_MEANS].mean(),
        verdicts=verdict_lines(tests, transferred),
        metrics=values,
    )


def label_order(labels: Sequence[str]) -> list[str]:
    """Condition labels in display order: the study's agents, other agents, then PPO."""
    agents = [*AGENTS, *(a for a in known_agents() if a not in AGENTS), BASELINE]
    order = [label(a, c) for a in agents for c in CONDITIONS]
    present = set(labels)
    return [name for name in order if name in present]


def figures(out: Results) -> dict[str, plt.Figure]:
    """Every figure of notebook 06, drawn from the files :func:`run` wrote."""
    data, tables = out.root / "data", out.root / "tables"
    learned = pd.read_csv(data / "comparison_episodes_before_learned.csv")
    curves = pd.read_csv(data / "comparison_learning_curves.csv")
    threshold = float(pd.read_csv(data / "comparison_criterion.csv").learned_threshold.iloc[0])
    figs = {
        "comparison_episodes_before_learned": plotting.plot_episodes_before_learned(
            learned, EPISODES_BEFORE_LEARNED_RANGE, label_order(learned.label)
        ),
        "comparison_learning_curves": plotting.plot_median_curves(
            curves, "normalised_ma", "normalised return (moving avg)"
        ),
        "comparison_visual_outcome": plotting.plot_median_curves(
            curves, "visual_outcome_ma", "r_stepV(x_H) (deg, moving avg)"
        ),
        "comparison_transfer": plot_transfer(pd.read_csv(tables / "comparison_transfer.csv")),
    }
    figs["comparison_learning_curves"].axes[0].axhline(threshold, color="grey", ls="--", lw=0.8)
    return figs


def plot_transfer(transferred: pd.DataFrame) -> plt.Figure:
    """Achieved (pybullet) against predicted (RBFN) r_stepV per learned path, the diagonal,
    and the best straight push of the grid. Conditions of one agent often learn the same
    path: colour is the agent, the marker the condition, and the points are open so that
    one does not hide the other."""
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
    low = min(transferred.predicted_r_stepV.min(), transferred.achieved_r_stepV.min())
    high = max(
        transferred.predicted_r_stepV.max(),
        transferred.achieved_r_stepV.max(),
        transferred.straight_r_stepV.max(),
    )
    ax.plot([low, high], [low, high], color="grey", lw=0.8, label="y = x (achieved = predicted)")
    ax.axhline(
        transferred.straight_r_stepV.iloc[0],
        color="goldenrod",
        ls="--",
        lw=1,
        label="best straight push of the grid",
    )
    ax.set_xlabel("RBFN prediction r_stepV (deg)")
    ax.set_ylabel("achieved in pybullet (deg)")
    ax.legend(fontsize=7)
    return fig
