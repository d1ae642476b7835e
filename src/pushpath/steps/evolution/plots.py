"""Notebook 01's figures, drawn from the files :func:`~.step.run` wrote."""

from __future__ import annotations

import cv2
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns

from ...plotting import THEME
from ...results import Results
from .tables import COMPONENTS, SCENE_IMAGES, summary_plot_data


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
