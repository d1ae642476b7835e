"""The sweep's cells joined into readings, and each claim's verdict per reading.

:func:`collect` reads a finished multirun folder (every job's ``cell.json`` must exist);
:func:`run_in_process` computes the same cells in this process (the multirun's
reference, and a way to run a corner of the grid from a notebook). A *reading* is one
lobe, NAC update, REINFORCE learning rate and criterion; each distinct comparison of the
sweep is tested once (:func:`comparisons`), Holm across the whole sweep.
"""

from __future__ import annotations

import itertools
import json
import re
from collections.abc import Iterator, Sequence
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd
import seaborn as sns
from matplotlib import colors

from ..config import ConfigFamily, config_hash
from ..metrics.stats import (
    ALPHA,
    CLAIMS,
    INCONCLUSIVE,
    NOT_REPRODUCED,
    NOT_TESTABLE,
    SUPPORTED,
    Claim,
    claim_rows,
    one_family,
    outcome_table,
)
from ..results import Results
from ..surrogate import configured_simulator, data_folder, surrogate_folder
from ..vocabulary import PRIMARY_CRITERION
from . import ARM_KEY, ARMS, READING_ARMS, primary_reading, sweep_axes, sweep_grid
from .app import CELL_NAME, LEARNED_NAME
from .cell import run_cell

READING_COLUMNS = [*sweep_axes(), *READING_ARMS, "criterion"]
"""What names a reading (the open choices of issue 11): every sweep axis, the arms' settings,
the criterion."""


class IncompleteSweepError(RuntimeError):
    """A multirun folder with a job that did not finish."""


def collect(sweep_dir: Path, expected: int | None = None) -> pd.DataFrame:
    """Every finished job's ``learned.csv`` of a multirun folder, concatenated.

    Job folders are Hydra's numbered ones (``0``, ``1``, ...; a launcher's own folders such
    as submitit's ``.submitit`` are not jobs). Raises :class:`IncompleteSweepError` naming
    the jobs without ``cell.json`` (a failed or interrupted job) or, with ``expected``,
    when fewer jobs exist than the grid has cells; FileNotFoundError for no jobs at all.
    """
    sweep_dir = Path(sweep_dir)
    jobs = (
        sorted(
            (p for p in sweep_dir.iterdir() if p.is_dir() and p.name.isdigit()),
            key=lambda p: int(p.name),
        )
        if sweep_dir.is_dir()
        else []
    )
    if not jobs:
        raise FileNotFoundError(f"{sweep_dir}: no job folders (run pushpath sweep first)")
    unfinished = [p.name for p in jobs if not (p / CELL_NAME).is_file()]
    if unfinished:
        raise IncompleteSweepError(
            f"{sweep_dir}: job(s) {', '.join(unfinished)} did not finish (no {CELL_NAME}); "
            "rerun the sweep"
        )
    if expected is not None and len(jobs) != expected:
        raise IncompleteSweepError(
            f"{sweep_dir}: {len(jobs)} job folders for a grid of {expected} cells; rerun the sweep"
        )
    frames = []
    for job in jobs:
        cell = json.loads((job / CELL_NAME).read_text())
        frames.append(pd.read_csv(job / LEARNED_NAME).assign(job=job.name, seconds=cell["seconds"]))
    return pd.concat(frames, ignore_index=True)


def cells_table(sweep_dir: Path) -> pd.DataFrame:
    """One row per finished job of a multirun folder: its ``cell.json`` (arm, unit, lobe,
    seeds, diverged learners, the CEM optimum of r_stepV(x_H) in deg, seconds)."""
    rows = []
    for path in sorted(Path(sweep_dir).glob(f"*/{CELL_NAME}"), key=lambda p: int(p.parent.name)):
        cell = json.loads(path.read_text())
        rows.append(
            {"job": int(path.parent.name), **cell, "overrides": " ".join(cell["overrides"])}
        )
    return pd.DataFrame(rows)


def cells_of(grid: dict[str, Sequence]) -> Iterator[list[str]]:
    """Every cell of a grid (override key -> values) as override strings, in Hydra's order."""
    keys = list(grid)
    for values in itertools.product(*(grid[key] for key in keys)):
        yield [f"{key}={value}" for key, value in zip(keys, values, strict=True)]


