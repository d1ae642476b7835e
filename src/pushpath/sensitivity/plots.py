"""The sweeps' figures: the step-size sensitivity and the haptic-weight curve, drawn from
:mod:`.report`'s tables."""

from __future__ import annotations

import matplotlib.pyplot as plt
import pandas as pd
import seaborn as sns

from ..vocabulary import CONDITIONS
from .plan import UNIT_RATIO
from .report import LEARNER_LABELS


def plot_sensitivity(summary: pd.DataFrame) -> plt.Figure:
    """Share learned (top) and median episodes-before-learned with its CI (bottom) against
    alpha / table alpha, one line per learner, one column per condition; the two readings
    of the tables as printed are marked (returns in deg at 1; in rad at 1/57.3, for the
    visual reward: on the visual-haptic one the unit also moves the haptic weight, which is
    0.01 here, its deg reading)."""
    curves = summary[summary["round"] == "curves"]
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True, layout="constrained")
    palette = dict(
        zip(LEARNER_LABELS, sns.color_palette("colorblind", len(LEARNER_LABELS)), strict=True)
    )
    for column, condition in enumerate(CONDITIONS):
        part = curves[curves.condition == condition]
        for learner, rows in part.groupby("learner", sort=False):
            rows = rows.sort_values("alpha_factor")
            style = dict(color=palette[learner], marker="o", label=LEARNER_LABELS[learner])
            axes[0, column].plot(rows.alpha_factor, rows.learned, **style)
            axes[1, column].errorbar(
                rows.alpha_factor,
                rows.median_episodes,
                yerr=[rows.median_episodes - rows.ci_low, rows.ci_high - rows.median_episodes],
                capsize=2,
                **style,
            )
        # returns in rad are step -2 only for the visual reward (the haptic weight moves too)
        printed = {1.0: "as printed (deg)"}
        if condition == "visual":
            printed[1.0 / UNIT_RATIO] = "as printed (rad)"
        for ax in axes[:, column]:
            ax.set_xscale("log")
            for x in printed:
                ax.axvline(x, color="0.6", lw=0.8, ls="--")
            ax.grid(alpha=0.3)
        weight = " (w = 0.01)" if condition == "visual_haptic" else ""
        axes[0, column].set_title(f"{condition.replace('_', '-')} reward{weight}, tuning seeds")
        axes[0, column].set_ylim(-0.03, 1.03)
        axes[1, column].set_xlabel("alpha / the table's alpha (returns in deg)")
        for x, text in printed.items():
            axes[0, column].annotate(
                text, (x, 1.0), xytext=(3, -10), textcoords="offset points", fontsize=7, color="0.4"
            )
    axes[0, 0].set_ylabel("share of seeds learned")
    axes[1, 0].set_ylabel("median episodes before learned\n(not learned by the horizon = horizon)")
    axes[0, 1].legend(fontsize=8, loc="lower right")
    fig.suptitle(
        "Step-size sensitivity (task-outcome criterion): each learner has its own best step size",
        fontsize=10,
    )
    return fig


def plot_haptic(ratios: pd.DataFrame) -> plt.Figure:
    """The VH/V ratio of median episodes against the haptic weight w (log axis, w = 0 drawn
    one grid step left of the smallest weight and labelled 0; it is shared by both readings
    of pK'), one line per learner and reading, with CIs; a hollow marker where half or fewer
    of either side learned (a ratio of lower bounds); below 1 visual-haptic is faster."""
    fig, ax = plt.subplots(figsize=(7, 4.2), layout="constrained")
    palette = dict(zip(LEARNER_LABELS, sns.color_palette("colorblind", 4), strict=True))
    references = {"initial": "initial grasp", "optimum": "pK at the optimum"}
    weights = sorted(w for w in ratios.haptic_weight.unique() if w > 0)
    zero = weights[0] / UNIT_RATIO**0.5 if weights else 1.0
    ratios = ratios.assign(position=ratios.haptic_weight.where(ratios.haptic_weight > 0, zero))
    for (learner, reference), rows in ratios.groupby(["learner", "haptic_reference"], sort=True):
        control = ratios[(ratios.learner == learner) & (ratios.haptic_weight == 0.0)]
        rows = pd.concat([control, rows]).drop_duplicates("haptic_weight").sort_values("position")
        censored = rows[rows.censored]
        ax.plot(
            censored.position, censored.ratio, "o", mfc="white", color=palette[learner], zorder=3
        )
        ax.errorbar(
            rows.position,
            rows.ratio,
            yerr=[rows.ratio - rows.ratio_low, rows.ratio_high - rows.ratio],
            marker="o" if reference == "initial" else "s",
            ls="-" if reference == "initial" else "--",
            color=palette[learner],
            capsize=2,
            label=f"{LEARNER_LABELS[learner]}, pK' = {references[reference]}",
        )
    ax.axhline(1.0, color="0.5", lw=0.8)
    ax.set_xscale("log")
    ticks = ([zero] if (ratios.haptic_weight == 0).any() else []) + weights
    ax.set_xticks(ticks, ["0" if t == zero else f"{t:.3g}" for t in ticks])
    ax.minorticks_off()
    ax.set_xlabel("haptic weight w = k_H / k_V (r_stepV in deg); slides: 0.01 (deg) or 0.573 (rad)")
    ax.set_ylabel("median episodes, visual-haptic / visual")
    ax.set_title(
        "Claim 2 along the haptic weight: below 1, visual-haptic learns faster "
        "(hollow: half or fewer learned)",
        fontsize=9,
    )
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    return fig
