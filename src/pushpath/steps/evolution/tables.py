"""Notebook 01's measurements in the scene and their summaries (tables in, tables out)."""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np
import pandas as pd
from joblib import delayed

from ...config import ConfigFamily
from ...jobs import run_jobs
from ...progress import track
from ...scene import PushScene, check_push_input
from ...scene import evolution as measure
from ...scene.evolution import AXES, Push
from ...scene.travel import TRAVEL_COLUMNS, push_travel, travel_summary
from ...study import HAPTIC

COMPONENTS = ("yaw", "pitch", "roll")
"""The rotation components, in the order the figures show them."""
SUMMARY_SHOWN = (
    "support",
    "n_pushes",
    "grasp_losses",
    "loss_reasons",
    "mean_abs_yaw_per_mm",
    "max_abs_yaw_per_mm",
    "mean_abs_pitch_per_mm",
    "mean_abs_roll_per_mm",
    "mean_slip_mm",
    "max_slip_mm",
    *(f"peak_{pk}" for pk in HAPTIC),
)
ROLL_SHOWN = (
    "valid",
    "pitch_per_mm",
    "yaw_per_mm",
    "displacement_x_mm",
    "displacement_z_mm",
    "palm_sink_mm",
    "peak_pk2",
)
OBJECTS_SHOWN = (
    "object",
    "support",
    "grasp_losses",
    "loss_reasons",
    "mean_abs_yaw_per_mm",
    "max_abs_yaw_per_mm",
    "mean_slip_mm",
    *(f"peak_{pk}" for pk in HAPTIC),
)
CHOICE_SHOWN = (
    "grasp_losses",
    "has_s2",
    "mean_abs_yaw_per_mm",
    "max_yaw_per_mm",
    "min_yaw_per_mm",
    "mean_abs_pitch_per_mm",
    "mean_slip_mm",
    "max_slip_mm",
    *(f"peak_{pk}" for pk in HAPTIC),
)
"""Columns of the support summary the conclusion's choice rests on."""
SUPPORT_METRICS = (
    "grasp_losses",
    "mean_abs_yaw_per_mm",
    "max_abs_yaw_per_mm",
    "max_yaw_per_mm",
    "min_yaw_per_mm",
    "mean_abs_pitch_per_mm",
    "mean_abs_roll_per_mm",
    "mean_slip_mm",
    "max_slip_mm",
    *(f"peak_{pk}" for pk in HAPTIC),
)
"""Columns of the support summary that ``metrics/evolution.json`` holds per model."""
PAIRED_COLUMNS = ("yaw_deg", "pitch_deg", "roll_deg", "slip_mm", *(f"peak_{pk}" for pk in HAPTIC))
TRAVEL_KEYS = ("support", "object", "theta_deg", "alpha_deg", "length_mm", "valid")
"""Columns of the support push table kept beside the travel in ``data/evolution_push_travel``."""
SCENE_IMAGES = ("overview", "tag_camera")
"""The seaborn theme of notebook 01's figures."""


# --------------------------------------------------------------------------- config variants
def push_sets(
    family: ConfigFamily, variants: Sequence[dict], pushes: Sequence[Push], desc: str
) -> pd.DataFrame:
    """The same pushes on every variant (``family.variant(**v)``), stacked in their order.

    Each variant's push set is a job in ``evolution.n_workers`` worker processes (0: one
    per core); a scene is deterministic, so the table is the same for any number of them.
    """
    cfgs = [family.variant(**variant) for variant in variants]
    calls = [delayed(measure.run_push_set)(cfg.scene, cfg.sensors, pushes) for cfg in cfgs]
    tables = run_jobs(calls, family.cfg.evolution.n_workers)
    return pd.concat(
        list(track(tables, len(cfgs), desc, "push sets", show=False)), ignore_index=True
    )


def compare_supports(
    family: ConfigFamily, supports: Sequence[str], pushes: Sequence[Push]
) -> pd.DataFrame:
    """The same pushes for every support model (object and the rest from the family)."""
    return push_sets(family, [{"support": s} for s in supports], pushes, "support models")


