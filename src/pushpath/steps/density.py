"""Notebook 02: the density push experiment, run on the scene and summarised.

:func:`run` pushes the grid of ``cfg.grid`` on the scene of ``cfg.scene`` and writes
``data/density_push.csv`` (+ its ``.meta.json``; the data set notebook 03 fits), the validity
and invalid-reason tables, the yaw-versus-theta check, the AprilTag error per push (with
``sensors.visual_source=apriltag``) and ``metrics/density_push.json``. :func:`figures` draws
the heat maps over (theta, alpha) per push length and the tracking-error histogram from them.
"""

from __future__ import annotations

from dataclasses import dataclass

import matplotlib.pyplot as plt
import pandas as pd
import seaborn as sns

from ..config.schema import PushPathConfig
from ..density import load_dataset, run_grid, save_dataset
from ..density.summary import reason_counts, sign_check, tracking_errors, validity_table
from ..plotting import direction_maps
from ..results import Results
from ..study import GRID, HAPTIC

VISUAL_FEATURES = ("yaw_deg", "pitch_deg", "roll_deg")
"""The visual result's components, as the heat maps show them (deg)."""
TRACKING_ERROR = "density_push_tracking_error"


@dataclass(frozen=True)
class DensityResult:
    """What notebook 02 shows.

    ``frame``: the data set (one row per push); ``meta``: its metadata sidecar;
    ``validity``/``reasons``: the validity table and the invalid pushes per reason;
    ``signs``: mean yaw per theta at the longest push and alpha = 0; ``tracking``: the
    AprilTag-minus-truth error per detected push (deg; None with ground truth);
    ``metrics``: what ``metrics/density_push.json`` holds.
    """

    frame: pd.DataFrame
    meta: dict
    validity: pd.DataFrame
    reasons: pd.DataFrame
    signs: pd.DataFrame
    tracking: pd.DataFrame | None
    metrics: dict

    @property
    def missed_detections(self) -> int:
        """Pushes where the tag pipeline did not see the tag."""
        return int((~self.frame.visual_detected.astype(bool)).sum())


def density_metrics(frame: pd.DataFrame, meta: dict) -> dict:
    """Pushes, valid pushes, the yaw range over the valid ones (deg) and the data's sha256."""
    yaw = frame.yaw_deg[frame.valid.astype(bool)]
    return {
        "pushes": int(len(frame)),
        "valid": int(frame.valid.sum()),
        "yaw_min_deg": float(yaw.min()),
        "yaw_max_deg": float(yaw.max()),
        "content_sha256": meta["content_sha256"],
    }


def run(cfg: PushPathConfig, out: Results, progress: bool = True) -> DensityResult:
    """Push the grid (worker processes; resumable) and write every table of notebook 02."""
    frame = run_grid(cfg, progress=progress)
    meta = save_dataset(frame, out.root / "data", cfg)
    validity = validity_table(frame, GRID["valid_pushes"])
    reasons = reason_counts(frame)
    out.table(validity, "density_push_validity")
    out.table(reasons, "density_push_invalid_reasons")
    signs = sign_check(frame)
    out.data(signs, "density_push_yaw_vs_theta")
    tracking = None
    if cfg.sensors.visual_source == "apriltag":
        tracking = tracking_errors(frame)
        out.data(tracking, TRACKING_ERROR)
    metrics = density_metrics(frame, meta)
    out.metrics(metrics, "density_push")
    return DensityResult(frame, meta, validity, reasons, signs, tracking, metrics)


def feature_maps(frame: pd.DataFrame, columns, label: str, cmap: str) -> dict[str, plt.Figure]:
    """One :func:`~pushpath.plotting.direction_maps` figure per column (invalid pushes blank),
    keyed ``density_push_<column>``."""
    shown = frame.assign(**{c: frame[c].where(frame.valid.astype(bool)) for c in columns})
    long = shown.melt(
        id_vars=["theta_deg", "alpha_deg", "length_mm"],
        value_vars=list(columns),
        var_name="feature",
    )
    return {
        f"density_push_{f}": direction_maps(part, "value", "length_mm", f"{f} ({label})", cmap)
        for f, part in long.groupby("feature", sort=False)
    }


def figures(out: Results) -> dict[str, plt.Figure]:
    """The visual and haptic heat maps, and the tracking-error histogram if it was measured."""
    frame, _ = load_dataset(out.root / "data")
    figs = feature_maps(frame, VISUAL_FEATURES, "deg", "vlag")
    figs.update(feature_maps(frame, HAPTIC, "PDC", "rocket"))
    errors_path = out.root / "data" / f"{TRACKING_ERROR}.csv"
    if errors_path.is_file():
        errors = pd.read_csv(errors_path)
        fig, ax = plt.subplots(figsize=(5, 3))
        sns.histplot(errors.angle_error_deg, ax=ax)
        ax.set_xlabel("|V_r(tag) - V_r(true)| (deg)")
        figs[TRACKING_ERROR] = fig
    return figs
