"""The refinement's figures: the physics outcome against physics pushes spent, and the
simulator's reward landscape near the peak before and after."""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns

from ..pathstudy.settings import ARM_LABELS
from ..plotting import THEME
from .dataset import BLIND, LOOP

COLOURS = {LOOP: "tab:blue", BLIND: "tab:orange"}
LABELS = {LOOP: "refinement loop", BLIND: "blind pushes"}
MARKERS = ("o", "s", "^", "D")


def outcome_figure(arms: pd.DataFrame, best_deg: float, gap_deg: float) -> plt.Figure:
    """Each arm's median learned-path physics outcome (deg) and its bootstrap CI against the
    extra physics pushes fitted, per design; the best straight push and the target as lines."""
    fig, ax = plt.subplots(figsize=(6.8, 4.4))
    names = list(dict.fromkeys(arms["arm"]))
    for (design, arm), table in arms.groupby(["design", "arm"], sort=False):
        table = table.sort_values("pushes_fitted")
        median = table["outcome_median_deg"]
        errors = np.vstack(
            [median - table["outcome_ci_low_deg"], table["outcome_ci_high_deg"] - median]
        )
        shift = 0.4 if design == BLIND else -0.4  # the designs' points side by side
        ax.errorbar(
            table["pushes_fitted"] + shift,
            median,
            yerr=errors,
            color=COLOURS.get(design, "grey"),
            marker=MARKERS[names.index(arm) % len(MARKERS)],
            ls="-" if design == LOOP else "--",
            capsize=3,
            label=f"{LABELS.get(design, design)}: {ARM_LABELS.get(arm, arm)}",
        )
    ax.axhline(best_deg, color="k", lw=1, label=f"best straight push ({best_deg:.2f} deg)")
    ax.axhline(best_deg - gap_deg, color="k", lw=1, ls=":", label=f"target (-{gap_deg:g} deg)")
    ax.set_ylim(top=max(ax.get_ylim()[1], best_deg + 0.05))  # the best push's line shows
    ax.set_xlabel("extra physics pushes the simulator was fitted on")
    ax.set_ylabel("learned paths' r_stepV in physics (deg):\nmedian, 95% bootstrap CI")
    ax.set_title("Policies learned on the refined simulator, executed in physics")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    return fig


def landscape_figure(
    landscapes: pd.DataFrame,
    panels: list[tuple[str, int, str]],
    best: dict,
    pushes: dict[str, pd.DataFrame],
) -> plt.Figure:
    """The simulator's r_stepV (deg) over (theta, alpha) at P_max, one panel per
    ``(design, round, title)`` on one colour scale; the physics optimum (star), the
    simulator's peak on the panel's grid (cross) and the design's extra pushes its simulator
    was fitted on (dots: ``pushes[design]``, the data set with ``round``)."""
    chosen = [
        landscapes[(landscapes["design"] == d) & (landscapes["round"] == k)] for d, k, _ in panels
    ]
    low = min(float(c["r_stepV"].min()) for c in chosen)
    high = max(float(c["r_stepV"].max()) for c in chosen)
    fig, axes = plt.subplots(
        1, len(panels), figsize=(4.6 * len(panels), 4.0), squeeze=False, sharey=True
    )
    for ax, frame, (design, k, title) in zip(axes[0], chosen, panels, strict=True):
        surface = frame.pivot(index="alpha_deg", columns="theta_deg", values="r_stepV")
        image = ax.pcolormesh(
            surface.columns, surface.index, surface.to_numpy(), vmin=low, vmax=high, cmap="viridis"
        )
        ax.contour(surface.columns, surface.index, surface.to_numpy(), colors="w", linewidths=0.5)
        peak = frame.loc[frame["r_stepV"].idxmax()]
        ax.plot(peak["theta_deg"], peak["alpha_deg"], "wx", ms=8, label="simulator's peak")
        ax.plot(best["theta_deg"], best["alpha_deg"], "r*", ms=12, label="physics optimum")
        if design in pushes and k > 0:
            frame_k = pushes[design]
            used = frame_k[(frame_k["round"] >= 1) & (frame_k["round"] <= k)]
            ax.plot(used["theta_deg"], used["alpha_deg"], "k.", ms=3, label="extra pushes")
        ax.set_xlim(surface.columns.min(), surface.columns.max())
        ax.set_ylim(surface.index.min(), surface.index.max())
        ax.set_title(f"{title}\npeak {peak['r_stepV']:.2f} deg", fontsize=9)
        ax.set_xlabel("theta (deg)")
    axes[0][0].set_ylabel("alpha (deg)")
    axes[0][0].legend(fontsize=7, loc="lower left")
    fig.colorbar(image, ax=axes[0].tolist(), label="predicted r_stepV at P_max (deg)")
    return fig


def record_figures(folder: Path) -> dict[str, plt.Figure]:
    """Both figures from a refinement record's files under ``folder`` (what
    :func:`~.command.run_refinement` wrote): by file name."""
    sns.set_theme(**THEME)  # the same layout from the command and from notebook 09
    folder = Path(folder)
    headline = json.loads((folder / "metrics" / "refinement.json").read_text())
    best, gap = headline["best_straight"], float(headline["target_gap_deg"])
    rounds = pd.read_csv(folder / "tables" / "refinement_rounds.csv")
    arms = pd.read_csv(folder / "tables" / "refinement_arms.csv")
    landscapes = pd.read_csv(folder / "data" / "refinement_landscape.csv.gz")
    pushes = {
        design: pd.read_csv(folder / "data" / f"refinement_{design}" / "density_push.csv")
        for design in (LOOP, BLIND)
    }
    last = {d: int(rounds.loc[rounds["design"] == d, "round"].max()) for d in (LOOP, BLIND)}
    panels = [
        (LOOP, 0, "grid only (round 0)"),
        (LOOP, last[LOOP], f"refinement loop, round {last[LOOP]}"),
        (BLIND, last[BLIND], f"blind pushes, round {last[BLIND]}"),
    ]
    return {
        "refinement_outcome": outcome_figure(arms, float(best["r_stepV"]), gap),
        "refinement_landscape": landscape_figure(landscapes, panels, best, pushes),
    }
