"""The blind comparison: the loop's physics pushes spent without looking where learners go.

At each loop round's cumulative count ``N_k`` (pushes its simulator was fitted on), the blind
design fits on the grid plus the first ``N_k`` of one seeded uniform sequence of pushes over
the grid's box (:func:`blind_pushes`: nested, so a larger count only adds pushes), then learns
with the same arms and seeds and is measured the same way (:func:`~.loop.round_job`).

P_l (``settings.blind_lengths``): ``p_max`` (default) puts every blind push at the grid's
longest length, where the loop's neighbourhood and every learner's end point lie: the
comparison then isolates *where in (theta, alpha)* the loop spends its pushes, and gives
the blind design the one piece of knowledge (the outcome lives at P_max) the grid already
shows. ``uniform`` spreads them over the grid's lengths as step 07's off-grid pushes do.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from ..cache import cached
from ..config import ConfigFamily
from ..config.paths import cache_dir
from ..density import load_dataset
from ..scene import PushScene
from ..surrogate import data_folder
from . import dataset
from .dataset import BLIND
from .loop import round_inputs
from .settings import Settings


def blind_pushes(grid, n: int, seed: int, lengths: str) -> list[tuple[float, float, float]]:
    """``n`` seeded pushes ``(theta deg, alpha deg, P_l mm)``, theta and alpha uniform in the
    grid's bounds, P_l at the longest length (``lengths='p_max'``) or uniform between the
    shortest and longest (``'uniform'``). Row by row from one stream: the first ``m`` of
    ``n`` pushes are the ``m`` pushes."""
    unit = np.random.default_rng(seed).uniform(size=(n, 3))
    low = np.array([grid.theta_min_deg, grid.alpha_min_deg, min(grid.lengths_mm)], float)
    high = np.array([grid.theta_max_deg, grid.alpha_max_deg, max(grid.lengths_mm)], float)
    pushes = low + unit * (high - low)
    if lengths == "p_max":
        pushes[:, 2] = high[2]
    return [tuple(float(v) for v in p) for p in pushes]


def blind_rows(config_overrides: Sequence[str], settings: Settings, n: int) -> pd.DataFrame:
    """The ``n`` blind pushes executed in physics: data-set rows with ``source='blind'``,
    ``push_index`` after the grid's (kept in ``.cache/refinement``)."""

    def compute() -> pd.DataFrame:
        cfg = ConfigFamily(list(config_overrides)).cfg
        grid_frame, _ = load_dataset(data_folder(cfg), cfg)
        pushes = blind_pushes(cfg.grid, n, settings.blind_seed, settings.blind_lengths)
        with PushScene(cfg.scene, cfg.sensors) as scene:
            rows = dataset.physics_rows(scene, pushes, dataset.next_push_index(grid_frame))
        return rows.assign(**{dataset.SOURCE: "blind"})

    inputs = round_inputs(
        config_overrides,
        settings,
        n=n,
        seed=settings.blind_seed,
        lengths=settings.blind_lengths,
    )
    return cached(cache_dir() / "refinement", f"{BLIND}-pushes-{n}", inputs, compute)


def blind_added(rows: pd.DataFrame, counts: Sequence[int], count: int) -> pd.DataFrame:
    """The first ``count`` blind ``rows`` as refinement data-set rows: each labelled with the
    first round ``k`` whose count ``counts[k]`` includes it (``counts`` rising, round 0's 0)."""
    first = rows.iloc[:count].reset_index(drop=True)
    position = np.arange(len(first))
    rounds = np.searchsorted(np.asarray(counts), position, side="right")
    return first.assign(**{dataset.ROUND: rounds})
