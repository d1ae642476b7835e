"""Figures shared by the notebooks (matplotlib/seaborn); each returns its Figure."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns

from .vocabulary import CONDITIONS

THEME = {"context": "notebook", "style": "whitegrid"}
"""The seaborn theme of the notebooks that set one (01, 07): set for the process, since
tick labels are laid out when a figure is saved."""


def _limits(values: pd.Series, diverging: bool) -> tuple[float, float]:
    low, high = float(values.min()), float(values.max())
    if diverging:
        bound = max(abs(low), abs(high)) or 1.0
        return -bound, bound
    return low, high


def panel_title(column: str, value: float) -> str:
    """A facet's title in words with its unit: ``length_mm``, 2 -> ``length = 2 mm``."""
    for suffix, unit in (("_mm", "mm"), ("_deg", "deg")):
        if column.endswith(suffix):
            return f"{column.removesuffix(suffix)} = {value:g} {unit}"
    return f"{column} = {value:g}"


def direction_maps(
    data: pd.DataFrame,
    value: str,
    panel: str,
    label: str,
    cmap: str,
    extrapolated: str | None = None,
) -> plt.Figure:
    """One heat map of ``value`` over (theta_deg, alpha_deg) per distinct ``panel`` value.

    A shared colour scale (from the non-extrapolated panels; centred on 0 for the
    diverging ``vlag``); panels where column ``extrapolated`` is true are titled so.
    """
    panels = sorted(data[panel].unique())
    columns = len(panels) if len(panels) <= 5 else 4
    rows = -(-len(panels) // columns)
    fig, axes = plt.subplots(
        rows,
        columns,
        figsize=(3.3 * columns, 2.9 * rows),
        squeeze=False,
        sharex=True,
        sharey=True,
        layout="constrained",
    )
    inside = data if extrapolated is None else data[~data[extrapolated].astype(bool)]
    vmin, vmax = _limits(inside[value].dropna(), diverging=cmap == "vlag")
    mesh = None
    for index, (ax, key) in enumerate(zip(axes.flat, panels, strict=False)):
        part = data[data[panel] == key]
        image = part.pivot_table(
            index="alpha_deg", columns="theta_deg", values=value, aggfunc="mean", dropna=False
        )
        mesh = ax.pcolormesh(
            image.columns,
            image.index,
            image.values,
            cmap=cmap,
            vmin=vmin,
            vmax=vmax,
            shading="nearest",
        )
        beyond = extrapolated is not None and bool(part[extrapolated].iloc[0])
        ax.set_title(
            panel_title(panel, key) + (" (extrapolation)" if beyond else ""),
            fontsize=9,
            color="firebrick" if beyond else "black",
        )
        if index // columns == rows - 1 or index + columns >= len(panels):
            ax.set_xlabel("theta (deg)")
        if index % columns == 0:
            ax.set_ylabel("alpha (deg)")
    for ax in axes.flat[len(panels) :]:
        ax.axis("off")
    fig.colorbar(mesh, ax=axes, label=label, shrink=0.9)
    return fig


def parity(held_out: pd.DataFrame) -> plt.Figure:
    """Held-out predicted against measured, one panel per output, with the identity line."""
    grid = sns.relplot(
        data=held_out,
        x="measured",
        y="predicted",
        col="output",
        col_wrap=3,
        height=2.6,
        s=8,
        facet_kws={"sharex": False, "sharey": False},
    )
    for ax, output in zip(grid.axes.flat, grid.col_names, strict=True):
        part = held_out[held_out.output == output]
        low = min(part.measured.min(), part.predicted.min())
        high = max(part.measured.max(), part.predicted.max())
        ax.plot([low, high], [low, high], color="grey", lw=0.8)
    return grid.figure


def budget_note(learned: pd.DataFrame) -> str:
    """Where the censored runs of ``learned`` (``label``, ``budget``) are drawn, in words:
    ``'2000 episodes (REINFORCE visual, ...), 1000 (the others)'``."""
    budgets = learned.groupby("label", sort=False).budget.max().astype(int)
    if budgets.nunique() == 1:
        return f"{budgets.iloc[0]} episodes"
    common = budgets.mode().iloc[0]
    others = budgets[budgets != common]
    named = ", ".join(
        f"{budget} ({', '.join(group.index)})" for budget, group in others.groupby(others)
    )
    return f"{named}, {common} (the others)"


def plot_episodes_before_learned(
    learned: pd.DataFrame, study_range: tuple[float, float], order: list[str]
) -> plt.Figure:
    """Episodes before learned per condition: box, seeds as points, censored runs as crosses
    drawn at their learner's budget (named on the figure).

    ``learned``: one row per learner (``label``, ``episodes_before_learned``, ``learned``,
    ``budget``); the study's reported range is drawn as a band.
    """
    fig, ax = plt.subplots(figsize=(8.5, 4.2), layout="constrained")
    ax.axhspan(
        *study_range,
        color="goldenrod",
        alpha=0.18,
        lw=0,
        label=f"study: roughly {study_range[0]:g}-{study_range[1]:g} (slides, approximate)",
    )
    sns.boxplot(
        data=learned,
        x="label",
        y="episodes_before_learned",
        order=order,
        ax=ax,
        color="white",
        showfliers=False,
        width=0.5,
    )
    # the seeds as points, jittered sideways by a seeded generator (reproducible bytes)
    jitter = np.random.default_rng(0)
    position = {name: i for i, name in enumerate(order)}
    for done, style in [
        (True, {"color": "steelblue", "marker": "o", "s": 16, "label": "learned"}),
        (
            False,
            {
                "color": "firebrick",
                "marker": "X",
                "s": 36,
                "label": f"never learned, drawn at its budget: {budget_note(learned)}",
            },
        ),
    ]:
        part = learned[learned.learned.astype(bool) == done]
        x = part.label.map(position).to_numpy(float) + jitter.uniform(-0.2, 0.2, len(part))
        ax.scatter(x, part.episodes_before_learned, zorder=3, lw=0, **style)
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles, strict=True))
    ax.legend(
        unique.values(), unique.keys(), fontsize=8, loc="center left", bbox_to_anchor=(0.0, 0.62)
    )
    ax.set_xticks(range(len(order)), [name.replace(" ", "\n", 1) for name in order])
    ax.set_xlabel("")
    ax.set_ylabel("episodes before learned")
    return fig


