"""``pushpath paths``: every job of the path study in worker processes, then its tables.

Arguments are Hydra overrides: ``settings.<field>=...`` (``conf/pathstudy.yaml``) and any
pushpath config override every job gets (``scene/object=bottle``). Both are validated
before any job runs. Jobs (:func:`jobs_of`) run in ``settings.n_workers`` processes, each
on one torch thread; a finished job is kept in ``.cache/pathstudy/`` keyed by everything it
depends on (config, settings, package code, library versions, the canonical data set and
simulator), so an interrupted run started again redoes only the unfinished ones. The
canonical run (no overrides) writes ``results/paths/``; any other ``runs/paths/<name>/``.
Progress: one line per finished job (jobs done of total, what it was, its seconds).
"""

from __future__ import annotations

import gzip
import hashlib
import json
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict
from pathlib import Path

import numpy as np
import pandas as pd
from joblib import delayed

from ..cache import PACKAGE, cached, libraries_and_pins
from ..config import ConfigFamily, config_hash
from ..config.paths import cache_dir
from ..density import load_dataset
from ..files import (
    file_sha256,
    tree_sha256,
    write_bytes_atomic,
    write_csv_atomic,
    write_json_atomic,
)
from ..jobs import run_jobs as jobs_in_workers
from ..locks import exclusive
from ..metrics.optimum import single_thread
from ..runs import command_folder
from ..scene import PushScene
from ..surrogate import data_folder, surrogate_folder
from . import dependence, summary, timestep
from .learning import arm_family, learn_in_physics
from .search import search_paths
from .settings import Settings, load_settings, split_overrides
from .task import PhysicsPushTask

RESULTS_NAME = "paths"
"""``results/paths/`` and ``runs/paths/``."""


def output_folder(overrides: Sequence[str]) -> Path:
    """``results/paths`` for the canonical run (no overrides), else ``runs/paths/<name>``."""
    return command_folder(RESULTS_NAME, overrides)


JOB_SOURCES = (
    *("pathstudy/task.py", "pathstudy/learning.py", "pathstudy/search.py"),
    *("pathstudy/dependence.py", "pathstudy/timestep.py"),
    *("agents", "baselines", "config", "density", "metrics", "readings", "scene"),
    *("surrogate", "tasks", "transfer", "numerics.py", "study.py", "vocabulary.py"),
)
"""What the jobs compute with (a change misses the cache); not the tables' or the
notebook's code, which reads the jobs' results."""


def job_code_hash() -> str:
    """sha256 over :data:`JOB_SOURCES`' Python files."""
    parts = []
    for name in JOB_SOURCES:
        path = PACKAGE / name
        parts.append(tree_sha256(path) if path.is_dir() else file_sha256(path))
    return hashlib.sha256("".join(parts).encode()).hexdigest()


def _inputs(config_overrides: Sequence[str], **more) -> dict:
    """What a job depends on (the module docstring)."""
    cfg = ConfigFamily(list(config_overrides)).cfg
    card = Path(surrogate_folder(cfg)) / "rbfn_card.json"
    meta = Path(data_folder(cfg)) / "density_push.meta.json"
    return {
        "config": config_hash(cfg),
        "code": job_code_hash(),
        "versions": libraries_and_pins(),
        "data": json.loads(meta.read_text()) if meta.is_file() else None,
        "simulator": json.loads(card.read_text()) if card.is_file() else None,
        **more,
    }


def _kept(name: str, inputs: dict, compute: Callable[[], object]) -> object:
    """``compute()`` on one torch thread, kept in ``.cache/pathstudy`` (:func:`cached`)."""

    def on_one_thread() -> object:
        with single_thread():
            return compute()

    return cached(cache_dir() / "pathstudy", name, inputs, on_one_thread)


def straight_job(config_overrides: Sequence[str]) -> dict:
    """The best straight push at ``P_max`` in physics (Nelder-Mead from the grid's best)."""
    from ..transfer import best_continuous_straight_push

    def compute() -> dict:
        cfg = ConfigFamily(list(config_overrides)).cfg
        grid = cfg.grid
        frame, _ = load_dataset(data_folder(cfg), cfg)
        bounds = (
            (grid.theta_min_deg, grid.theta_max_deg),
            (grid.alpha_min_deg, grid.alpha_max_deg),
        )
        with PushScene(cfg.scene, cfg.sensors) as scene:
            search = best_continuous_straight_push(
                scene,
                cfg.reward.desired_rotation,
                float(max(grid.lengths_mm)),
                bounds,
                frame,
                cfg.metrics,
            )
        return {**search.best, "pushes": len(search.evaluations), "grid_best": search.grid_best}

    return _kept("straight", _inputs(config_overrides), compute)


def learner_job(config_overrides: Sequence[str], settings: Settings, arm, condition, seed):
    """One learner in physics and on the simulator (:func:`learn_in_physics`)."""
    inputs = _inputs(
        config_overrides,
        arm=arm,
        condition=condition,
        seed=seed,
        reference_episodes=settings.reference_episodes,
    )
    return _kept(
        f"learner-{arm}-{condition}-{seed}",
        inputs,
        lambda: learn_in_physics(
            config_overrides, arm, condition, seed, settings.reference_episodes
        ),
    )