def compare_objects(
    family: ConfigFamily,
    objects: Sequence[str],
    supports: Sequence[str],
    pushes: Sequence[Push],
) -> pd.DataFrame:
    """The same pushes for every (object, support model) pair, objects slowest."""
    variants = [{"support": s, "obj": o} for o in objects for s in supports]
    return push_sets(family, variants, pushes, "objects")


def trace_models(
    family: ConfigFamily, supports: Sequence[str], push: Sequence[float]
) -> pd.DataFrame:
    """:func:`~pushpath.scene.evolution.trace_push` of one push for each support model,
    stacked with a ``support`` column."""
    theta, alpha, length = (float(v) for v in push)
    tables = []
    for support in supports:
        cfg = family.variant(support=support)
        check_push_input(cfg.scene, theta, alpha, length)
        with PushScene(cfg.scene, cfg.sensors) as scene:
            trace, _ = measure.trace_push(scene, theta, alpha, length)
        trace.insert(0, "support", support)
        tables.append(trace)
    return pd.concat(tables, ignore_index=True)


def tag_errors(family: ConfigFamily, objects: Sequence[str], poses_deg: np.ndarray) -> pd.DataFrame:
    """:func:`~pushpath.scene.evolution.tag_error_table` per object, with an ``object``
    column first."""
    tables = []
    for obj in objects:
        cfg = family.variant(obj=obj)
        with PushScene(cfg.scene, cfg.sensors) as scene:
            table = measure.tag_error_table(scene, poses_deg)
        table.insert(0, "object", obj)
        tables.append(table)
    return pd.concat(tables, ignore_index=True)


# --------------------------------------------------------------------------- summaries
def summarize(table: pd.DataFrame, by: Sequence[str] = ("support",)) -> pd.DataFrame:
    """Per group: pushes, grasp losses, rotation per mm, slip and peak pressures.

    Grasp losses count the invalid pushes (``valid`` False) with their reason
    codes; rotation, slip and pressures are over the valid pushes only
    (``mean_abs_yaw_per_mm`` = mean of |yaw / P_l| in deg/mm, ``max_yaw_per_mm``
    the most positive, ``min_yaw_per_mm`` the most negative). ``peak_pkN`` is
    the highest per-step PDC of any valid push; ``pkN_initial`` is ``pK'``.
    """
    rows = []
    for key, group in table.groupby(list(by), sort=False):
        key = key if isinstance(key, tuple) else (key,)
        ok = group[group.valid]
        reasons = sorted(
            itertools.chain.from_iterable(
                r.split(";") for r in group.loc[~group.valid, "reason"] if r
            )
        )
        row = dict(zip(by, key, strict=True))
        row.update(
            n_pushes=len(group),
            n_valid=len(ok),
            grasp_losses=int((~group.valid).sum()),
            loss_reasons=" ".join(f"{r}:{reasons.count(r)}" for r in sorted(set(reasons))),
            has_s2=bool(group.has_s2.iloc[0]),
        )
        for name in AXES:
            col = ok[f"{name}_per_mm"]
            row[f"mean_abs_{name}_per_mm"] = float(col.abs().mean())
            row[f"max_abs_{name}_per_mm"] = float(col.abs().max())
        row["max_yaw_per_mm"] = float(ok.yaw_per_mm.max())
        row["min_yaw_per_mm"] = float(ok.yaw_per_mm.min())
        row["mean_slip_mm"] = float(ok.slip_mm.mean())
        row["max_slip_mm"] = float(ok.slip_mm.max())
        row["mean_slip_per_mm"] = float((ok.slip_mm / ok.length_mm).mean())
        row["max_centre_shift_mm"] = float(ok.centre_shift_mm.max())
        for pk in HAPTIC:
            row[f"peak_{pk}"] = float(ok[f"peak_{pk}"].max())
            row[f"{pk}_initial"] = float(group[f"{pk}_initial"].iloc[0])
        rows.append(row)
    return pd.DataFrame(rows)


def recommend(
    summary: pd.DataFrame, need_all_pressures: bool = True, by: str = "support"
) -> str | None:
    """The group with the largest ``mean_abs_yaw_per_mm`` among those without grasp losses.

    With ``need_all_pressures`` only models with the second support count
    (the density push experiment records ``pK = [pk1, pk2, pk4]``; without s2,
    ``pk4`` is a constant baseline). None when no group qualifies.
    """
    ok = summary[summary.grasp_losses == 0]
    if need_all_pressures:
        ok = ok[ok.has_s2]
    if ok.empty:
        return None
    return str(ok.loc[ok.mean_abs_yaw_per_mm.idxmax(), by])


def paired_difference(
    table: pd.DataFrame,
    model: str,
    reference: str,
    columns: Sequence[str] = PAIRED_COLUMNS,
    keys: Sequence[str] = ("object", "theta_deg", "alpha_deg", "length_mm"),
) -> pd.DataFrame:
    """Push by push, ``model`` beside ``reference``: ``<col>_<model>``, ``<col>_<reference>``,
    ``<col>_diff`` (model minus reference) and ``both_valid``."""
    keys = [k for k in keys if k in table]
    a = table[table.support == model].set_index(keys)
    b = table[table.support == reference].set_index(keys)
    if len(a) != len(b) or not a.index.equals(b.index):
        raise ValueError(f"{model!r} and {reference!r} were not given the same pushes")
    out = pd.DataFrame(index=a.index)
    for col in columns:
        out[f"{col}_{model}"] = a[col]
        out[f"{col}_{reference}"] = b[col]
        out[f"{col}_diff"] = a[col] - b[col]
    out["both_valid"] = a.valid & b.valid
    return out.reset_index()


def summary_plot_data(summary: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Long forms of the support summary for its figure.

    ``rotation``: ``support, axis, deg_per_mm`` (mean |rotation| per mm per axis);
    ``peaks``: ``support, finger, peak, rise`` (peak PDC and its rise above ``pK'``).
    """
    rotation = summary.melt(
        id_vars="support",
        value_vars=[f"mean_abs_{c}_per_mm" for c in COMPONENTS],
        var_name="axis",
        value_name="deg_per_mm",
    )
    rotation["axis"] = rotation.axis.str.extract(r"mean_abs_(\w+)_per_mm", expand=False)
    peaks = summary.melt(
        id_vars="support",
        value_vars=[f"peak_{pk}" for pk in HAPTIC],
        var_name="finger",
        value_name="peak",
    )
    initial = summary.melt(
        id_vars="support", value_vars=[f"{pk}_initial" for pk in HAPTIC], value_name="initial"
    )
    peaks["rise"] = peaks.peak - initial.initial.to_numpy()
    peaks["finger"] = peaks.finger.str.removeprefix("peak_")
    return rotation, peaks


def travel_by_support(table: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Actual vs commanded travel of the support models' pushes.

    ``table``: push rows with a ``support`` column (:func:`compare_supports`). Returns the
    travel push by push (:data:`TRAVEL_KEYS` and :data:`~pushpath.scene.travel.TRAVEL_COLUMNS`,
    mm) and one :func:`~pushpath.scene.travel.travel_summary` row per support model.
    """
    travel = push_travel(table)[[*TRAVEL_KEYS, *TRAVEL_COLUMNS]]
    summary = pd.DataFrame(
        [
            {"support": support, **travel_summary(group)}
            for support, group in travel.groupby("support", sort=False)
        ]
    )
    return travel, summary


def tag_summary(tags: pd.DataFrame) -> pd.DataFrame:
    """Per object: count, mean, median and max of the tag error (deg) and missed detections."""
    by_object = tags.groupby("object", sort=False)
    return (
        by_object.error_deg.agg(["count", "mean", "median", "max"])
        .assign(missed=by_object.detected.apply(lambda d: int((~d).sum())))
        .reset_index()
    )
