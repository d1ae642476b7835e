"""The figures of notebooks 04 and 05 (:mod:`.curves` computes what they show)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns
from matplotlib import colors

from ..vocabulary import CONDITION_LABELS


def words(value) -> str:
    """A column name or value as a figure shows it: ``visual_haptic`` -> ``visual-haptic``,
    ``scale_free`` -> ``scale free``, ``learning_rate`` -> ``learning rate``."""
    text = str(value)
    return CONDITION_LABELS.get(text, text.replace("_", " "))


def facet_title(column: str, value) -> str:
    """``condition``, ``visual_haptic`` -> ``visual-haptic reward``; else ``column = value``
    in words."""
    if column == "condition":
        return f"{words(value)} reward"
    return f"{words(column)} = {words(value)}"


def plot_curves(
    curves: pd.DataFrame,
    labels: dict[str, str],
    hue: str = "condition",
    row: str | None = None,
    title: str | None = None,
) -> plt.Figure:
    """One panel per metric (columns; ``labels`` maps metric -> axis label, in order) and
    per ``row`` value: a line per ``hue`` value, the mean with its shaded interval."""
    rows = [None] if row is None else list(dict.fromkeys(curves[row]))
    hues = list(dict.fromkeys(curves[hue]))
    colours = dict(zip(hues, plt.get_cmap("tab10").colors, strict=False))
    fig, axes = plt.subplots(
        len(rows),
        len(labels),
        figsize=(5.2 * len(labels), 3.2 * len(rows)),
        squeeze=False,
        sharex=True,
        layout="constrained",
    )
    for r, row_value in enumerate(rows):
        part_row = curves if row is None else curves[curves[row] == row_value]
        for c, (metric, label) in enumerate(labels.items()):
            ax = axes[r, c]
            for hue_value in hues:
                part = part_row[(part_row.metric == metric) & (part_row[hue] == hue_value)]
                if part.empty:
                    continue
                colour = colours[hue_value]
                ax.plot(part.episode, part["mean"], color=colour, lw=1.2, label=words(hue_value))
                ax.fill_between(part.episode, part.low, part.high, color=colour, alpha=0.25, lw=0)
            ax.axhline(0.0, color="grey", lw=0.6, ls=":")
            ax.set_ylabel(label)
            if row is not None:
                ax.set_title(facet_title(row, row_value), fontsize=9)
            if r == len(rows) - 1:
                ax.set_xlabel("episode")
    axes[0, -1].legend(title=words(hue), fontsize=8, title_fontsize=8, loc="best")
    if title:
        fig.suptitle(title, fontsize=10)
    return fig


def plot_paths(
    landscape: pd.DataFrame,
    paths: pd.DataFrame,
    value: str = "r_stepV",
    label: str = "r_stepV, straight push to P_max (deg)",
    panel: str = "condition",
    title: str | None = None,
) -> plt.Figure:
    """One panel per ``panel`` value: the landscape ``value`` over (theta, alpha) and each
    learner's mean push path on it (thin line from the start, dot at the end state).

    The colour scale is centred on 0 with its own slope either side (``TwoSlopeNorm``).
    """
    panels = list(dict.fromkeys(paths[panel]))
    image = landscape.pivot_table(index="alpha_deg", columns="theta_deg", values=value)
    low, high = float(np.nanmin(image.values)), float(np.nanmax(image.values))
    # centred on 0 with a slope per sign, so that a small positive region stays visible
    norm = colors.TwoSlopeNorm(0.0, min(low, -1e-9), max(high, 1e-9))
    fig, axes = plt.subplots(
        1,
        len(panels),
        figsize=(4.6 * len(panels), 4.0),
        squeeze=False,
        sharex=True,
        sharey=True,
        layout="constrained",
    )
    cmap, mesh = sns.color_palette("vlag", as_cmap=True), None
    for ax, key in zip(axes.flat, panels, strict=True):
        mesh = ax.pcolormesh(
            image.columns, image.index, image.values, cmap=cmap, norm=norm, shading="nearest"
        )
        part = paths[paths[panel] == key]
        for _, one in part.groupby("learner"):
            one = one.sort_values("step")
            ax.plot(one.theta_deg, one.alpha_deg, color="black", lw=0.6, alpha=0.5)
            ax.plot(
                one.theta_deg.iloc[-1],
                one.alpha_deg.iloc[-1],
                "o",
                ms=3.5,
                mfc="gold",
                mec="black",
                mew=0.5,
            )
        best = landscape.loc[landscape[value].idxmax()]
        ax.plot(
            best.theta_deg,
            best.alpha_deg,
            marker="*",
            ms=11,
            mfc="white",
            mec="black",
            ls="none",
            label="best straight push",
        )
        ends = part[part.step == part.step.max()]
        ax.set_title(f"{panel} = {key} ({ends.learner.nunique()} learners)", fontsize=9)
        ax.set_xlabel("theta (deg)")
    axes[0, 0].set_ylabel("alpha (deg)")
    axes[0, 0].legend(fontsize=7, loc="lower left")
    fig.colorbar(mesh, ax=axes, label=label, shrink=0.9)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig
