"""The refinement's versioned data set: the density grid's rows, then physics pushes appended
round by round, in the grid's schema plus ``round`` and ``source``.

``round`` is the first round whose simulator is fitted on the row: the grid's rows are round
0, the pushes chosen by round ``k``'s learners and simulator are round ``k + 1`` (the last
round's pushes carry a round no simulator was fitted on: measured, kept, labelled).
``source`` says why the push was made (:data:`SOURCES`). Invalid pushes are kept with
``valid=False`` and their reason, never dropped (the fit uses only valid rows).
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence

import numpy as np
import pandas as pd

from ..density.dataset import result_row, to_csv_text
from ..density.grid import GridPush

LOOP, BLIND = "loop", "blind"
"""The two designs: the refinement loop and the same pushes spent blindly."""

ROUND = "round"
SOURCE = "source"
SOURCES = ("grid", "learned_end", "optimum", "neighbourhood", "blind")
"""Why a push is in the data set: the density grid, a learned path's end point, the
simulator's predicted optimum, the 3 x 3 pushes around it at P_max, a blind push."""
PUSH_COLUMNS = ("theta_deg", "alpha_deg", "length_mm")
KEY_DECIMALS = 6
"""Pushes equal to 1e-6 deg/mm are the same push (the scene is deterministic)."""


def grid_rounds(grid: pd.DataFrame) -> pd.DataFrame:
    """The density grid's rows as round 0 of the refinement data set."""
    return grid.assign(**{ROUND: 0, SOURCE: "grid"})


def append_rows(
    frame: pd.DataFrame, rows: pd.DataFrame, round_index: int, source: str | Sequence[str]
) -> pd.DataFrame:
    """``frame`` with ``rows`` (data-set rows of new pushes) appended as round
    ``round_index``: the same columns in the same order, every row kept (invalid ones too)."""
    if rows.empty:
        return frame.copy()
    missing = [c for c in frame.columns if c not in (ROUND, SOURCE) and c not in rows]
    if missing:
        raise ValueError(f"new rows lack the data set's columns {missing}")
    labelled = rows.assign(**{ROUND: round_index, SOURCE: source})
    return pd.concat([frame, labelled[list(frame.columns)]], ignore_index=True)


def push_key(theta_deg: float, alpha_deg: float, length_mm: float) -> tuple[float, float, float]:
    """A push's parameters rounded to :data:`KEY_DECIMALS`: equal keys, equal pushes."""
    return tuple(round(float(v), KEY_DECIMALS) for v in (theta_deg, alpha_deg, length_mm))


def new_pushes(frame: pd.DataFrame, candidates: Sequence[tuple[float, float, float]]) -> list[int]:
    """Indices of ``candidates`` ``(theta deg, alpha deg, P_l mm)`` not yet in ``frame`` nor
    earlier in ``candidates``: a repeated push of the deterministic scene adds nothing (and
    would make an interpolating simulator singular)."""
    seen = {push_key(*p) for p in frame[list(PUSH_COLUMNS)].to_numpy(float)}
    kept = []
    for i, push in enumerate(candidates):
        key = push_key(*push)
        if key not in seen:
            seen.add(key)
            kept.append(i)
    return kept


def physics_rows(scene, pushes: Sequence[tuple[float, float, float]], first_index: int):
    """Straight pushes ``(theta deg, alpha deg, P_l mm)`` in ``scene`` from the saved grasp:
    one data-set row each, ``push_index`` from ``first_index``."""
    rows = [
        result_row(GridPush(first_index + i, *push, 0), scene.push(*push))
        for i, push in enumerate(pushes)
    ]
    return pd.DataFrame(rows)


def next_push_index(frame: pd.DataFrame) -> int:
    """The first unused ``push_index`` of ``frame``."""
    return int(frame["push_index"].max()) + 1 if len(frame) else 0


def content_sha256(frame: pd.DataFrame) -> str:
    """sha256 of the frame's canonical CSV text: what a cached round depends on."""
    return hashlib.sha256(to_csv_text(frame).encode()).hexdigest()


def clip_push(push: Sequence[float], grid) -> tuple[float, float, float]:
    """``(theta deg, alpha deg, P_l mm)`` clipped to the grid's box (angles) and to
    ``(0, P_max]`` (length), as the simulator clips its state."""
    theta = float(np.clip(push[0], grid.theta_min_deg, grid.theta_max_deg))
    alpha = float(np.clip(push[1], grid.alpha_min_deg, grid.alpha_max_deg))
    length = float(np.clip(push[2], 1e-6, max(grid.lengths_mm)))
    return theta, alpha, length
