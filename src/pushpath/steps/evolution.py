"""Notebook 01: the study's model evolution, measured and read.

:func:`run` gives every support model of ``evolution.supports`` the same straight pushes
(each model a config variant of the family, ``family.variant(support=...)``), measures the
pusher fingertip's actual travel along each of them against the commanded ``P_l``
(:mod:`pushpath.scene.travel`), sweeps the push-and-roll model over alpha, sets the enhanced
hybrid model beside its reference (push by push and one push traced step by step), runs the
hybrid and its reference on every object, measures the AprilTag error, and reads the numbers
into a :class:`Conclusion`: which model the density push experiment should use. The pushes
themselves are :mod:`pushpath.scene.evolution`'s. :func:`figures` draws every figure from the
files ``run`` wrote (tables, data and the two scene images, stored losslessly as PNG under
``data/``).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns

from ..config import ConfigFamily
from ..files import write_bytes_atomic
from ..plotting import THEME
from ..results import Results
from ..scene import PushScene, check_push_input
from ..scene import evolution as measure
from ..scene.evolution import AXES, Push
from ..scene.travel import TRAVEL_COLUMNS, push_travel, travel_summary
from ..study import HAPTIC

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
def compare_supports(
    family: ConfigFamily, supports: Sequence[str], pushes: Sequence[Push]
) -> pd.DataFrame:
    """The same pushes for every support model (object and the rest from the family)."""
    tables = []
    for support in supports:
        cfg = family.variant(support=support)
        tables.append(measure.run_push_set(cfg.scene, cfg.sensors, pushes))
    return pd.concat(tables, ignore_index=True)


def compare_objects(
    family: ConfigFamily,
    objects: Sequence[str],
    supports: Sequence[str],
    pushes: Sequence[Push],
) -> pd.DataFrame:
    """The same pushes for every (object, support model) pair, objects slowest."""
    tables = []
    for obj in objects:
        for support in supports:
            cfg = family.variant(support=support, obj=obj)
            tables.append(measure.run_push_set(cfg.scene, cfg.sensors, pushes))
    return pd.concat(tables, ignore_index=True)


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


def difference_line(diff: pd.DataFrame, reference: str) -> str:
    """Means over the pushes valid in both: yaw difference, |yaw| change, slip difference."""
    both = diff[diff.both_valid]
    abs_change = both.yaw_deg_hybrid.abs() - both[f"yaw_deg_{reference}"].abs()
    return (
        f"hybrid minus {reference} over {len(both)} pushes valid in both: yaw difference mean "
        f"{both.yaw_deg_diff.mean():+.3f} deg, |yaw| change mean {abs_change.mean():+.3f} deg; "
        f"slip difference mean {both.slip_mm_diff.mean():+.3f} mm"
    )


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


# --------------------------------------------------------------------------- the conclusion
@dataclass(frozen=True)
class ModelReading:
    """The numbers of one support model (or object) a conclusion rests on (deg/mm, mm)."""

    name: str
    n_pushes: int
    grasp_losses: int
    mean_abs_yaw_per_mm: float
    max_abs_yaw_per_mm: float
    min_yaw_per_mm: float
    max_yaw_per_mm: float
    mean_slip_mm: float
    max_centre_shift_mm: float

    @classmethod
    def of(cls, name: str, row: pd.Series) -> ModelReading:
        return cls(
            name,
            int(row.n_pushes),
            int(row.grasp_losses),
            *(
                float(row[k])
                for k in (
                    "mean_abs_yaw_per_mm",
                    "max_abs_yaw_per_mm",
                    "min_yaw_per_mm",
                    "max_yaw_per_mm",
                    "mean_slip_mm",
                    "max_centre_shift_mm",
                )
            ),
        )

    @property
    def both_yaw_signs(self) -> bool:
        """Whether the push set turns the object both ways."""
        return self.max_yaw_per_mm > 0 > self.min_yaw_per_mm


@dataclass(frozen=True)
class Conclusion:
    """Which support model the density push experiment should use, and why in numbers.

    ``recommended``: the model with the largest mean |yaw per mm| among those with all three
    pressures and no grasp loss (None: none qualifies); ``largest_yaw_any``: the same without
    the pressure condition. ``hybrid``/``reference``: the hybrid model and its reference on
    the default object (None if either was not run). ``straight_yaw_deg``: (reference,
    hybrid) yaw of the straight push at the flattest alpha and longest length.
    ``hybrid_objects``: the hybrid model on every object; ``more_yaw_objects``,
    ``fewer_losses_objects``, ``more_losses_objects``: objects where the hybrid beats (or
    loses to) its reference (None: the reference was not run on the objects). ``tag_*``: the
    AprilTag error over every pose and object (deg).
    """

    reference_name: str
    flat_alpha_deg: float
    longest_mm: float
    recommended: ModelReading | None
    largest_yaw_any: ModelReading | None
    hybrid: ModelReading | None
    reference: ModelReading | None
    straight_yaw_deg: tuple[tuple[float, float], ...]
    hybrid_objects: tuple[ModelReading, ...]
    more_yaw_objects: tuple[str, ...] | None
    fewer_losses_objects: tuple[str, ...] | None
    more_losses_objects: tuple[str, ...] | None
    tag_mean_deg: float
    tag_max_deg: float
    tag_poses: int
    tag_objects: int
    tag_missed: int

    def lines(self) -> list[str]:
        """The conclusion as sentences, one per finding."""
        lines = []
        pick, ref = self.recommended, self.reference_name
        if pick is None:
            lines.append(
                "No support model with both supports kept the grasp on every push: widen the "
                "validity check or shrink the push set before the density experiment."
            )
        else:
            lines.append(
                f"Recommended for the density push experiment: {pick.name} -- the largest mean "
                f"|yaw per mm| ({pick.mean_abs_yaw_per_mm:.3f} deg/mm, max "
                f"{pick.max_abs_yaw_per_mm:.3f}) among the models with all three pressures and "
                f"no grasp loss in {pick.n_pushes} pushes; mean slip {pick.mean_slip_mm:.2f} mm."
            )
            signs = (
                "both signs of yaw, so the desired positive yaw is reachable"
                if pick.both_yaw_signs
                else "yaw of one sign only"
            )
            lines.append(
                f"With {pick.name}, yaw per mm spans {pick.min_yaw_per_mm:+.3f} .. "
                f"{pick.max_yaw_per_mm:+.3f} deg/mm over the push set: {signs}."
            )
        other = self.largest_yaw_any
        if other is not None and (pick is None or other.name != pick.name):
            how = (
                f"it turns the object about the single thumb contact (slip there "
                f"{other.mean_slip_mm:.2f} mm on average) while its centre moves up to "
                f"{other.max_centre_shift_mm:.2f} mm"
                if other.mean_slip_mm < 0.2
                else f"the object slides over the thumb ({other.mean_slip_mm:.2f} mm on average)"
            )
            lines.append(
                f"{other.name} turns the box more ({other.mean_abs_yaw_per_mm:.3f} deg/mm) but "
                f"has no second support, so pk4 stays at the baseline; {how}."
            )
        if self.hybrid is not None and self.reference is not None:
            h, f = self.hybrid, self.reference
            verb = "less" if h.mean_abs_yaw_per_mm < f.mean_abs_yaw_per_mm else "more"
            lines.append(
                f"The literal hybrid model (P2 = -S_O2) gives {verb} yaw than {ref} on the "
                f"box: mean |yaw per mm| {h.mean_abs_yaw_per_mm:.3f} vs "
                f"{f.mean_abs_yaw_per_mm:.3f} deg/mm."
            )
        for yaw_ref, yaw_hybrid in self.straight_yaw_deg:
            lines.append(
                f"Straight push (theta 0, alpha {self.flat_alpha_deg:g}, {self.longest_mm:g} mm): "
                f"yaw {yaw_ref:+.2f} deg with {ref}, {yaw_hybrid:+.2f} deg with hybrid."
            )
        lines.append(
            "Hybrid across objects: "
            + ", ".join(
                f"{o.name} {o.mean_abs_yaw_per_mm:.3f} deg/mm ({o.grasp_losses} losses)"
                for o in self.hybrid_objects
            )
            + "."
        )
        if self.more_yaw_objects is not None:
            lines.append(
                f"Compared with {ref}, the hybrid gives more mean |yaw per mm| on: "
                f"{', '.join(self.more_yaw_objects) or 'no object'}; fewer grasp losses on: "
                f"{', '.join(self.fewer_losses_objects) or 'no object'}; more grasp losses on: "
                f"{', '.join(self.more_losses_objects) or 'no object'}."
            )
        lines.append(
            f"AprilTag tracking error: mean {self.tag_mean_deg:.3f}, max {self.tag_max_deg:.3f} "
            f"deg over {self.tag_poses} poses on {self.tag_objects} objects, {self.tag_missed} "
            "missed"
            + (": the visual feature is good to under a degree." if self.tag_max_deg < 1.0 else ".")
        )
        return lines


def conclude(
    summary: pd.DataFrame,
    object_summary: pd.DataFrame,
    diff: pd.DataFrame,
    tags: pd.DataFrame,
    reference: str,
) -> Conclusion:
    """Read the step's tables into a :class:`Conclusion` (the rule of :func:`recommend`).

    ``summary``/``object_summary``: :func:`summarize` by support and by (object, support);
    ``diff``: :func:`paired_difference` of the hybrid and ``reference``; ``tags``: the tag
    error per pose (:func:`tag_errors`). The straight push is theta 0 at the alpha closest
    to 0 and the longest length of ``diff``.
    """
    by_support = summary.set_index("support")

    def reading(name: str | None) -> ModelReading | None:
        return None if name is None else ModelReading.of(name, by_support.loc[name])

    flat_alpha = float(min(diff.alpha_deg.unique(), key=abs))
    longest = float(diff.length_mm.max())
    straight = diff[
        (diff.theta_deg == 0) & (diff.alpha_deg == flat_alpha) & (diff.length_mm == longest)
    ]
    hybrid = object_summary[object_summary.support == "hybrid"].set_index("object")
    ref_objects = object_summary[object_summary.support == reference].set_index("object")
    compared = not ref_objects.empty

    def objects_where(better) -> tuple[str, ...] | None:
        return tuple(o for o in hybrid.index if better(o)) if compared else None

    tag_ok = tags.error_deg.dropna()
    both = {"hybrid", reference} <= set(by_support.index)
    return Conclusion(
        reference_name=reference,
        flat_alpha_deg=flat_alpha,
        longest_mm=longest,
        recommended=reading(recommend(summary)),
        largest_yaw_any=reading(recommend(summary, need_all_pressures=False)),
        hybrid=reading("hybrid") if both else None,
        reference=reading(reference) if both else None,
        straight_yaw_deg=tuple(
            (float(r[f"yaw_deg_{reference}"]), float(r.yaw_deg_hybrid))
            for _, r in straight.iterrows()
        ),
        hybrid_objects=tuple(ModelReading.of(o, row) for o, row in hybrid.iterrows()),
        more_yaw_objects=objects_where(
            lambda o: (
                hybrid.loc[o, "mean_abs_yaw_per_mm"] > ref_objects.loc[o, "mean_abs_yaw_per_mm"]
            )
        ),
        fewer_losses_objects=objects_where(
            lambda o: hybrid.loc[o, "grasp_losses"] < ref_objects.loc[o, "grasp_losses"]
        ),
        more_losses_objects=objects_where(
            lambda o: hybrid.loc[o, "grasp_losses"] > ref_objects.loc[o, "grasp_losses"]
        ),
        tag_mean_deg=float(tag_ok.mean()),
        tag_max_deg=float(tag_ok.max()),
        tag_poses=len(tags),
        tag_objects=int(tags.object.nunique()),
        tag_missed=int((~tags.detected).sum()),
    )


def evolution_metrics(summary: pd.DataFrame, conclusion: Conclusion, pushes_per_model: int) -> dict:
    """What ``metrics/evolution.json`` holds: the choice, the support models' numbers, the
    hybrid per object and the AprilTag error."""
    by_support = summary.set_index("support")
    pick, pick_any = conclusion.recommended, conclusion.largest_yaw_any
    return {
        "recommended_support": None if pick is None else pick.name,
        "largest_yaw_support_any": None if pick_any is None else pick_any.name,
        "pushes_per_model": pushes_per_model,
        "support": {
            m: {
                k: (None if pd.isna(v) else float(v))
                for k, v in by_support.loc[m, list(SUPPORT_METRICS)].items()
            }
            for m in by_support.index
        },
        "hybrid_objects": {
            o.name: {"grasp_losses": o.grasp_losses, "mean_abs_yaw_per_mm": o.mean_abs_yaw_per_mm}
            for o in conclusion.hybrid_objects
        },
        "apriltag_error_deg": {
            "mean": conclusion.tag_mean_deg,
            "max": conclusion.tag_max_deg,
            "poses": conclusion.tag_poses,
            "missed": conclusion.tag_missed,
        },
    }


# --------------------------------------------------------------------------- the step
@dataclass(frozen=True)
class EvolutionResult:
    """What notebook 01 shows (frames as written; see :func:`run`)."""

    pushes_per_model: int
    summary: pd.DataFrame
    roll: pd.DataFrame
    diff: pd.DataFrame
    object_summary: pd.DataFrame
    tag_summary: pd.DataFrame
    conclusion: Conclusion
    metrics: dict
    travel_summary: pd.DataFrame

    def travel_shown(self) -> pd.DataFrame:
        """The pusher tip's travel along the push against the commanded ``P_l``, by model."""
        return self.travel_summary.set_index("support")

    def summary_shown(self) -> pd.DataFrame:
        return self.summary[list(SUMMARY_SHOWN)]

    def choice_shown(self) -> pd.DataFrame:
        """The numbers the conclusion's choice rests on, by support model."""
        return self.summary.set_index("support")[list(CHOICE_SHOWN)]

    def roll_shown(self) -> pd.DataFrame:
        """The push-and-roll sweep at its longest length, by alpha."""
        longest = self.roll.length_mm.max()
        return self.roll[self.roll.length_mm == longest].set_index("alpha_deg")[list(ROLL_SHOWN)]

    def objects_shown(self) -> pd.DataFrame:
        return self.object_summary[list(OBJECTS_SHOWN)]

    def difference_line(self) -> str:
        return difference_line(self.diff, self.conclusion.reference_name)


def _write_png(out: Results, image: np.ndarray, name: str) -> None:
    ok, encoded = cv2.imencode(".png", cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
    if not ok:
        raise RuntimeError(f"could not encode the {name} image as PNG")
    write_bytes_atomic(out.root / "data" / f"{name}.png", encoded.tobytes())


def scene_setup(family: ConfigFamily) -> pd.DataFrame:
    """One row: the default scene and the evolution choices the figures' titles name."""
    cfg = family.cfg
    ev = cfg.evolution
    theta, alpha, length = ev.trace_push
    return pd.DataFrame(
        [
            {
                "support": cfg.scene.support.name,
                "object": cfg.scene.object.name,
                "pushes_per_model": len(measure.evolution_pushes(ev)),
                "roll_support": ev.roll_support,
                "roll_theta_deg": ev.roll_theta_deg,
                "hybrid_reference": ev.hybrid_reference,
                "trace_theta_deg": theta,
                "trace_alpha_deg": alpha,
                "trace_length_mm": length,
            }
        ]
    )


def run(family: ConfigFamily, out: Results) -> EvolutionResult:
    """Every push, trace and tag check of notebook 01; writes its tables, data and metrics."""
    cfg = family.cfg
    ev = cfg.evolution
    pushes = measure.evolution_pushes(ev)
    out.data(scene_setup(family), "evolution_setup")
    with PushScene(cfg.scene, cfg.sensors) as scene:
        images = measure.scene_images(scene)
    for name in SCENE_IMAGES:
        _write_png(out, images[name], f"evolution_scene_{name}")
    corners = images["tag_corners"]
    corner_table = pd.DataFrame(
        corners if corners is not None else np.full((4, 2), np.nan), columns=["u_px", "v_px"]
    ).assign(corner=["tl", "tr", "br", "bl"])
    out.data(corner_table, "evolution_scene_tag_corners")

    table = compare_supports(family, ev.supports, pushes)
    out.data(table, "evolution_support_pushes")
    summary = summarize(table)
    out.table(summary, "evolution_support_summary")
    at_length = table[table.length_mm == max(ev.lengths_mm)]
    rotation_columns = ["support", "theta_deg", "alpha_deg", "length_mm", "valid"]
    rotation_columns += [f"{c}_per_mm" for c in COMPONENTS]
    out.data(at_length[rotation_columns], "evolution_support_rotation_per_mm")
    rotation, peaks = summary_plot_data(summary)
    plot_data = pd.concat(
        [
            rotation.assign(metric="mean_abs_per_mm"),
            peaks[["support", "finger", "peak"]].assign(metric="peak_pdc"),
        ],
        ignore_index=True,
    )
    out.data(plot_data, "evolution_support_summary_plot")
    travel, travel_summary_ = travel_by_support(table)
    out.data(travel, "evolution_push_travel")
    out.table(travel_summary_, "evolution_push_travel_summary")

    roll = compare_supports(family, [ev.roll_support], measure.roll_pushes(ev))
    out.data(roll, "evolution_push_and_roll")

    ref = ev.hybrid_reference
    pair = (
        table
        if {"hybrid", ref} <= set(table.support)
        else compare_supports(family, [ref, "hybrid"], pushes)
    )
    diff = paired_difference(pair, "hybrid", ref)
    out.data(diff, "evolution_hybrid_difference")
    out.data(trace_models(family, [ref, "hybrid"], ev.trace_push), "evolution_hybrid_trace")

    objs = compare_objects(family, ev.objects, ev.object_supports, pushes)
    out.data(objs, "evolution_object_pushes")
    osum = summarize(objs, by=("object", "support"))
    out.table(osum, "evolution_object_summary")
    out.data(
        osum.assign(
            rise_pk1=osum.peak_pk1 - osum.pk1_initial, rise_pk2=osum.peak_pk2 - osum.pk2_initial
        ),
        "evolution_objects_plot",
    )

    tags = tag_errors(family, ev.objects, measure.tag_poses(ev))
    out.data(tags, "evolution_apriltag_errors")
    tags_summary = tag_summary(tags)
    out.table(tags_summary, "evolution_apriltag_summary")

    conclusion = conclude(summary, osum, diff, tags, ref)
    metrics = evolution_metrics(summary, conclusion, len(pushes))
    out.metrics(metrics, "evolution")
    return EvolutionResult(
        len(pushes), summary, roll, diff, osum, tags_summary, conclusion, metrics, travel_summary_
    )


# --------------------------------------------------------------------------- figures
def _read_png(path) -> np.ndarray:
    image = cv2.imdecode(np.fromfile(path, dtype=np.uint8), cv2.IMREAD_COLOR)
    return cv2.cvtColor(image, cv2.COLOR_BGR2RGB)


def scene_figure(
    overview: np.ndarray, tag_camera: np.ndarray, corners: pd.DataFrame, setup: pd.Series
) -> plt.Figure:
    """The grasp seen obliquely, and the tag camera's image with the detected corners."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    axes[0].imshow(overview)
    axes[0].set_title(
        f"{setup.support} grasp of the {setup.object} (pusher blue, s1 red, s2 green)"
    )
    axes[1].imshow(tag_camera)
    detected = bool(corners[["u_px", "v_px"]].notna().all().all())
    if detected:
        ring = corners[["u_px", "v_px"]].to_numpy()
        ring = np.vstack([ring, ring[:1]])
        axes[1].plot(ring[:, 0], ring[:, 1], "-o", color="gold", lw=1.5, ms=4)
    axes[1].set_title(
        "tag camera: detected AprilTag 36h11 corners"
        if detected
        else "tag camera: tag NOT detected"
    )
    for ax in axes:
        ax.set_axis_off()
    return fig


def _diverging_map(ax, grid: pd.DataFrame, limit: float, label: str, cbar: bool = True) -> None:
    """Heat map of ``grid`` (alpha rows, theta columns) on a colour scale symmetric about 0."""
    sns.heatmap(
        grid,
        ax=ax,
        cmap="RdBu_r",
        vmin=-limit,
        vmax=limit,
        center=0,
        cbar=cbar,
        xticklabels=[f"{v:g}" for v in grid.columns],
        yticklabels=[f"{v:g}" for v in grid.index],
        cbar_kws={"label": label},
    )


def _mark_lost(ax, grid: pd.DataFrame, lost: pd.DataFrame) -> None:
    cells = lost.pivot(index="alpha_deg", columns="theta_deg", values="valid").stack().index
    for alpha, theta in cells:  # by alpha, then theta
        ax.text(
            grid.columns.get_loc(theta) + 0.5,
            grid.index.get_loc(alpha) + 0.5,
            "x",
            ha="center",
            va="center",
            color="k",
            fontsize=12,
        )


def rotation_figure(at_length: pd.DataFrame) -> plt.Figure:
    """Rotation per mm over (theta, alpha) at one length: a row per axis, a column per model;
    crosses mark pushes that lost the grasp."""
    supports = list(at_length.support.unique())
    fig, axes = plt.subplots(
        3,
        len(supports),
        figsize=(3.4 * len(supports) + 1, 9.5),
        squeeze=False,
        sharex=True,
        sharey=True,
    )
    for i, name in enumerate(COMPONENTS):
        limit = max(at_length[f"{name}_per_mm"].abs().max(), 1e-6)
        for j, support in enumerate(supports):
            ax = axes[i, j]
            part = at_length[at_length.support == support]
            grid = part.pivot(index="alpha_deg", columns="theta_deg", values=f"{name}_per_mm")
            _diverging_map(ax, grid, limit, f"{name} per mm, deg/mm", j == len(supports) - 1)
            _mark_lost(ax, grid, part[~part.valid.astype(bool)])
            ax.invert_yaxis()
            ax.set_title(f"{support}: {name}" if i == 0 else name)
            ax.set_xlabel("theta, deg" if i == 2 else "")
            ax.set_ylabel("alpha, deg" if j == 0 else "")
    fig.suptitle(f"Rotation per mm pushed at P_l = {at_length.length_mm.max():g} mm", y=1.0)
    fig.tight_layout()
    return fig


def support_summary_figure(summary: pd.DataFrame) -> plt.Figure:
    """Rotation per mm, slip, grasp losses and peak pressure rise per support model."""
    supports = list(summary.support)
    rotation, peaks = summary_plot_data(summary)
    n_pushes = int(summary.n_pushes.iloc[0])
    x = np.arange(len(summary))
    fig, axes = plt.subplots(2, 2, figsize=(13, 8))
    ax = axes[0, 0]
    sns.barplot(rotation, x="support", y="deg_per_mm", hue="axis", ax=ax, order=supports)
    for k, c in enumerate(COMPONENTS):
        ax.plot(x + (k - 1) * 0.27, summary[f"max_abs_{c}_per_mm"], "o", color="k", ms=4)
    ax.set(
        ylabel="|rotation| per mm, deg/mm",
        xlabel="",
        title="rotation per mm pushed (bar: mean, dot: max)",
    )
    ax = axes[0, 1]
    sns.barplot(summary, x="support", y="mean_slip_mm", ax=ax, order=supports, color="tab:olive")
    ax.plot(x, summary.max_slip_mm, "o", color="k", ms=5)
    ax.set(
        ylabel="slip over the supports, mm", xlabel="", title="object slip (bar: mean, dot: max)"
    )
    ax = axes[1, 0]
    sns.barplot(summary, x="support", y="grasp_losses", ax=ax, order=supports, color="tab:red")
    ax.set(ylabel=f"grasp losses (of {n_pushes})", xlabel="", title="grasp losses")
    ax.set_ylim(0, max(1, summary.grasp_losses.max() * 1.2))
    for i, v in enumerate(summary.grasp_losses):
        ax.text(i, v, f"{v} of {n_pushes}", ha="center", va="bottom")
    ax = axes[1, 1]
    sns.barplot(peaks, x="support", y="rise", hue="finger", ax=ax, order=supports)
    ax.set(
        ylabel="peak pK - pK', PDC counts",
        xlabel="",
        title="peak pressure rise (pk1 pusher, pk2 s1, pk4 s2)",
    )
    for i, has_s2 in enumerate(summary.has_s2.astype(bool)):
        if not has_s2:
            ax.text(i + 0.27, 0, "no s2", ha="center", va="bottom", fontsize=8, rotation=90)
    fig.tight_layout()
    return fig


def travel_figure(travel: pd.DataFrame) -> plt.Figure:
    """Actual vs commanded travel along the push direction: the pusher fingertip's (left) and
    the object's (right) over ``P_l``, one colour per support model (points: pushes, line:
    mean), beside the identity line a rigid pusher would follow."""
    supports = list(travel.support.unique())
    longest = float(travel.length_mm.max())
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6), sharex=True, sharey=True)
    panels = (
        ("tip_travel_mm", "pusher fingertip travel along d, mm"),
        ("object_travel_mm", "object travel along d, mm"),
    )
    for ax, (col, label) in zip(axes, panels, strict=True):
        ax.plot([0, longest], [0, longest], "--", color="0.4", lw=1, label="commanded (rigid)")
        sns.scatterplot(
            travel, x="length_mm", y=col, hue="support", hue_order=supports, ax=ax, alpha=0.5
        )
        sns.lineplot(
            travel,
            x="length_mm",
            y=col,
            hue="support",
            hue_order=supports,
            errorbar=None,
            ax=ax,
            legend=False,
        )
        ax.set(xlabel="commanded set-point travel P_l, mm", ylabel=label)
        ax.legend(fontsize=8)
    lowest = min(0.0, float(travel[[c for c, _ in panels]].min().min()) * 1.1)
    axes[0].set(xlim=(0, longest * 1.05), ylim=(lowest, longest * 1.05))
    axes[0].set_title("pusher fingertip vs its set-point")
    axes[1].set_title("object centre vs the pusher's set-point")
    fig.tight_layout()
    return fig


def roll_figure(roll: pd.DataFrame) -> plt.Figure:
    """The push-and-roll sweep over alpha: pitch per mm, displacement, thumb pressure."""
    roll = roll.assign(length=roll.length_mm.map(lambda v: f"{v:g} mm"))
    fig, axes = plt.subplots(1, 4, figsize=(17, 3.8))
    panels = [
        ("pitch_per_mm", "pitch per mm, deg/mm"),
        ("displacement_x_mm", "object forward x, mm"),
        ("displacement_z_mm", "object up z, mm"),
        ("peak_pk2", "peak thumb pressure pk2, PDC"),
    ]
    lost = roll[~roll.valid.astype(bool)]
    for ax, (col, label) in zip(axes, panels, strict=True):
        sns.lineplot(roll, x="alpha_deg", y=col, hue="length", marker="o", ax=ax)
        ax.plot(lost.alpha_deg, lost[col], "kx", ms=9, label="grasp lost" if len(lost) else None)
        ax.set(xlabel="alpha, deg (+ down)", ylabel=label)
        ax.axvline(0, color="0.6", lw=0.8)
    fig.suptitle(
        f"push-and-roll ({roll.support.iloc[0]}), theta = {roll.theta_deg.iloc[0]:g} deg", y=1.02
    )
    fig.tight_layout()
    return fig


def hybrid_figure(diff: pd.DataFrame, traces: pd.DataFrame, setup: pd.Series) -> plt.Figure:
    """Yaw of the hybrid model beside its reference, their difference, and the traced push."""
    ref = setup.hybrid_reference
    flat_alpha = min(diff.alpha_deg.unique(), key=abs)
    longest = diff.length_mm.max()
    fig, axes = plt.subplots(2, 2, figsize=(14, 9.5))
    axes = axes.flat
    ax = axes[0]
    flat = diff[diff.alpha_deg == flat_alpha]
    lengths = sorted(diff.length_mm.unique())
    colours = dict(zip(lengths, sns.color_palette("viridis", len(lengths)), strict=True))
    for length, colour in colours.items():
        part = flat[flat.length_mm == length]
        for support, style in ((ref, "--"), ("hybrid", "-")):
            ax.plot(
                part.theta_deg,
                part[f"yaw_deg_{support}"],
                style,
                marker="o",
                ms=3,
                color=colour,
                label=f"{support}, {length:g} mm",
            )
    ax.axhline(0, color="0.6", lw=0.8)
    ax.set(xlabel="theta, deg", ylabel="yaw, deg", title=f"yaw at alpha = {flat_alpha:g} deg")
    ax.legend(fontsize=7, ncol=2)
    ax = axes[1]
    grid = diff[diff.length_mm == longest].pivot(
        index="alpha_deg", columns="theta_deg", values="yaw_deg_diff"
    )
    limit = max(grid.abs().max().max(), 1e-6)
    _diverging_map(ax, grid, limit, "yaw hybrid - reference, deg")
    ax.invert_yaxis()
    ax.set(
        title=f"yaw difference at P_l = {longest:g} mm", xlabel="theta, deg", ylabel="alpha, deg"
    )
    for support, style in ((ref, "--"), ("hybrid", "-")):
        part = traces[traces.support == support]
        axes[2].plot(
            part.t_s,
            part.s2_setpoint_x_mm,
            style,
            color="tab:green",
            label=f"{support}: s2 set-point",
        )
        axes[2].plot(
            part.t_s, part.s2_tip_x_mm, style, color="tab:purple", label=f"{support}: s2 fingertip"
        )
        axes[3].plot(part.t_s, part.yaw_deg, style, color="k", label=support)
    end_push = traces[traces.phase == "push"].t_s.max()
    for ax in axes[2:]:
        ax.axvspan(end_push, traces.t_s.max(), color="0.92", zorder=0)
        ax.set_xlabel("time, s (grey: settle)")
        ax.legend(fontsize=8)
    axes[2].set(
        ylabel="x displacement, mm",
        title=(
            f"ring finger s2 during the push ({setup.trace_theta_deg:g}, "
            f"{setup.trace_alpha_deg:g}, {setup.trace_length_mm:g} mm)"
        ),
    )
    axes[3].set(ylabel="object yaw, deg", title="object yaw during that push")
    fig.tight_layout()
    return fig


def objects_figure(osum_plot: pd.DataFrame, objs: pd.DataFrame) -> plt.Figure:
    """Per object and model: yaw per mm, grasp losses, slip, pressure rises; and yaw over
    theta at the flattest alpha and longest length."""
    objects = list(osum_plot.object.unique())
    supports = list(osum_plot.support.unique())
    n_pushes = int(osum_plot.n_pushes.iloc[0])
    fig, axes = plt.subplots(2, 3, figsize=(17, 8))
    bars = [
        ("mean_abs_yaw_per_mm", "mean |yaw| per mm, deg/mm"),
        ("grasp_losses", f"grasp losses (of {n_pushes})"),
        ("mean_slip_mm", "mean slip over the supports, mm"),
        ("rise_pk1", "peak pusher pressure pk1 - pk1', PDC"),
        ("rise_pk2", "peak thumb pressure pk2 - pk2', PDC"),
    ]
    for ax, (col, label) in zip(axes.flat, bars, strict=False):
        sns.barplot(
            osum_plot, x="object", y=col, hue="support", hue_order=supports, ax=ax, order=objects
        )
        ax.set(ylabel=label, xlabel="")
        ax.tick_params(axis="x", labelrotation=20)
        ax.legend(fontsize=8, title=None)
    for container in axes.flat[1].containers:
        axes.flat[1].bar_label(container, fmt="%d", fontsize=8)
    ax = axes.flat[-1]
    flat_alpha = min(objs.alpha_deg.unique(), key=abs)
    longest = objs.length_mm.max()
    part = objs[(objs.alpha_deg == flat_alpha) & (objs.length_mm == longest)]
    sns.lineplot(
        part,
        x="theta_deg",
        y="yaw_deg",
        hue="object",
        style="support",
        style_order=supports,
        hue_order=objects,
        marker="o",
        ax=ax,
    )
    ax.set(
        xlabel="theta, deg",
        ylabel="yaw, deg",
        title=f"yaw at alpha = {flat_alpha:g} deg, P_l = {longest:g} mm",
    )
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    return fig


def tag_figure(tags: pd.DataFrame, jitter: float = 0.2, seed: int = 0) -> plt.Figure:
    """Tag error per object and pose, as points jittered along x by a seeded generator."""
    objects = list(tags.object.unique())
    rng = np.random.default_rng(seed)
    x = tags.object.map({o: i for i, o in enumerate(objects)}).to_numpy(float)
    x = x + rng.uniform(-jitter, jitter, size=len(x))
    fig, ax = plt.subplots(figsize=(8, 3.6))
    ax.scatter(x, tags.error_deg, s=25, color="C0", linewidths=0)
    ax.set_xticks(range(len(objects)), objects)
    ax.set_xlim(-0.5, len(objects) - 0.5)
    ax.grid(False, axis="x")
    ax.set(
        ylabel="tag rotation error, deg",
        xlabel="",
        title=f"AprilTag vs ground truth over {tags.pose.nunique()} known poses per object",
    )
    ax.set_ylim(0, max(1.0, tags.error_deg.max() * 1.15))
    return fig


def figures(out: Results) -> dict[str, plt.Figure]:
    """Every figure of notebook 01, from the files :func:`run` wrote under ``out.root``."""
    data, tables = out.root / "data", out.root / "tables"

    def read(name: str) -> pd.DataFrame:
        return pd.read_csv(data / f"{name}.csv")

    setup = read("evolution_setup").iloc[0]
    # tick labels are laid out when a figure is saved, so the theme must still hold then: it
    # is set for the process (as notebook 01 always did), not within a context
    sns.set_theme(**THEME)
    return {
        "evolution_scene": scene_figure(
            *(_read_png(data / f"evolution_scene_{n}.png") for n in SCENE_IMAGES),
            read("evolution_scene_tag_corners"),
            setup,
        ),
        "evolution_support_rotation_per_mm": rotation_figure(
            read("evolution_support_rotation_per_mm")
        ),
        "evolution_support_summary": support_summary_figure(
            pd.read_csv(tables / "evolution_support_summary.csv")
        ),
        "evolution_push_travel": travel_figure(read("evolution_push_travel")),
        "evolution_push_and_roll": roll_figure(read("evolution_push_and_roll")),
        "evolution_hybrid": hybrid_figure(
            read("evolution_hybrid_difference"), read("evolution_hybrid_trace"), setup
        ),
        "evolution_objects": objects_figure(
            read("evolution_objects_plot"), read("evolution_object_pushes")
        ),
        "evolution_apriltag_errors": tag_figure(read("evolution_apriltag_errors")),
    }
