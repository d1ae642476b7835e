"""Notebook 06's figures, drawn from the files :func:`~.step.run` wrote."""

from __future__ import annotations

import matplotlib.pyplot as plt
import pandas as pd

from ... import plotting
from ...metrics.transfer_figure import plot_straight_pushes
from ...results import Results
from ...study import EPISODES_BEFORE_LEARNED_RANGE
from ...vocabulary import PRIMARY_CRITERION
from .labels import label, label_order


def figures(out: Results) -> dict[str, plt.Figure]:
    """Every figure of notebook 06, drawn from the files :func:`run` wrote."""
    data, tables = out.root / "data", out.root / "tables"
    learned = pd.read_csv(data / "comparison_episodes_before_learned.csv")
    primary = learned[learned.criterion == PRIMARY_CRITERION]
    km = pd.read_csv(data / "comparison_not_yet_learned.csv")
    outcome = pd.read_csv(data / "comparison_task_outcome_curves.csv")
    curves = pd.read_csv(data / "comparison_learning_curves.csv")
    criterion = pd.read_csv(data / "comparison_criterion.csv").iloc[0]
    transferred = pd.read_csv(tables / "comparison_transfer.csv")
    figs = {
        "comparison_episodes_before_learned": plotting.plot_episodes_before_learned(
            primary, EPISODES_BEFORE_LEARNED_RANGE, label_order(primary.label)
        ),
        "comparison_not_yet_learned": plotting.plot_not_yet_learned(
            km[km.criterion == PRIMARY_CRITERION], label_order(km.label)
        ),
        "comparison_task_outcome": plotting.plot_median_curves(
            outcome, "normalised", "normalised task outcome (noise-free policy mean)"
        ),
        "comparison_learning_curves": plotting.plot_median_curves(
            curves, "normalised_ma", "normalised return (moving avg)"
        ),
        "comparison_transfer": plot_transfer(transferred),
        "comparison_straight_pushes": plot_straight_pushes(
            transferred, pd.read_csv(data / "comparison_straight_search.csv")
        ),
    }
    figs["comparison_episodes_before_learned"].axes[0].set_title(
        "Primary criterion: task outcome", fontsize=9
    )
    for name in ("comparison_task_outcome", "comparison_learning_curves"):
        figs[name].axes[0].axhline(criterion.learned_threshold, color="grey", ls="--", lw=0.8)
    return figs


def plot_transfer(transferred: pd.DataFrame) -> plt.Figure:
    """Achieved (pybullet) against predicted (RBFN) r_stepV per learned path, the diagonal,
    and the best continuous straight push found in physics. Conditions of one agent often
    learn the same path: colour is the agent, the marker the condition, points are open."""
    fig, ax = plt.subplots(figsize=(6.0, 4.5), layout="constrained")
    for (agent, condition), part in transferred.groupby(["agent", "condition"], sort=False):
        ax.scatter(
            part.predicted_r_stepV,
            part.achieved_r_stepV,
            s=70 if condition == "visual" else 28,
            marker="o" if condition == "visual" else "D",
            facecolors="none",
            edgecolors=f"C{sorted(set(transferred.agent)).index(agent)}",
            linewidths=1.3,
            label=label(agent, condition),
        )
    values = [transferred.predicted_r_stepV, transferred.achieved_r_stepV]
    low = min(v.min() for v in values)
    high = max(*(v.max() for v in values), transferred.continuous_r_stepV.max())
    ax.plot([low, high], [low, high], color="grey", lw=0.8, label="y = x (achieved = predicted)")
    ax.axhline(
        transferred.continuous_r_stepV.iloc[0],
        color="goldenrod",
        ls="--",
        lw=1,
        label="best continuous straight push (physics)",
    )
    ax.set_xlabel("RBFN prediction r_stepV (deg)")
    ax.set_ylabel("achieved in pybullet (deg)")
    ax.legend(fontsize=7)
    return fig
