"""The transfer figure: learned paths in physics against straight pushes, and the search.

Drawn only from the two tables the transfer writes (so a step's ``figures(out)`` redraws
it from files): the transfer table (:func:`pushpath.transfer.transfer_table`,
with the ``continuous`` columns) and the search's evaluations
(:func:`pushpath.transfer.search_straight_push`). Units: deg.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import pandas as pd

from .transfer import SWEEP, best_push

PER_PATH = {
    "achieved_r_stepV": "learned path",
    "same_end_r_stepV": "straight to\nits end point",
    "end_straight_r_stepV": "straight along its\nend direction, P_max",
}
"""The per-path pushes of the left panel, in order, and their axis labels."""


def path_labels(transferred: pd.DataFrame) -> pd.Series:
    """Each row's condition label: its ``label`` column, else ``'agent condition'``."""
    if "label" in transferred:
        return transferred["label"]
    return transferred["agent"] + " " + transferred["condition"].str.replace("_", "-")


def plot_straight_pushes(transferred: pd.DataFrame, evaluations: pd.DataFrame) -> plt.Figure:
    """Left: per learned path, r_stepV in pybullet of the path, of the straight push to its
    end point and of the straight push along its end direction at P_max (one line per path,
    colour = condition), against the best continuous straight push and the grid's best.
    Right: every push the search evaluated over (theta, alpha), coloured by r_stepV, with the
    grid's best node, the best found and the learned paths' end directions."""
    fig, (paths, search) = plt.subplots(
        1, 2, figsize=(11.0, 4.5), layout="constrained", width_ratios=[1.0, 1.1]
    )
    labels = path_labels(transferred)
    positions = range(len(PER_PATH))
    for colour, name in enumerate(dict.fromkeys(labels)):
        part = transferred[labels == name]
        for n, (_, row) in enumerate(part.iterrows()):
            paths.plot(
                positions,
                [row[c] for c in PER_PATH],
                marker="o",
                ms=4,
                lw=0.8,
                alpha=0.8,
                color=f"C{colour}",
                label=name if n == 0 else None,
            )
    best = best_push(evaluations)
    first = transferred.iloc[0]
    paths.axhline(
        best["r_stepV"],
        color="black",
        lw=1,
        label=f"best continuous straight push ({best['r_stepV']:.2f})",
    )
    paths.axhline(
        first.straight_r_stepV,
        color="goldenrod",
        ls="--",
        lw=1,
        label=f"best straight push of the grid ({first.straight_r_stepV:.2f})",
    )
    paths.set_xticks(list(positions), list(PER_PATH.values()), fontsize=8)
    paths.set_ylabel("r_stepV in pybullet (deg)")
    paths.legend(fontsize=7)

    swept = evaluations[evaluations.stage == SWEEP]
    refined = evaluations[evaluations.stage != SWEEP]
    scale = {
        "cmap": "viridis",
        "vmin": evaluations.r_stepV.min(),
        "vmax": evaluations.r_stepV.max(),
    }
    shown = search.scatter(
        swept.theta_deg, swept.alpha_deg, c=swept.r_stepV, s=14, marker="s", **scale
    )
    search.scatter(
        refined.theta_deg,
        refined.alpha_deg,
        c=refined.r_stepV,
        s=10,
        edgecolors="white",
        linewidths=0.3,
        label="Nelder-Mead pushes",
        **scale,
    )
    marks = [
        (
            transferred.sim_theta_deg,
            transferred.sim_alpha_deg,
            {"s": 40, "facecolors": "none", "edgecolors": "red"},
            "learned paths' end directions",
        ),
        (
            first.straight_theta_deg,
            first.straight_alpha_deg,
            {"s": 90, "marker": "X", "color": "goldenrod"},
            "grid's best node",
        ),
        (
            best["theta_deg"],
            best["alpha_deg"],
            {"s": 160, "marker": "*", "color": "black"},
            "best found",
        ),
    ]
    for theta, alpha, look, name in marks:
        search.scatter(theta, alpha, label=name, **look)
    fig.colorbar(shown, ax=search, label="r_stepV at P_max (deg)")
    search.set_xlabel("theta (deg)")
    search.set_ylabel("alpha (deg)")
    search.set_title(f"{len(evaluations)} straight pushes at P_max", fontsize=9)
    search.legend(fontsize=7, loc="lower left")
    return fig