def search_job(config_overrides: Sequence[str], settings: Settings, straight: dict):
    """Every CMA-ES path search run (:func:`search_paths`), every episode logged."""
    start = (float(straight["theta_deg"]), float(straight["alpha_deg"]))

    def compute() -> pd.DataFrame:
        cfg = ConfigFamily(list(config_overrides)).cfg
        with PhysicsPushTask(cfg) as task:
            return search_paths(
                task,
                start,
                settings.search_random_starts,
                settings.search_sigma0,
                settings.search_episodes,
                settings.search_seed,
            )

    inputs = _inputs(
        config_overrides,
        start=list(start),
        settings={k: v for k, v in asdict(settings).items() if k.startswith("search_")},
    )
    return _kept("search", inputs, compute)


def dependence_job(config_overrides: Sequence[str], settings: Settings) -> pd.DataFrame:
    """Random paths against the straight push to their end point and the study's simulators
    (:func:`~.dependence.path_dependence_table`)."""

    def compute() -> pd.DataFrame:
        cfg = ConfigFamily(list(config_overrides)).cfg
        p_max, horizon = float(max(cfg.grid.lengths_mm)), int(cfg.agent.horizon)
        paths = dependence.random_paths(
            cfg.grid,
            cfg.scene.physics,
            horizon,
            p_max,
            settings.dependence_paths,
            settings.dependence_seed,
            settings.dependence_spread_deg,
        )
        simulators = dependence.study_simulators(config_overrides)
        with PushScene(cfg.scene, cfg.sensors) as scene:
            return dependence.path_dependence_table(
                scene,
                paths,
                p_max / horizon,
                cfg.reward.desired_rotation,
                simulators,
                grid=cfg.grid,
            )

    inputs = _inputs(
        config_overrides,
        settings={k: v for k, v in asdict(settings).items() if k.startswith("dependence_")},
    )
    return _kept("dependence", inputs, compute)


def timestep_job(config_overrides: Sequence[str], settings: Settings, straight: dict):
    """The grid subset and the best straight push at every ``settings.timesteps_s``, with the
    config's solver iterations and with them scaled to the time step: two tables."""

    def compute() -> tuple[pd.DataFrame, pd.DataFrame]:
        cfg = ConfigFamily(list(config_overrides)).cfg
        length = float(max(cfg.grid.lengths_mm))
        optimum = timestep.TimestepPush(
            "optimum", float(straight["theta_deg"]), float(straight["alpha_deg"]), length
        )
        pushes = timestep.timestep_pushes(
            cfg.grid, settings.timestep_pushes, settings.timestep_seed, optimum
        )
        physics = cfg.scene.physics
        scaled = timestep.scaled_iterations(physics.solver_iterations, physics.timestep_s)
        return (
            timestep.timestep_table(config_overrides, settings.timesteps_s, pushes),
            timestep.timestep_table(config_overrides, settings.timesteps_s, pushes, scaled),
        )

    inputs = _inputs(
        config_overrides,
        straight=[float(straight["theta_deg"]), float(straight["alpha_deg"])],
        settings={k: v for k, v in asdict(settings).items() if k.startswith("timestep")},
    )
    return _kept("timestep", inputs, compute)


def jobs_of(config_overrides: Sequence[str], settings: Settings, seed0: int) -> dict[str, tuple]:
    """The first phase's jobs by name: ``(function, args)`` (the second needs the straight
    push: the path search)."""
    jobs = {
        "straight": (straight_job, (config_overrides,)),
        "dependence": (dependence_job, (config_overrides, settings)),
    }
    for arm in settings.arms:
        for condition in settings.conditions:
            for seed in range(seed0, seed0 + settings.n_seeds):
                jobs[f"learner {arm} {condition} {seed}"] = (
                    learner_job,
                    (config_overrides, settings, arm, condition, seed),
                )
    return jobs


def run_jobs(jobs: dict[str, tuple], n_workers: int, done_so_far: int, total: int) -> dict:
    """Run ``jobs`` in ``n_workers`` processes (0: one per core), printing a line as each
    finishes; name -> result."""
    names = list(jobs)
    calls = [delayed(_timed)(name, function, args) for name, (function, args) in jobs.items()]
    results = {}
    for name, result, seconds in jobs_in_workers(calls, n_workers, ordered=False):
        results[name] = result
        done_so_far += 1
        print(f"pushpath paths: {done_so_far}/{total} jobs done ({name}, {seconds:.0f} s)")
    return {name: results[name] for name in names}


def _timed(name: str, function, args) -> tuple[str, object, float]:
    started = time.perf_counter()
    result = function(*args)
    return name, result, time.perf_counter() - started


