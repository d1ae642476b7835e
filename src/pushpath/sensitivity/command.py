"""``pushpath sensitivity``: the rounds in order, each a Hydra multirun, then the report.

Arguments are Hydra overrides of three kinds: ``settings.<field>=...`` (what the sweeps
span, ``conf/sensitivity.yaml``), ``hydra/launcher=...`` / ``hydra.launcher.*`` (where
jobs run: joblib here by default, ``hydra/launcher=slurm`` on a cluster) and anything else,
a pushpath config override every job gets (``profile=smoke``, ``lobe=minor``). All are
validated before any job runs. The run folder is ``runs/sensitivity/<name>/`` (one round
folder each, then the report); the canonical run (no settings or config overrides) also
writes ``results/sensitivity/``. Rerun with the same arguments after an interruption:
finished jobs are kept.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd

from ..app_settings import compose_settings
from ..config import ConfigError, ConfigFamily
from ..files import write_json_atomic
from ..locks import exclusive
from ..readings.report import launcher_override
from ..results import Results
from . import plan as planning
from . import plots, report
from .app import APP_CONFIG, PLAN_NAME, done, register_app
from .plan import Job, Settings

RESULTS_NAME = "sensitivity"
"""``results/sensitivity/`` and ``runs/sensitivity/``."""


def split_overrides(overrides: Sequence[str]) -> tuple[list[str], list[str], list[str]]:
    """``(settings, launcher, config)`` overrides (the module docstring's three kinds)."""
    settings = [o for o in overrides if o.lstrip("+~").startswith("settings.")]
    launcher = [o for o in overrides if launcher_override(o)]
    config = [o for o in overrides if o not in settings and o not in launcher]
    return settings, launcher, config


def load_settings(overrides: Sequence[str] = ()) -> Settings:
    """``conf/sensitivity.yaml``'s settings with ``settings.*`` overrides, validated."""
    register_app()
    return compose_settings(APP_CONFIG, overrides, "sensitivity")


def write_plan(folder: Path, settings: Settings, overrides: Sequence[str], jobs: list[Job]) -> Path:
    """A round's ``plan.json`` (atomically)."""
    return write_json_atomic(
        folder / PLAN_NAME,
        {
            "settings": asdict(settings),
            "overrides": list(overrides),
            "jobs": [job.as_dict() for job in jobs],
        },
    )


def run_round(
    folder: Path,
    settings: Settings,
    overrides: Sequence[str],
    jobs: list[Job],
    launcher: Sequence[str],
) -> pd.DataFrame:
    """Write the round's plan, run its jobs as one multirun (unfinished ones only do work),
    and return its rows."""
    folder.mkdir(parents=True, exist_ok=True)
    plan = write_plan(folder, settings, overrides, jobs)
    for stale in folder.iterdir():  # job folders past the plan's end are another plan's
        if stale.is_dir() and stale.name.isdigit() and int(stale.name) >= len(jobs):
            shutil.rmtree(stale)
    chosen = (
        launcher
        if any(o.startswith("hydra/launcher=") for o in launcher)
        else [
            "hydra/launcher=joblib",
            *launcher,
        ]
    )
    todo = [
        i for i, job in enumerate(jobs) if not done(folder / str(i), job, list(overrides), settings)
    ]
    if not todo:  # every job finished in an earlier run: no launch
        return report.collect(folder)
    indices = ",".join(str(i) for i in todo)  # entry i runs in folder i (subdir: ${index})
    command = [
        sys.executable,
        "-m",
        "pushpath.sensitivity.app",
        "-m",
        f"plan={plan}",
        f"index={indices}",
        *chosen,
        f"hydra.sweep.dir={folder}",
    ]
    if subprocess.run(command).returncode != 0:
        raise RuntimeError(
            f"round {folder.name} failed (its jobs are in {folder}): {' '.join(command)}"
        )
    return report.collect(folder)


def _options(family: ConfigFamily) -> dict:
    metrics = family.cfg.metrics
    return dict(seed=family.cfg.seed, n_resamples=metrics.bootstrap_resamples)


def run_sensitivity(overrides: Sequence[str] = (), name: str | None = None) -> Path:
    """Every round, then the report; returns the report folder. ConfigError for a bad
    override (before any job), RuntimeError when a round fails."""
    from ..runs import COMMITTED_RESULTS, RUNS_DIR, run_name

    settings_overrides, launcher, config_overrides = split_overrides(overrides)
    settings = load_settings(settings_overrides)
    family = ConfigFamily(config_overrides)  # a bad config override fails here
    for learner in settings.learners:  # every learner's config composes and validates
        ConfigFamily([*config_overrides, *planning.LEARNERS[learner]])
    slides_k_haptic = family.variant(reward="visual_haptic").reward.k[1]
    canonical = not settings_overrides and not config_overrides
    if name is not None and (not re.fullmatch(r"[A-Za-z0-9._-]+", name) or set(name) == {"."}):
        raise ConfigError(f"--name {name!r}: use letters, digits and . _ - (not only dots)")
    folder = (
        RUNS_DIR
        / RESULTS_NAME
        / (name or run_name([*settings_overrides, *config_overrides], prefix="sensitivity"))
    )
    if set(str(folder)) & set(",= '\"[]{}"):
        raise ConfigError(
            f"{folder}: a run folder's path must not hold , = spaces, quotes or brackets "
            "(Hydra overrides name it); set PUSHPATH_RUNS to a plain path"
        )
    options = _options(family)
    with exclusive(folder / ".lock", str(folder), "wait for it, or choose another --name"):
        curves = run_round(
            folder / "curves", settings, config_overrides, planning.curves_round(settings), launcher
        )
        horizon = report.common_horizon(curves)  # every selection and test is censored here
        options = {**options, "horizon": horizon}
        curve_summary = report.summarise(curves, **options)
        best = report.best_steps(curve_summary)
        chosen = {(r.learner, r.condition): float(r.step) for r in best.itertuples()}
        best_visual = {lr: s for (lr, c), s in chosen.items() if c == "visual"}
        tuned_jobs = planning.tuned_round(chosen)
        tune_jobs = planning.haptic_tune_round(settings, best_visual, slides_k_haptic)
        tuned = run_round(folder / "tuned", settings, config_overrides, tuned_jobs, launcher)
        haptic_tune = run_round(
            folder / "haptic_tune", settings, config_overrides, tune_jobs, launcher
        )
        tune_summary = report.summarise(haptic_tune, **options)
        haptic_best = report.best_steps(
            tune_summary, by=("learner", "haptic_weight", "haptic_reference")
        )
        haptic_jobs = planning.haptic_round(
            {
                (r.learner, float(r.haptic_weight), r.haptic_reference): float(r.step)
                for r in haptic_best.itertuples()
            }
        )
        haptic = run_round(folder / "haptic", settings, config_overrides, haptic_jobs, launcher)
        learned = pd.concat([curves, tuned, haptic_tune, haptic], ignore_index=True)
        targets = [folder] + ([COMMITTED_RESULTS / RESULTS_NAME] if canonical else [])
        jobs = report.jobs_table(folder, planning.ROUNDS)
        for target in targets:
            out = Results(target, target)
            write_report(out, learned, best, haptic_best, options)
            out.table(jobs, "sensitivity_jobs")
        if canonical:  # the page's fair-comparison section reads results/sensitivity/
            from ..pipeline.results_page import RESULTS_PAGE, write_results_page

            write_results_page(COMMITTED_RESULTS, RESULTS_PAGE)
    return folder


def write_report(
    out: Results,
    learned: pd.DataFrame,
    best: pd.DataFrame,
    haptic_best: pd.DataFrame,
    options: dict,
) -> None:
    """The report's data, tables and figures (each atomically)."""
    summary = report.summarise(learned, **options)
    out.table(report.tuned_comparison(summary), "tuned_comparison")
    tuned = learned[learned["round"] == "tuned"]
    haptic = learned[learned["round"] == "haptic"]
    out.data(learned, "sensitivity_learned", compress=True)
    out.table(summary, "sensitivity_settings")
    out.table(best, "sensitivity_best")
    out.table(haptic_best, "haptic_best")
    out.table(report.claim_tests(tuned, haptic, **options), "sensitivity_claims")
    ratios = report.haptic_ratios(tuned, haptic, **options)
    out.table(ratios, "haptic_ratios")
    for fig, figure_name in (
        (plots.plot_sensitivity(summary), "sensitivity"),
        (plots.plot_haptic(ratios), "haptic_weight"),
    ):
        out.figure(fig, figure_name)
        plt.close(fig)