def run_in_process(grid: dict[str, Sequence], base: Sequence[str] = ()) -> pd.DataFrame:
    """The cells of ``grid`` (with ``base`` overrides first) computed here, one after
    another: the same rows as :func:`collect` of the multirun (tested)."""
    frames, surrogates = [], {}
    for cell in cells_of(grid):
        family = ConfigFamily([*base, *cell])
        cfg = family.cfg
        # what the simulator is made from: the folders, its group, the rbfn group's folds
        key = (surrogate_folder(cfg), data_folder(cfg), config_hash(cfg.surrogate))
        key += (config_hash(cfg.rbfn),) if cfg.surrogate.kind != "rbfn" else ()
        if key not in surrogates:
            surrogates[key] = configured_simulator(cfg)
        frames.append(run_cell(family, surrogates[key]).learned)
    return pd.concat(frames, ignore_index=True)


def comparisons(learned: pd.DataFrame) -> Iterator[tuple[dict, Claim, pd.DataFrame]]:
    """Each distinct comparison of the sweep's learners, once: per value of every sweep axis
    and criterion, claim 1 (NAC faster) for every NAC arm against every REINFORCE arm, and
    claim 2 (visual-haptic faster) for every arm. Yields the comparison's reading
    (:data:`READING_COLUMNS` it fixes; claim 2 names one arm, so the other arm's column is
    absent), the claim and its learners' rows."""
    nac_claim, haptic_claim = CLAIMS
    column_of = {agent: column for column, agent in READING_ARMS.items()}
    by = [*sweep_axes(), "criterion"]
    for key, part in learned.groupby(by, sort=True):
        where = dict(zip(by, key, strict=True))
        present = [arm for arm in ARMS if arm in set(part.arm)]
        by_agent = {a: [arm for arm in present if ARMS[arm][0] == a] for a in column_of}
        for pair in itertools.product(*(by_agent[a] for a in READING_ARMS.values())):
            reading = {column_of[ARMS[arm][0]]: ARMS[arm][2] for arm in pair}
            yield {**where, **reading}, nac_claim, part[part.arm.isin(pair)]
        for arm in present:
            agent, _, value = ARMS[arm]
            yield {**where, column_of[agent]: value}, haptic_claim, part[part.arm == arm]


VERDICT_CODES = {NOT_REPRODUCED: -1, INCONCLUSIVE: 0, SUPPORTED: 1, NOT_TESTABLE: 2}
"""Each verdict's code in :func:`plot_verdicts` (its colour: :data:`VERDICT_COLOURS`)."""


def verdict_table(learned: pd.DataFrame, seed: int = 0, alpha: float = ALPHA, **options):
    """The verdict of every distinct comparison of the sweep (:func:`comparisons`), Holm
    across all of them (the whole sweep is one family: :func:`~pushpath.metrics.stats.
    one_family`): the reading's columns (:data:`READING_COLUMNS`, blank where a claim-2 row
    names one arm), then :func:`~pushpath.metrics.stats.claim_family`'s columns
    (``options``: its n_resamples, confidence)."""
    rows, readings_ = [], []
    for reading, claim, part in comparisons(learned):
        found = claim_rows(part.drop(columns=["criterion"]), [claim], seed, alpha=alpha, **options)
        rows += found
        readings_ += [reading] * len(found)
    if not rows:
        raise ValueError(
            "no comparison: the sweep needs a NAC arm and a REINFORCE arm, each under both "
            f"rewards (cells present: {sorted(set(learned.arm))})"
        )
    table = outcome_table(one_family(rows, alpha))
    reading = pd.DataFrame(readings_).reindex(columns=READING_COLUMNS)
    return pd.concat([reading, table], axis=1)


def reading_label(row) -> str:
    """A comparison's reading in one line: ``'main lobe, eNAC standard, REINFORCE 0.005,
    task outcome'`` (an arm its row does not name is left out)."""
    parts = [f"{getattr(row, axis)} {axis}" for axis in sweep_axes()]
    if not pd.isna(row.nac_update):
        parts.append(f"eNAC {row.nac_update}")
    if not pd.isna(row.reinforce_lr):
        parts.append(f"REINFORCE {float(row.reinforce_lr):.3g}")
    return ", ".join([*parts, row.criterion.replace("_", " ")])


VERDICT_COLOURS = {
    NOT_REPRODUCED: "#d6604d",
    INCONCLUSIVE: "#d9d9d9",
    SUPPORTED: "#4393c3",
    NOT_TESTABLE: "#ffffff",
}
"""Each verdict's colour, in :data:`VERDICT_CODES` order."""


