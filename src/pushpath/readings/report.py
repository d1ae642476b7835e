"""The sweep's cells joined into readings, and each claim's verdict per reading.

:func:`collect` reads a finished multirun folder (every job's ``cell.json`` must exist);
:func:`run_in_process` computes the same cells in this process (the multirun's
reference, and a way to run a corner of the grid from a notebook). A *reading* is one
visual unit, lobe, NAC update, REINFORCE learning rate and criterion: the rows of its NAC
cell and its REINFORCE cell (:func:`readings`).
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Iterator, Sequence
from pathlib import Path

import pandas as pd

from ..config import ConfigFamily
from ..surrogate import Surrogate
from ..surrogate.env import surrogate_folder
from . import ARMS
from .app import CELL_NAME, LEARNED_NAME
from .cell import run_cell

READING_COLUMNS = ["visual_unit", "lobe", "nac_update", "reinforce_lr", "criterion"]
"""What names a reading (the open choices of issue 11)."""


class IncompleteSweepError(RuntimeError):
    """A multirun folder with a job that did not finish."""


def collect(sweep_dir: Path) -> pd.DataFrame:
    """Every finished job's ``learned.csv`` of a multirun folder, concatenated.

    Raises :class:`IncompleteSweepError` naming the jobs without ``cell.json`` (a failed or
    interrupted job), FileNotFoundError for a folder without jobs.
    """
    sweep_dir = Path(sweep_dir)
    jobs = sorted(p for p in sweep_dir.iterdir() if p.is_dir()) if sweep_dir.is_dir() else []
    if not jobs:
        raise FileNotFoundError(f"{sweep_dir}: no job folders (run pushpath sweep first)")
    unfinished = [p.name for p in jobs if not (p / CELL_NAME).is_file()]
    if unfinished:
        raise IncompleteSweepError(
            f"{sweep_dir}: job(s) {', '.join(unfinished)} did not finish (no {CELL_NAME}); "
            "rerun the sweep"
        )
    frames = []
    for job in jobs:
        cell = json.loads((job / CELL_NAME).read_text())
        frames.append(pd.read_csv(job / LEARNED_NAME).assign(job=job.name, seconds=cell["seconds"]))
    return pd.concat(frames, ignore_index=True)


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
        folder = surrogate_folder(family.cfg)
        surrogate = surrogates.setdefault(folder, Surrogate.load(folder))
        frames.append(run_cell(family, surrogate).learned)
    return pd.concat(frames, ignore_index=True)


def readings(learned: pd.DataFrame) -> Iterator[tuple[dict, pd.DataFrame]]:
    """Each reading (:data:`READING_COLUMNS` -> value) and its learners' rows: the NAC
    arm's and the REINFORCE arm's cells of one unit and lobe, under one criterion."""
    nac = {arm: v for arm, (agent, _, v) in ARMS.items() if agent == "nac"}
    reinforce = {arm: v for arm, (agent, _, v) in ARMS.items() if agent == "reinforce"}
    by = ["visual_unit", "lobe", "criterion"]
    for key, part in learned.groupby(by, sort=True):
        for nac_arm, reinforce_arm in itertools.product(nac, reinforce):
            rows = part[part.arm.isin([nac_arm, reinforce_arm])]
            if set(rows.arm) != {nac_arm, reinforce_arm}:
                continue
            reading = dict(zip(by, key, strict=True))
            reading.update(nac_update=nac[nac_arm], reinforce_lr=reinforce[reinforce_arm])
            yield {c: reading[c] for c in READING_COLUMNS}, rows
