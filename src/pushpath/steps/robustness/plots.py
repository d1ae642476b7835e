"""Notebook 07's figures, drawn from the files :func:`~.step.run` wrote."""

from __future__ import annotations

import json

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns

from ...plotting import THEME
from ...readings.report import plot_verdicts
from ...results import Results
from .tables import OUTPUTS


def travel_figure(travel: pd.DataFrame) -> plt.Figure:
    """The tip's travel against the commanded P_l (mean and sd over directions), one line per
    stiffness, one panel per support model; the dashed line is a tip that follows exactly."""
    grid = sns.relplot(
        data=travel,
        x="length_mm",
        y="tip_travel_mm",
        hue="pusher_stiffness_n_per_m",
        col="support",
        kind="line",
        marker="o",
        errorbar="sd",
        palette="viridis",
        height=3.0,
    )
    for ax in grid.axes.flat:
        top = travel.length_mm.max()
        ax.plot([0, top], [0, top], "k--", lw=0.8)
    grid.set_axis_labels("commanded P_l (mm)", "tip travel along d (mm)")
    grid.legend.set_title("pusher stiffness (N/m)")
    return grid.figure


SUPPORT_LABELS = {"fixed_spring": "fixed + spring", "hybrid": "hybrid (P2 = -S_O2)"}
"""The support models of step 07 in words (conf/support)."""


def hybrid_figure(hybrid: pd.DataFrame) -> plt.Figure:
    """Straight-ahead yaw and the best straight push's r_stepV per support model and stiffness."""
    fig, axes = plt.subplots(1, 2, figsize=(8, 3.8), layout="constrained")
    for ax, (column, label) in zip(
        axes,
        (
            ("straight_yaw_deg", "yaw, straight ahead at P_max (deg)"),
            ("best_straight_r_stepV_deg", "best straight push r_stepV (deg)"),
        ),
        strict=True,
    ):
        named = hybrid.assign(
            support=hybrid.support.map(SUPPORT_LABELS).fillna(hybrid.support),
            stiffness=hybrid.pusher_stiffness_n_per_m.map("{:g}".format),
        )
        sns.barplot(data=named, x="stiffness", y=column, hue="support", ax=ax)
        ax.set_xlabel("pusher stiffness (N/m)")
        ax.set_ylabel(label)
        handles, labels = ax.get_legend_handles_labels()
        ax.get_legend().remove()  # one key for both panels, above them, clear of the bars
    fig.legend(handles, labels, title="support model", loc="outside upper center", ncols=2)
    return fig


def transfer_figure(
    matrix: pd.DataFrame, valid: pd.DataFrame, averaged: pd.DataFrame, metrics: dict
) -> plt.Figure:
    """Left: the mean r_stepV (deg) in physics of each source's valid learned paths on each
    target, annotated with the valid executions, hatched where too few are valid for the
    averages (``metrics``: step 07's, with the rule); right: each target's references."""
    square, counts = matrix.set_index("learned on"), valid.set_index("learned on")
    names = list(counts.index)
    paths, references = square.loc[names].astype(float), square.drop(index=names).astype(float)
    left_out = ~averaged.set_index("learned on").loc[names, names].to_numpy(bool)
    learners = int(metrics["transfer_executions_per_cell"])
    text = (
        paths.map(lambda v: "" if np.isnan(v) else f"{v:.2f}")
        + "\n"
        + counts.map(lambda n: f"{int(n)}/{learners} valid")
    )
    fig, axes = plt.subplots(
        1, 2, figsize=(2.6 * len(names) + 2.0, 0.7 * len(names) + 2.0), layout="constrained"
    )
    low, high = np.nanmin(square.to_numpy(float)), np.nanmax(square.to_numpy(float))
    for ax, data, annot in ((axes[0], paths, text), (axes[1], references.T, True)):
        sns.heatmap(
            data,
            annot=annot,
            fmt="" if annot is not True else ".2f",
            cmap="viridis",
            vmin=low,
            vmax=high,
            cbar=True,
            cbar_kws={"label": "r_stepV (deg)"},
            annot_kws={"fontsize": 7},
            ax=ax,
        )
    for i, j in zip(*np.nonzero(np.isnan(paths.to_numpy())), strict=True):  # seaborn skips NaN
        axes[0].add_patch(plt.Rectangle((j, i), 1, 1, color="0.9", lw=0))  # no valid path
        axes[0].text(
            j + 0.5, i + 0.5, text.iloc[i, j].strip(), ha="center", va="center", fontsize=7
        )
    for i, j in zip(*np.nonzero(left_out & ~np.isnan(paths.to_numpy())), strict=True):
        axes[0].add_patch(
            plt.Rectangle((j, i), 1, 1, fill=False, hatch="///", edgecolor="0.6", lw=0)
        )
    axes[0].set(xlabel="executed on", ylabel="learned on")
    axes[0].set_title(
        "learned paths in physics: mean r_stepV of the valid ones (deg)\n"
        f"hatched or grey: under {metrics['transfer_min_valid_share']:.0%} valid, "
        "left out of the own/other averages",
        fontsize=8,
    )
    axes[1].set(xlabel="", ylabel="target object")
    axes[1].set_title("each target's references (deg)", fontsize=8)
    axes[1].tick_params(axis="x", labelrotation=20, labelsize=7)
    return fig