def _cell_text(row) -> str:
    """Medians a / b (``>h`` when censored at the horizon h), then the shares learned."""

    def median(side: str) -> str:
        if getattr(row, f"median_censored_{side}", False):
            return f">{int(row.horizon)}"
        return f"{getattr(row, f'median_{side}'):.0f}"

    return f"{median('a')} / {median('b')}\n{row.learned_a:.0%} / {row.learned_b:.0%}"


def plot_verdicts(
    verdicts: pd.DataFrame,
    labels: Sequence[str] | None = None,
    primary: str | None = None,
    marked: str = "the primary reading",
) -> plt.Figure:
    """One row per reading, one column per claim and stratum, coloured by verdict (the key
    below the plot), each cell annotated with the median episodes before learned of a / b
    (a: the claim's faster side; ``>h``: censored at the horizon h) and the shares learned.
    The primary reading is marked and first.

    ``labels``: each verdict row's reading, in the order shown (default
    :func:`reading_label` of the sweep's columns, sorted); ``primary``: the label of the
    row marked with * (default the sweep's primary reading), ``marked`` what it is."""
    from matplotlib.patches import Patch

    primary = reading_label(pd.Series(primary_reading())) if primary is None else primary
    given = labels is not None  # given labels keep their order; the sweep's are sorted
    labels = labels if given else [reading_label(r) for r in verdicts.itertuples()]
    frame = verdicts.assign(
        reading=list(labels),
        column=[f"{r.claim}\n[{r.stratum}]" for r in verdicts.itertuples()],
        code=verdicts.verdict.map(VERDICT_CODES),
        text=[_cell_text(r) for r in verdicts.itertuples()],
    )
    order = sorted(dict.fromkeys(frame.reading), key=lambda s: (s != primary, "" if given else s))
    codes = frame.pivot_table(index="reading", columns="column", values="code", aggfunc="first")
    texts = frame.pivot_table(index="reading", columns="column", values="text", aggfunc="first")
    codes, texts = codes.reindex(order), texts.reindex(order)
    height = max(0.5 * len(order) + 2.6, 4.4)  # title, key and labels need 4 in with 1-2 rows
    fig, ax = plt.subplots(figsize=(4.0 + 2.4 * codes.shape[1], height), layout="constrained")
    sns.heatmap(
        codes,
        annot=texts,
        fmt="",
        cmap=colors.ListedColormap(list(VERDICT_COLOURS.values())),
        vmin=-1.5,
        vmax=2.5,
        cbar=False,
        linewidths=0.5,
        linecolor="#999999",
        annot_kws={"fontsize": 8},
        ax=ax,
    )
    ax.patch.set(facecolor="white", hatch="///", edgecolor="#d0d0d0")  # no such comparison
    ax.set_xlabel("")
    ax.set_ylabel("")
    ax.tick_params(axis="both", labelsize=8)
    ax_labels = [t.get_text() for t in ax.get_yticklabels()]
    ax.set_yticklabels([f"* {t}" if t == primary else t for t in ax_labels])
    handles = [Patch(facecolor=c, edgecolor="#999999", label=v) for v, c in VERDICT_COLOURS.items()]
    handles.append(
        Patch(facecolor="white", hatch="///", edgecolor="#d0d0d0", label="no such comparison")
    )
    fig.legend(handles=handles, loc="outside lower center", ncols=5, fontsize=8, frameon=False)
    ax.set_title(
        f"Verdict per reading (* {marked})\ncells: median episodes before learned "
        "a / b (a: the claim's faster side; >h: censored at the horizon h),\nshare learned a / b",
        fontsize=8,
    )
    return fig


def write_report(learned: pd.DataFrame, out: Results, seed: int = 0, **options) -> pd.DataFrame:
    """Write ``data/sweep_learned.csv.gz`` (every learner of every cell),
    ``tables/sweep_verdicts.csv`` and ``figures/sweep_verdicts.png`` (each atomically);
    returns the verdicts."""
    verdicts = verdict_table(learned, seed=seed, **options)
    out.data(learned, "sweep_learned", compress=True)
    out.table(verdicts, "sweep_verdicts")
    # the figure: the primary criterion (the return's verdicts are in the table)
    fig = plot_verdicts(verdicts[verdicts.criterion == PRIMARY_CRITERION])
    out.figure(fig, "sweep_verdicts")
    plt.close(fig)
    return verdicts


SWEEP_RESULTS = "sweep"
"""``results/sweep/``: the canonical sweep's report (committed), beside the pipeline's."""


