"""``run_refinement``: the refinement loop, the blind comparison at its push counts, then
the tables and figures.

Arguments are Hydra overrides: ``settings.<field>=...`` (``conf/refinement.yaml``) and any
pushpath config override every round gets (``surrogate=gp``). Both are validated before any
round runs. The loop's rounds run one after the other (each needs the last one's pushes);
then the blind rounds at the loop's counts run in ``settings.n_workers`` processes. Every
finished round is kept in ``.cache/refinement/`` keyed by everything it depends on (config,
settings, package code, library versions, the canonical grid, the pushes added), so a run
started again redoes only the unfinished ones. The canonical run (no overrides) writes
``results/refinement/``; any other ``runs/refinement/<name>/``. Progress: one line per
finished round.
"""

from __future__ import annotations

import json
import time
from collections.abc import Sequence
from dataclasses import asdict, replace
from pathlib import Path

import pandas as pd
from joblib import delayed

from ..config import ConfigError, ConfigFamily
from ..density import load_dataset, save_dataset
from ..files import write_csv_atomic, write_json_atomic
from ..jobs import run_jobs
from ..locks import exclusive
from ..pathstudy.command import json_safe
from ..results import Results
from ..runs import COMMITTED_RESULTS, command_folder
from ..surrogate import data_folder
from . import figure, summary
from .blind import blind_added, blind_rows
from .dataset import BLIND, LOOP, grid_rounds
from .loop import PhysicsOptimum, RoundResult, round_job, run_loop
from .settings import Settings, load_settings, split_overrides

RESULTS_NAME = "refinement"
"""``results/refinement/`` and ``runs/refinement/``."""
OFFGRID_CSV = "robustness_offgrid_pushes.csv"
"""Step 07's held-out physics pushes, in the canonical data folder."""


def output_folder(overrides: Sequence[str]) -> Path:
    """``results/refinement`` for the canonical run (no overrides), else
    ``runs/refinement/<name>``."""
    return command_folder(RESULTS_NAME, overrides)


def physics_optimum(comparison_json: Path, p_max_mm: float) -> PhysicsOptimum:
    """The best straight push in physics: ``transfer.continuous_straight`` of the
    comparison's headline numbers (step 06), at ``p_max_mm``."""
    try:
        best = json.loads(Path(comparison_json).read_text())["transfer"]["continuous_straight"]
    except (OSError, KeyError, json.JSONDecodeError) as error:
        raise ConfigError(
            f"{comparison_json} has no transfer.continuous_straight ({error!r}): run step 06"
        ) from None
    return PhysicsOptimum(
        float(best["theta_deg"]), float(best["alpha_deg"]), p_max_mm, float(best["r_stepV"])
    )


def run_refinement(overrides: Sequence[str] = ()) -> Path:
    """The loop, the blind comparison, the tables and figures; returns the output folder.
    ConfigError for a bad override (before any round)."""
    settings_overrides, config_overrides = split_overrides(overrides)
    settings = load_settings(settings_overrides)
    family = ConfigFamily(config_overrides)  # a bad config override fails here
    for arm in settings.arms:  # every arm's config composes and validates before work
        ConfigFamily([*config_overrides, f"+arm={arm}"])
    cfg = family.cfg
    best = physics_optimum(
        COMMITTED_RESULTS / "metrics" / "comparison.json", float(max(cfg.grid.lengths_mm))
    )
    offgrid = pd.read_csv(data_folder(cfg) / OFFGRID_CSV, keep_default_na=False, na_values=["NaN"])
    folder = output_folder(list(overrides))
    started = time.perf_counter()
    with exclusive(
        folder.parent / f".{folder.name}.lock",
        str(folder),
        "wait for the other pushpath refinement run to finish",
    ):
        loop, frame, stop = run_loop(config_overrides, settings, best, offgrid)
        blind, blind_frame = run_blind(config_overrides, settings, best, offgrid, loop)
        write_outputs(folder, cfg, settings, best, loop + blind, frame, blind_frame, stop)
        seconds = time.perf_counter() - started
        write_json_atomic(
            folder / "metrics" / "refinement_run.json",
            {"settings": asdict(settings), "overrides": list(overrides), "wall_s": round(seconds)},
        )
    print(f"pushpath refinement: done in {seconds:.0f} s, {folder}")
    return folder


def run_blind(
    config_overrides: Sequence[str],
    settings: Settings,
    best: PhysicsOptimum,
    offgrid: pd.DataFrame,
    loop: list[RoundResult],
) -> tuple[list[RoundResult], pd.DataFrame]:
    """The blind rounds at the loop's counts (round 0 is the loop's: the same grid), in
    worker processes, and the blind data set (grid and blind pushes, with ``round``)."""
    counts = [r.pushes_fitted for r in loop]
    rows = blind_rows(config_overrides, settings, max(counts))
    print(f"pushpath refinement: {max(counts)} blind pushes done")
    calls = [
        delayed(round_job)(
            config_overrides,
            settings,
            BLIND,
            k,
            blind_added(rows, counts, counts[k]),
            best,
            offgrid,
        )
        for k in range(1, len(counts))
    ]
    blind = [replace(loop[0], design=BLIND, new_rows=loop[0].new_rows.iloc[:0])]
    for result in run_jobs(calls, settings.n_workers):
        blind.append(result)
        print(
            f"pushpath refinement: blind round {result.round} done "
            f"({result.pushes_fitted} pushes fitted, {result.seconds:.0f} s)"
        )
    cfg = ConfigFamily(list(config_overrides)).cfg
    grid = grid_rounds(load_dataset(data_folder(cfg), cfg)[0])
    added = blind_added(rows, counts, max(counts))
    return blind, pd.concat([grid, added[list(grid.columns)]], ignore_index=True)


def write_outputs(
    folder: Path,
    cfg,
    settings: Settings,
    best: PhysicsOptimum,
    results: list[RoundResult],
    loop_frame: pd.DataFrame,
    blind_frame: pd.DataFrame,
    stop: str,
) -> None:
    """Tables (``tables/``), the versioned data sets and per-path logs (``data/``), the
    headline (``metrics/refinement.json``) and the figures (``figures/``) under ``folder``."""
    metrics = cfg.metrics
    rounds = summary.rounds_table(results)
    loop_rounds = rounds["design"] == LOOP
    rounds["stop_reason"] = ""
    rounds.loc[rounds.index[loop_rounds][-1], "stop_reason"] = stop
    write_csv_atomic(folder / "tables" / "refinement_rounds.csv", rounds, index=False)
    arms = summary.arms_table(results, best.r_stepV, metrics, cfg.seed)
    write_csv_atomic(folder / "tables" / "refinement_arms.csv", arms, index=False)
    paths = summary.stacked(results, "paths")
    write_csv_atomic(folder / "data" / "refinement_paths.csv", paths, index=False)
    learned = summary.stacked(results, "learned")
    write_csv_atomic(folder / "data" / "refinement_learned.csv", learned, index=False)
    results_out = Results(folder, COMMITTED_RESULTS)
    landscapes = summary.stacked(results, "landscape")
    results_out.data(landscapes, "refinement_landscape", compress=True)
    save_dataset(loop_frame, folder / "data" / "refinement_loop", cfg)
    save_dataset(blind_frame, folder / "data" / "refinement_blind", cfg)
    best_dict = asdict(best)
    write_json_atomic(
        folder / "metrics" / "refinement.json",
        json_safe(summary.headline(rounds, arms, best_dict, settings.target_gap_deg, stop)),
    )
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    for name, fig in figure.record_figures(folder).items():
        results_out.figure(fig, name)
        plt.close(fig)
