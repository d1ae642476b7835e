"""Notebooks 04 (REINFORCE) and 05 (eNAC): one agent's learners on the RBFN simulator.

:func:`run` trains ``n_seeds`` learners of an agent under both reward conditions in one
batch (the study's table), reports diverged learners, the learning curves (mean over
seeds and t-band of each learner's moving average), first/last-window finals, policy
diagnostics and the learned push paths over the reward landscape, then the agent's
labelled extra runs (:data:`EXTRA_RUNS`: other values of one agent field, same learners),
which train in worker processes (one per core) while this process trains the table's.
Every file is named ``<agent>_...``. :func:`figures` redraws every figure from the files.

The curves' window is ``report.curve_window`` capped at a tenth of the budget
(:func:`curve_window`); sweep values are the report's ``sensitivity_*`` fields (conf/report).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from joblib import delayed

from ..agents import Learners, TrainingResult
from ..agents.app import params_frame
from ..agents.curves import (
    first_and_last,
    mean_curves,
    path_frame,
    policy_diagnostics,
    summarise,
    train_reporting_divergence,
)
from ..agents.kept import train_kept
from ..agents.plots import plot_curves, plot_paths
from ..agents.registry import agent_spec
from ..config import AgentConfig, ConfigError, ConfigFamily, ReportConfig
from ..jobs import start_jobs
from ..metrics.optimum import single_thread
from ..results import Results
from ..surrogate import RBFNPushTask, load_simulator
from ..surrogate.report import reward_landscape
from ..vocabulary import CONDITIONS

LABELS = {"return": "return", "visual_outcome": "visual outcome r_stepV(x_H) (deg)"}
"""Axis labels of the learning curves; the return's names its unit from the run's config
(:data:`RETURN_AXIS` in the titles file)."""
RETURN_AXIS = "return_axis"
"""The titles file's entry for the return's axis label (its unit is the config's)."""
LANDSCAPE_STEP_DEG = 5.0
"""Spacing of the reward landscape under the paths, deg (over the measured range)."""
FINAL_KEYS = ("first_mean", "last_mean", "last_low", "last_high", "fraction_improved")
DIAGNOSTIC_MEANS = (
    "initial_param_norm",
    "final_param_norm",
    "mean_outside_box",
    "mean_beyond_2sigma",
    "saturated_units",
    "max_abs_mean_deg",
)


def curve_window(agent_cfg: AgentConfig, report: ReportConfig) -> int:
    """The learning curves' moving-average window: ``report.curve_window``, at most a tenth
    of ``agent.max_episodes`` (so a short run still shows a curve), at least 1."""
    return max(1, min(report.curve_window, agent_cfg.max_episodes // 10))


def value_key(value) -> str:
    """A sweep value as it appears in metric keys: floats ``:g``, others ``str``."""
    return format(value, "g") if isinstance(value, float) else str(value)


@dataclass(frozen=True)
class Sweep:
    """Extra runs: the same learners with one agent field set to each of
    ``values(agent, report)``.

    The first value is the table's own (its run is the main one, reused); files are
    ``tables/<agent>_<prefix>_diverged``, ``data/<agent>_<prefix>_curves`` and
    ``tables/<agent>_<table>`` (the figure too); metric keys ``<key>_<value>_<condition>_...``.
    """

    field: str
    values: Callable[[AgentConfig, ReportConfig], list]
    prefix: str
    table: str
    key: str
    title: str
    """Figure title, formatted with ``agent`` (the agent's config)."""
    with_diagnostics: bool = False
    """Add the mean final parameter norm and the fraction of mean actions beyond 2 sigma."""


def _rates(agent: AgentConfig, report: ReportConfig) -> list[float]:
    rate = agent.learning_rate
    return [rate] + [float(f"{rate / f:.6g}") for f in report.sensitivity_rate_factors]


def _updates(agent: AgentConfig, report: ReportConfig) -> list[str]:
    return [agent.update] + [u for u in ("standard", "scale_free", "literal") if u != agent.update]


def _batch_sizes(agent: AgentConfig, report: ReportConfig) -> list[int]:
    return sorted({*report.sensitivity_batch_sizes, agent.batch_size})


@dataclass(frozen=True)
class Report:
    """What the step shows of one agent beyond the common part."""

    name: str
    """How titles name the agent."""
    table: str
    """How the curves' title describes the table's setting, formatted with ``agent``."""
    sweeps: tuple[Sweep, ...] = ()
    param_norm_figure: bool = False
    diagnostic_metrics: bool = False
    """Metrics of the fractions outside the box / beyond 2 sigma / saturated units."""


EXTRA_RUNS: dict[str, Report] = {
    "reinforce": Report(
        "REINFORCE",
        "alpha={agent.learning_rate}",
        (
            Sweep(
                "learning_rate",
                _rates,
                "sensitivity",
                "sensitivity_learning_rate",
                "lr",
                "Sensitivity (not the study setting): REINFORCE learning rate",
                with_diagnostics=True,
            ),
        ),
        param_norm_figure=True,
        diagnostic_metrics=True,
    ),
    "nac": Report(
        "eNAC",
        "alpha={agent.learning_rate}, m={agent.batch_size}",
        (
            Sweep(
                "update",
                _updates,
                "update",
                "update_rule",
                "update",
                "Extra runs: eNAC update rules (standard alpha g_n, scale-free, slide's literal)",
            ),
            Sweep(
                "batch_size",
                _batch_sizes,
                "batch_size",
                "batch_size",
                "m",
                "Sensitivity: eNAC batch size m (default {agent.batch_size})",
            ),
        ),
    ),
}
"""Per agent: its title and labelled extra runs; an agent not listed gets none."""


def task_sentence(cfg) -> str:
    """What the task asks and in which unit the return counts, from the config (never typed
    in a notebook): the desired rotation, its lobe, ``reward.visual_unit``, and that the unit
    acts as a step size."""
    roll, pitch, yaw = cfg.reward.desired_rotation
    return (
        f"desired rotation V_r' = ({roll:g}, {pitch:g}, {yaw:g}) (roll, pitch, yaw; the "
        f"{cfg.reward.lobe} lobe); r_stepV enters the return in {cfg.reward.visual_unit} "
        "(reward.visual_unit): the update is linear in the return, so the unit scales the "
        "step as alpha does (pushpath sensitivity tunes alpha per learner: docs/results.md, "
        "'A fair comparison')"
    )


def report_of(agent: str) -> Report:
    """The agent's :class:`Report` (registered agents without one: its label, no sweeps)."""
    return EXTRA_RUNS.get(agent) or Report(agent_spec(agent).label or agent, "")


@dataclass
class LearningStep:
    """What the notebook displays (every file is written by :func:`run`)."""

    header: str
    diverged: pd.DataFrame
    final: pd.DataFrame
    diagnostics: pd.DataFrame
    """Means over seeds per condition of :data:`DIAGNOSTIC_MEANS`."""
    ends: pd.DataFrame
    """Per condition: mean, std, min, max of the paths' end states."""
    sweeps: dict[str, pd.DataFrame] = field(default_factory=dict)
    metrics: dict = field(default_factory=dict)
    findings: list[str] = field(default_factory=list)


def run(family: ConfigFamily, out: Results, agent: str) -> LearningStep:
    """Train ``agent``'s learners under both conditions, measure, write every file."""
    with single_thread():  # small batched tensors: one thread is faster and bit-reproducible
        return _run(family, out, agent)


def _run(family: ConfigFamily, out: Results, agent: str) -> LearningStep:
    spec, report = agent_spec(agent), report_of(agent)
    cfg = family.variant(agent=agent)
    if cfg.task.name != "rbfn":
        raise ConfigError(
            f"the learning step trains on the RBFN simulator: drop the task= override "
            f"(got task={cfg.task.name})"
        )
    rewards = [family.variant(agent=agent, reward=name).reward for name in CONDITIONS]
    surrogate = load_simulator(
        cfg,
        cfg.task.surrogate_dir or out.input("surrogate"),
        cfg.task.data_dir or out.input("data"),
    )
    task = RBFNPushTask.from_config(surrogate, cfg)
    learners = Learners.grid([cfg.seed + i for i in range(cfg.n_seeds)], rewards)
    window = curve_window(cfg.agent, cfg.report)

    # the extra runs train in worker processes while this one trains the study's table
    extra = {
        (sweep.field, value): delayed(train_reporting_divergence)(
            spec.train, task, dataclasses.replace(cfg.agent, **{sweep.field: value}), learners
        )
        for sweep in report.sweeps
        for value in dict.fromkeys(sweep.values(cfg.agent, cfg.report))
        if value != getattr(cfg.agent, sweep.field)
    }
    with start_jobs(extra, -1) as trained:  # an error in the study's run ends them too
        # step 06 compares these very learners: kept with its evaluations, for it or from it
        study = train_kept(task, cfg.agent, learners, eval_every=cfg.metrics.eval_every)
        extra_runs = trained()
    result, diverged, seconds = study.result, study.diverged, study.seconds
    out.table(diverged, f"{agent}_diverged")
    out.data(result.log, f"{agent}_log", compress=True)
    out.data(params_frame(result), f"{agent}_params")
    curves = mean_curves(
        result.log, values=["return", "visual_outcome", "param_norm"], window=window
    )
    out.data(curves, f"{agent}_curves")
    per_learner = first_and_last(result.log, window=window)
    out.data(per_learner, f"{agent}_first_last")
    final = summarise(per_learner)
    out.table(final, f"{agent}_final")
    diagnostics = policy_diagnostics(task, result)
    out.data(diagnostics, f"{agent}_policy_diagnostics")
    thetas, alphas = (
        np.arange(float(task.state_low[i]), float(task.state_high[i]) + 1e-9, LANDSCAPE_STEP_DEG)
        for i in (0, 1)
    )
    landscape = reward_landscape(task, thetas, alphas, task.p_max_mm)
    paths = path_frame(task, result)
    out.data(landscape, f"{agent}_landscape")
    out.data(paths, f"{agent}_paths")

    titles = {
        f"{agent}_learning_curves": f"{report.name}, study table"
        + (f" ({report.table.format(agent=cfg.agent)})" if report.table else "")
        + f": mean and 95% t-band over {cfg.n_seeds} seeds, {window}-episode moving average",
        f"{agent}_paths": f"{report.name}, study table: final mean push paths",
    }
    titles[RETURN_AXIS] = f"return (r_stepV in {cfg.reward.visual_unit})"
    if report.param_norm_figure:
        titles[f"{agent}_param_norm"] = (
            f"{report.name}, study table: parameter norm (mean and 95% band over seeds)"
        )
    metrics = {
        "n_learners": len(learners),
        "n_diverged": len(diverged),
        "train_seconds": round(seconds, 1),
    }
    metrics.update(final_metrics(final, diagnostics, report.diagnostic_metrics))
    metrics["landscape_best_r_stepV"] = float(landscape.r_stepV.max())
    sweeps = {}
    main = (result, diverged)
    runs = {**extra_runs, **{(s.field, getattr(cfg.agent, s.field)): main for s in report.sweeps}}
    for sweep in report.sweeps:
        values = dict.fromkeys(sweep.values(cfg.agent, cfg.report))
        table = sweep_runs(
            sweep, agent, {v: runs[sweep.field, v] for v in values}, task, window, out
        )
        sweeps[sweep.table] = table
        titles[f"{agent}_{sweep.table}"] = sweep.title.format(agent=cfg.agent)
        metrics.update(sweep_metrics(table, sweep))
    out.data(
        pd.DataFrame({"figure": list(titles), "title": list(titles.values())}), f"{agent}_titles"
    )
    out.metrics(metrics, agent)
    ends = paths[paths.step == paths.step.max()]
    header = (
        f"{len(learners)} learners ({cfg.n_seeds} seeds x {len(rewards)} conditions), "
        f"{cfg.agent.max_episodes} episodes; {agent}: learning_rate={cfg.agent.learning_rate}, "
        f"sigma={cfg.agent.sigma}; profile {cfg.profile.name}; curves smoothed over {window}; "
        f"trained in {seconds:.1f} s{' (kept from an earlier run)' if study.loaded else ''}, "
        f"{len(diverged)} of {len(learners)} learners diverged\n" + task_sentence(cfg)
    )
    return LearningStep(
        header=header,
        diverged=diverged,
        final=final,
        diagnostics=diagnostics.groupby("condition")[list(DIAGNOSTIC_MEANS)].mean(),
        ends=ends.groupby("condition")[["theta_deg", "alpha_deg", "length_mm", "r_stepV"]].agg(
            ["mean", "std", "min", "max"]
        ),
        sweeps=sweeps,
        metrics=metrics,
        findings=findings(final, diagnostics, window),
    )


def sweep_runs(
    sweep: Sweep,
    agent: str,
    trained: dict[object, tuple[TrainingResult | None, pd.DataFrame]],
    task,
    window: int,
    out: Results,
) -> pd.DataFrame:
    """Write the sweep's diverged learners, curves and table from its runs (``trained``:
    value -> :func:`~pushpath.agents.curves.train_reporting_divergence`'s result and
    diverged learners, the study's value included); returns the table (:func:`summarise`
    per value)."""
    column, by = sweep.field, [sweep.field, "condition"]
    runs, lost = {}, []
    for value, (run, lost_here) in trained.items():
        runs[value] = run
        lost.append(lost_here.assign(**{column: value}))
    out.table(pd.concat(lost, ignore_index=True), f"{agent}_{sweep.prefix}_diverged")
    done = {value: run for value, run in runs.items() if run is not None}
    logs = pd.concat(
        [run.log.assign(**{column: value}) for value, run in done.items()], ignore_index=True
    )
    out.data(mean_curves(logs, window=window, by=by), f"{agent}_{sweep.prefix}_curves")
    table = summarise(first_and_last(logs, window=window, by=by), by=by)
    if sweep.with_diagnostics:
        diagnostics = pd.concat(
            [policy_diagnostics(task, run).assign(**{column: value}) for value, run in done.items()]
        )
        means = diagnostics.groupby(by)[["final_param_norm", "mean_beyond_2sigma"]].mean()
        table = table.merge(means.add_prefix("mean_").reset_index(), on=by)
    out.table(table, f"{agent}_{sweep.table}")
    return table


def final_metrics(final: pd.DataFrame, diagnostics: pd.DataFrame, fractions: bool) -> dict:
    """Per condition: the final table's numbers of the return and the visual outcome, the
    median final parameter norm and, with ``fractions``, the mean diagnostic fractions."""
    metrics = {}
    for condition in CONDITIONS:
        for metric in ("return", "visual_outcome"):
            row = final[(final.condition == condition) & (final.metric == metric)].iloc[0]
            for key in FINAL_KEYS:
                metrics[f"{condition}_{metric}_{key}"] = float(row[key])
        part = diagnostics[diagnostics.condition == condition]
        metrics[f"{condition}_median_final_param_norm"] = float(part.final_param_norm.median())
        if fractions:
            for name, column in [
                ("fraction_mean_outside_box", "mean_outside_box"),
                ("fraction_mean_beyond_2sigma", "mean_beyond_2sigma"),
                ("fraction_saturated_units", "saturated_units"),
            ]:
                metrics[f"{condition}_{name}"] = float(part[column].mean())
    return metrics


def sweep_metrics(table: pd.DataFrame, sweep: Sweep) -> dict:
    """Per value and condition: the final visual outcome and the fraction improved."""
    metrics = {}
    for row in table[table.metric == "visual_outcome"].to_dict("records"):
        key = f"{sweep.key}_{value_key(row[sweep.field])}_{row['condition']}"
        metrics[f"{key}_visual_outcome_last_mean"] = float(row["last_mean"])
        metrics[f"{key}_fraction_improved"] = float(row["fraction_improved"])
    return metrics


def findings(final: pd.DataFrame, diagnostics: pd.DataFrame, window: int) -> list[str]:
    """The findings in words, one line per condition and metric, and the parameter norms."""
    lines = []
    for condition in CONDITIONS:
        for row in final[final.condition == condition].itertuples():
            lines.append(
                f"{condition}: final {row.metric} {row.last_mean:.3f} (95% CI "
                f"{row.last_low:.3f} to {row.last_high:.3f}; first {window} episodes "
                f"{row.first_mean:.3f}); {row.fraction_improved:.0%} of learners improved"
            )
        part = diagnostics[diagnostics.condition == condition]
        lines.append(
            f"  parameter norm {part.initial_param_norm.median():.2f} -> "
            f"{part.final_param_norm.median():.2f} (median); mean actions outside the "
            f"box {part.mean_outside_box.mean():.0%}, beyond 2 sigma "
            f"{part.mean_beyond_2sigma.mean():.0%}"
        )
    return lines


def _data(out: Results, name: str) -> pd.DataFrame:
    return pd.read_csv(out.root / "data" / f"{name}.csv")


def figures(out: Results, agent: str) -> dict[str, plt.Figure]:
    """Every figure of the agent's step, drawn from the files :func:`run` wrote."""
    titles = dict(_data(out, f"{agent}_titles").itertuples(index=False))
    labels = {**LABELS, "return": titles.get(RETURN_AXIS, LABELS["return"])}
    curves = _data(out, f"{agent}_curves")
    figs = {
        f"{agent}_learning_curves": plot_curves(
            curves[curves.metric != "param_norm"], labels, title=titles[f"{agent}_learning_curves"]
        )
    }
    if f"{agent}_param_norm" in titles:
        fig = plot_curves(
            curves[curves.metric == "param_norm"],
            {"param_norm": "||theta||"},
            title=titles[f"{agent}_param_norm"],
        )
        fig.axes[0].set_yscale("log")
        figs[f"{agent}_param_norm"] = fig
    landscape, paths = _data(out, f"{agent}_landscape"), _data(out, f"{agent}_paths")
    figs[f"{agent}_paths"] = plot_paths(landscape, paths, title=titles[f"{agent}_paths"])
    for sweep in report_of(agent).sweeps:
        figs[f"{agent}_{sweep.table}"] = plot_curves(
            _data(out, f"{agent}_{sweep.prefix}_curves"),
            labels,
            hue=sweep.field,
            row="condition",
            title=titles[f"{agent}_{sweep.table}"],
        )
    return figs
