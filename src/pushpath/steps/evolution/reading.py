"""Notebook 01's reading of its tables: the numbers a :class:`Conclusion` rests on, and
``metrics/evolution.json``."""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from .tables import SUPPORT_METRICS, recommend
from .text import conclusion_lines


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
        """The conclusion as sentences, one per finding (:func:`.text.conclusion_lines`)."""
        return conclusion_lines(self)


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