OUTPUT_LABELS = {
    "roll_deg": "roll (deg)",
    "pitch_deg": "pitch (deg)",
    "yaw_deg": "yaw (deg)",
    "pk1": "pk1, pusher (PDC)",
    "pk2": "pk2, support s1 (PDC)",
    "pk4": "pk4, support s2 (PDC)",
}
"""Each simulator output's panel title, with its unit."""
SIMULATOR_LABELS = {"rbfn": "RBFN", "gp": "GP", "thin_plate": "thin-plate spline"}
"""Simulator kinds in words; the finer grid's simulator is named after its step."""


def simulator_label(name: str) -> str:
    """``rbfn`` -> ``RBFN``; ``rbfn_step7.5`` -> ``RBFN, 7.5 deg grid``."""
    kind, _, step = name.partition("_step")
    label = SIMULATOR_LABELS.get(kind, kind)
    return f"{label}, {step} deg grid" if step else label


def simulators_figure(simulators: pd.DataFrame) -> plt.Figure:
    """Off-grid physics RMSE of each simulator, one panel per output (titled with its
    unit)."""
    long = simulators.melt(
        id_vars="simulator",
        value_vars=[f"offgrid_rmse_{o}" for o in OUTPUTS],
        var_name="output",
        value_name="rmse",
    ).assign(
        output=lambda f: f.output.str.removeprefix("offgrid_rmse_").map(OUTPUT_LABELS),
        simulator=lambda f: f.simulator.map(simulator_label),
    )
    grid = sns.catplot(
        data=long,
        x="simulator",
        y="rmse",
        col="output",
        col_order=[OUTPUT_LABELS[o] for o in OUTPUTS],
        kind="bar",
        sharey=False,
        height=2.6,
        col_wrap=3,
    )
    grid.set_titles("{col_name}")
    grid.set_axis_labels("", "off-grid RMSE (panel's unit)")
    for ax in grid.axes.flat:
        ax.tick_params(axis="x", labelrotation=30, labelsize=7)
    return grid.figure


def figures(out: Results) -> dict[str, plt.Figure]:
    """Travel, hybrid vs fixed+spring, the transfer matrix, the simulators' off-grid error and
    the verdicts per variant."""
    tables, data = out.root / "tables", out.root / "data"
    metrics = json.loads((out.root / "metrics" / "robustness.json").read_text())
    sns.set_theme(**THEME)  # as notebook 01: figure layouts do not depend on what ran before
    variants_ = pd.read_csv(tables / "robustness_variants.csv")
    verdicts = pd.read_csv(tables / "robustness_verdicts.csv")
    primary = variants_.loc[variants_.canonical, "variant"].iloc[0]
    return {
        "robustness_travel": travel_figure(pd.read_csv(data / "robustness_travel.csv")),
        "robustness_hybrid": hybrid_figure(pd.read_csv(tables / "robustness_hybrid.csv")),
        "robustness_transfer_matrix": transfer_figure(
            pd.read_csv(tables / "robustness_transfer_matrix.csv"),
            pd.read_csv(tables / "robustness_transfer_valid.csv"),
            pd.read_csv(tables / "robustness_transfer_averaged.csv"),
            metrics,
        ),
        "robustness_simulators": simulators_figure(
            pd.read_csv(tables / "robustness_simulators.csv")
        ),
        "robustness_verdicts": plot_verdicts(
            verdicts, list(verdicts.variant), primary, marked="the canonical scene"
        ),
    }
