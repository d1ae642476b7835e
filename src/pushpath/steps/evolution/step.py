"""Notebook 01's compute-and-write: :func:`run` measures every push, trace and tag check and
writes the tables, data, scene images and metrics."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
import pandas as pd

from ...config import ConfigFamily
from ...files import write_bytes_atomic
from ...results import Results
from ...scene import PushScene
from ...scene import evolution as measure
from .reading import Conclusion, conclude, evolution_metrics
from .tables import (
    CHOICE_SHOWN,
    COMPONENTS,
    OBJECTS_SHOWN,
    ROLL_SHOWN,
    SCENE_IMAGES,
    SUMMARY_SHOWN,
    compare_objects,
    compare_supports,
    paired_difference,
    summarize,
    summary_plot_data,
    tag_errors,
    tag_summary,
    trace_models,
    travel_by_support,
)
from .text import difference_line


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