def plot_not_yet_learned(curves: pd.DataFrame, order: list[str]) -> plt.Figure:
    """Kaplan-Meier curves of the share of learners not yet learned, one step curve and
    confidence band per condition label, in ``order``.

    ``curves``: :func:`pushpath.metrics.survival.not_yet_learned_curves` with a ``label``
    column (one criterion); each curve holds its value from one episode to the next and
    ends at its group's horizon.
    """
    fig, ax = plt.subplots(figsize=(8.5, 4.2), layout="constrained")
    never = [n for n in order if curves[curves.label == n].not_yet_learned.min() >= 1.0]
    for i, name in enumerate(order):
        if name in never:
            continue  # drawn once below: these curves lie on one another at 1.0
        part = curves[curves.label == name].sort_values("episode")
        colour = f"C{i % 10}"
        ax.step(part.episode, part.not_yet_learned, where="post", color=colour, lw=1.3, label=name)
        ax.fill_between(
            part.episode, part.low, part.high, step="post", color=colour, alpha=0.12, lw=0
        )
    horizon = curves.episode.max()
    if never:
        ax.plot([0, horizon], [1.0, 1.0], color="0.4", ls="--", lw=1.3, label="never learned:")
        for name in never:  # one legend line each, no colour to look for
            ax.plot([], [], " ", label=f"  {name}")
    ax.set_xlim(0, horizon)
    ax.set_ylim(-0.02, 1.04)
    ax.set_xlabel(f"training episodes (up to the comparison's common horizon, {horizon:.0f})")
    ax.set_ylabel("share not yet learned (Kaplan-Meier)")
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.0, 0.5))
    return fig


def plot_median_curves(curves: pd.DataFrame, signal: str, ylabel: str) -> plt.Figure:
    """Median and inter-quartile band over seeds of ``signal`` per episode, one line per label;
    the visual-haptic condition's lines dashed, so that one lying on its visual twin (NAC
    learns alike under both) still shows."""
    fig, ax = plt.subplots(figsize=(8.5, 4.2), layout="constrained")
    for label, part in curves.groupby("label", sort=False):
        dashed = "condition" in part and part.condition.iloc[0] != CONDITIONS[0]
        (line,) = ax.plot(
            part.episode,
            part[f"{signal}_median"],
            lw=1.4 if dashed else 1.2,
            ls=(0, (4, 2)) if dashed else "-",
            label=label,
        )
        ax.fill_between(
            part.episode,
            part[f"{signal}_q25"],
            part[f"{signal}_q75"],
            color=line.get_color(),
            alpha=0.15,
            lw=0,
        )
    ax.set_xlabel("episode")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8)
    return fig