def launcher_override(override: str) -> bool:
    """Whether an override only chooses where jobs run (``hydra/launcher=...``,
    ``hydra.launcher.*``): it changes no number (the multirun equals the in-process run)."""
    return override.startswith(("hydra/launcher=", "hydra.launcher."))


def _key(override: str) -> str:
    return override.split("=", 1)[0]


def job_grid(config_overrides: Sequence[str]) -> dict[str, list[str]]:
    """The grid a sweep command runs: ``conf/readings.yaml``'s, with the keys the command
    line sweeps or sets replaced by its values. Every job's config is composed and
    validated here (a ConfigError names a bad override before any job runs), and the grid
    must hold a NAC arm and a REINFORCE arm (else no reading: a ConfigError)."""
    from ..config import ConfigError, compose_config, to_validated
    from ..config.overrides import train_jobs

    grid = dict(sweep_grid())
    for override in config_overrides:
        key, _, value = override.partition("=")
        if key in grid:
            grid[key] = value.split(",")
    fixed = [o for o in config_overrides if _key(o) not in grid]
    for override in fixed:
        key, _, value = override.partition("=")
        if "," in re.sub(r"\[[^\]]*\]|\([^)]*\)|'[^']*'|\"[^\"]*\"", "", value):
            raise ConfigError(
                f"{override}: {key} is not an axis of the sweep ({', '.join(grid)}, "
                "conf/readings.yaml), so its values would be pooled into one comparison; "
                "set one value, or add it to conf/readings.yaml as an axis (docs/extending.md)"
            )
    sweep = [f"{key}={','.join(values)}" for key, values in grid.items()]
    for job in train_jobs([*fixed, *sweep]):
        to_validated(compose_config(job))
    agents = {ARMS[arm][0] for arm in grid[ARM_KEY] if arm in ARMS}
    if agents != set(READING_ARMS.values()):
        raise ConfigError(
            f"+arm={','.join(grid[ARM_KEY])}: a reading needs a NAC arm and a REINFORCE arm "
            f"(arms: {', '.join(ARMS)})"
        )
    return grid


def run_sweep(overrides: Sequence[str] = (), name: str | None = None) -> tuple[Path, pd.DataFrame]:
    """The whole sweep as a Hydra multirun (joblib launcher unless one is given), then its
    report (with ``tables/sweep_cells.csv``, one row per cell). Jobs go to
    ``runs/sweep/<name>/jobs/<n>/`` (``name`` from the overrides), the report to
    ``runs/sweep/<name>/``; the canonical sweep (no overrides but the launcher's)
    also writes ``results/sweep/``. Returns the report folder and the verdicts.

    Raises ConfigError for a bad override (before any job runs), RuntimeError when the
    multirun fails, :class:`IncompleteSweepError` when a job did not finish.
    """
    import shutil
    import subprocess
    import sys

    from ..runs import COMMITTED_RESULTS, RUNS_DIR, run_name

    config_overrides = [o for o in overrides if not launcher_override(o)]
    grid = job_grid(config_overrides)  # a bad override or a grid without a reading fails here
    family = ConfigFamily([o for o in config_overrides if _key(o) not in grid])
    folder = RUNS_DIR / SWEEP_RESULTS / (name or run_name(config_overrides, prefix="sweep"))
    jobs = folder / "jobs"
    shutil.rmtree(jobs, ignore_errors=True)  # a previous sweep's jobs never mix in
    launcher = (
        [] if any(o.startswith("hydra/launcher=") for o in overrides) else ["hydra/launcher=joblib"]
    )
    command = [sys.executable, "-m", "pushpath.readings.app", "-m", *launcher, *overrides]
    command.append(f"hydra.sweep.dir={jobs}")
    if subprocess.run(command).returncode != 0:
        raise RuntimeError(f"the multirun failed (its jobs are in {jobs}): {' '.join(command)}")
    n_cells = 1
    for values in grid.values():
        n_cells *= len(values)
    learned = collect(jobs, expected=n_cells)
    metrics = family.cfg.metrics
    options = dict(
        seed=family.cfg.seed,
        n_resamples=metrics.bootstrap_resamples,
        alpha=metrics.test_alpha,
        confidence=metrics.confidence,
    )
    cells = cells_table(jobs)
    targets = [folder] + ([] if config_overrides else [COMMITTED_RESULTS / SWEEP_RESULTS])
    for target in targets:
        out = Results(target, target)
        verdicts = write_report(learned, out, **options)
        out.table(cells, "sweep_cells")
    return folder, verdicts