def run_path_study(overrides: Sequence[str] = ()) -> Path:
    """Every job, then the tables; returns the output folder. ConfigError for a bad
    override (before any job)."""
    settings_overrides, config_overrides = split_overrides(overrides)
    settings = load_settings(settings_overrides)
    family = ConfigFamily(config_overrides)  # a bad config override fails here
    for arm in settings.arms:  # every arm's config composes and validates before work
        arm_family(config_overrides, arm, family.cfg.seed)
    folder = output_folder(list(overrides))
    started = time.perf_counter()
    with exclusive(
        folder.parent / f".{folder.name}.lock",
        str(folder),
        "wait for the other pushpath paths run to finish",
    ):
        first = jobs_of(config_overrides, settings, family.cfg.seed)
        total = len(first) + 2
        done = run_jobs(first, settings.n_workers, 0, total)
        straight = done.pop("straight")
        second = {
            "search": (search_job, (config_overrides, settings, straight)),
            "timestep": (timestep_job, (config_overrides, settings, straight)),
        }
        done.update(run_jobs(second, settings.n_workers, total - 2, total))
        learners = [v for k, v in done.items() if k.startswith("learner ")]
        write_tables(folder, family.cfg, straight, learners, done["search"])
        write_physics_tables(folder, family.cfg, done["dependence"], *done["timestep"])
        seconds = time.perf_counter() - started
        write_json_atomic(
            folder / "metrics" / "paths_run.json",
            {"settings": asdict(settings), "overrides": list(overrides), "wall_s": round(seconds)},
        )
    return folder


def write_physics_tables(
    folder: Path, cfg, paths: pd.DataFrame, timesteps: pd.DataFrame, scaled: pd.DataFrame
) -> None:
    """The path-dependence and time-step tables under ``folder`` (CPU times stay out: they
    are not reproducible; ``metrics/paths_run.json`` has the run's wall time)."""
    grid_bins = dependence.grid_bins(cfg.grid)
    write_csv_atomic(folder / "data" / "paths_dependence.csv", paths, index=False)
    write_csv_atomic(
        folder / "tables" / "paths_dependence_summary.csv",
        dependence.dependence_summary(paths),
        index=False,
    )
    write_csv_atomic(
        folder / "tables" / "paths_dependence_map.csv",
        dependence.dependence_map(paths, grid_bins),
        index=False,
    )
    reproducible = timesteps.drop(columns=["cpu_s", "build_cpu_s"])
    write_csv_atomic(folder / "data" / "paths_timestep.csv", reproducible, index=False)
    result = timestep.convergence(timesteps)
    summary = result.summary.drop(
        columns=[c for c in result.summary.columns if "cpu" in c], errors="ignore"
    )
    checks = timestep.solver_check(timesteps, scaled)
    summary["solver_check_max_abs_deg"] = summary["timestep_s"].map(checks)
    write_csv_atomic(folder / "tables" / "paths_timestep.csv", summary, index=False)
    write_csv_atomic(folder / "data" / "paths_timestep_errors.csv", result.errors, index=False)


def write_tables(folder: Path, cfg, straight, learners, search_log) -> None:
    """The study's tables (``tables/``), logs (``data/``) and headline numbers
    (``metrics/paths.json``) under ``folder``."""
    per_learner = summary.learner_table(learners)
    evaluations = pd.concat([r.evaluations for r in learners], ignore_index=True)
    learned = summary.learned_table(evaluations, straight["r_stepV"], cfg.metrics)
    per_learner = per_learner.merge(learned, on=["agent", "condition", "seed"], how="left")
    arms = summary.arm_summary(per_learner, straight["r_stepV"], cfg.metrics, cfg.seed)
    best = summary.search_best(search_log)
    write_csv_atomic(folder / "tables" / "paths_learners.csv", per_learner, index=False)
    write_csv_atomic(folder / "tables" / "paths_learning.csv", arms, index=False)
    write_csv_atomic(folder / "tables" / "paths_search_best.csv", best, index=False)
    write_csv_atomic(folder / "data" / "paths_evaluations.csv", evaluations, index=False)
    write_gzip_csv(folder / "data" / "paths_search_log.csv.gz", search_log)
    straight_row = {k: v for k, v in straight.items() if not isinstance(v, dict)}
    write_csv_atomic(
        folder / "tables" / "paths_straight.csv", pd.DataFrame([straight_row]), index=False
    )
    write_json_atomic(
        folder / "metrics" / "paths.json",
        json_safe(summary.headline(straight, arms, best, per_learner, search_log)),
    )


def write_gzip_csv(path: Path, frame: pd.DataFrame) -> Path:
    """``frame`` as gzip-compressed CSV, atomically; no name or time in the stream, so the
    same table gives the same bytes."""
    packed = gzip.compress(frame.to_csv(index=False).encode(), compresslevel=9, mtime=0)
    return write_bytes_atomic(path, packed)


def json_safe(value):
    """``value`` with every non-finite float as None (JSON has no NaN) and numpy integers as
    ints, through dicts and lists."""
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, list):
        return [json_safe(v) for v in value]
    if isinstance(value, float | np.floating) and not np.isfinite(value):
        return None
    if isinstance(value, np.integer):
        return int(value)
    return value
