"""The sweeps' results as tables, verdicts and figures.

Every number is read from the learners' rows (:func:`~.job.run_job`) under the primary
criterion (task outcome); a learner that never learned is censored at its budget.

- :func:`summarise`: per setting (round, learner, step, condition, haptic weight and
  reference), the share learned and the median episodes-before-learned with its
  percentile-bootstrap CI (a lower bound when half or fewer learned).
- :func:`best_steps`: each learner's tuned step per condition on the tuning seeds: the
  smallest median, then the largest share learned, then the step nearest the table's.
- :func:`claim_tests`: claim 1 (each NAC rule against REINFORCE, per condition) on the
  tuned evaluation runs and claim 2 (visual-haptic against visual, per learner, weight and
  reference), Holm-corrected across all of them (one family: every distinct comparison
  once). A test runs only where both arms learned in at least half the seeds; elsewhere the
  verdict is ``not testable: <arm> never learns`` or ``... learns in under half``.
- :func:`haptic_ratios`: the VH/V ratio of median episodes per learner, weight and
  reference, with a paired (seeds resampled jointly) bootstrap CI.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns

from ..metrics.bootstrap import percentile_ci
from ..metrics.stats import compare, holm, median_ci
from ..vocabulary import CONDITIONS, PRIMARY_CRITERION
from .app import JOB_NAME, LEARNED_NAME, PLAN_NAME
from .plan import UNIT_RATIO

SETTING = ["round", "learner", "step", "condition", "haptic_weight", "haptic_reference"]
"""What names one setting's learners."""
SUPPORTED, NOT_REPRODUCED, INCONCLUSIVE = "supported", "not reproduced", "inconclusive"
NOT_TESTABLE = "not testable"
LEARNER_LABELS = {
    "reinforce": "REINFORCE",
    "nac_standard": "eNAC, alpha g_n",
    "nac_scale_free": "eNAC, scale-free",
    "nac_literal": "eNAC, slides' literal rule",
}


class IncompleteRoundError(RuntimeError):
    """A round's folder with a job that did not finish."""


def collect(round_dir: Path) -> pd.DataFrame:
    """Every job's rows of a round folder (its ``plan.json`` says how many jobs there are);
    :class:`IncompleteRoundError` names the jobs without ``job.json``."""
    round_dir = Path(round_dir)
    plan = json.loads((round_dir / PLAN_NAME).read_text())
    n_jobs = len(plan["jobs"])
    missing = [str(i) for i in range(n_jobs) if not (round_dir / str(i) / JOB_NAME).is_file()]
    if missing:
        raise IncompleteRoundError(
            f"{round_dir}: job(s) {', '.join(missing)} of {n_jobs} did not finish; rerun "
            "pushpath sensitivity with the same arguments (finished jobs are kept)"
        )
    frames = [pd.read_csv(round_dir / str(i) / LEARNED_NAME) for i in range(n_jobs)]
    return pd.concat(frames, ignore_index=True)


def primary(learned: pd.DataFrame) -> pd.DataFrame:
    """The rows of the primary criterion (task outcome)."""
    return learned[learned.criterion == PRIMARY_CRITERION]


def _setting_keys(frame: pd.DataFrame) -> list[str]:
    return [c for c in SETTING if c in frame.columns]


def summarise(learned: pd.DataFrame, seed: int = 0, n_resamples: int = 9999) -> pd.DataFrame:
    """One row per setting: alpha, n, share learned, median episodes [CI], censored flag,
    diverged learners, budget (primary criterion)."""
    rows = []
    frame = primary(learned).assign(haptic_weight=lambda f: f.haptic_weight.fillna(-1.0))
    for key, part in frame.groupby(_setting_keys(frame), sort=True, dropna=False):
        episodes = part.episodes_before_learned.to_numpy(float)
        median, low, high = median_ci(episodes, n_resamples=n_resamples, seed=seed)
        share = float(part.learned.mean())
        rows.append(
            {
                **dict(zip(_setting_keys(frame), key, strict=True)),
                "alpha_factor": float(part.alpha_factor.iloc[0]),
                "learning_rate": float(part.learning_rate.iloc[0]),
                "n": len(part),
                "learned": share,
                "median_episodes": median,
                "ci_low": low,
                "ci_high": high,
                "median_censored": share <= 0.5,
                "n_diverged": int(part.diverged.sum()),
                "budget": int(part.budget.max()),
            }
        )
    table = pd.DataFrame(rows)
    table["haptic_weight"] = table.haptic_weight.where(table.haptic_weight >= 0.0)
    return table


def _choose(part: pd.DataFrame) -> pd.Series:
    """The best row of one learner's settings: smallest median, largest share, |step| least."""
    ranked = part.assign(distance=part.step.abs()).sort_values(
        ["median_episodes", "learned", "distance"], ascending=[True, False, True]
    )
    return ranked.iloc[0]


def best_steps(summary: pd.DataFrame, by: Sequence[str] = ("learner", "condition")) -> pd.DataFrame:
    """Each group's (default: learner and condition) best setting (:func:`_choose`), with
    ``width_decades``: log10 of the ratio of the largest to the smallest alpha at which at
    least half the seeds learned (0 for one grid point, NaN for none)."""
    rows = []
    for _, part in summary.groupby(list(by), sort=False, dropna=False):
        best = _choose(part)
        good = part[part.learned >= 0.5].alpha_factor
        width = math.log10(good.max() / good.min()) if len(good) else float("nan")
        rows.append({**best.drop("distance").to_dict(), "width_decades": width})
    return pd.DataFrame(rows)


def _testable(a: pd.DataFrame, b: pd.DataFrame, names: tuple[str, str]) -> str:
    """'' when both arms learned in at least half the seeds, else why the claim is not
    testable."""
    for rows, name in zip((a, b), names, strict=True):
        share = rows.learned.mean()
        if share == 0:
            return f"{NOT_TESTABLE}: {name} never learns"
        if share < 0.5:
            return f"{NOT_TESTABLE}: {name} learns in {share:.0%} of seeds (under half)"
    return ""


def _outcome(row: dict, alpha: float) -> str:
    if row["reason"]:
        return row["reason"]
    if row["p_holm"] < alpha and row["statistic"] != 0:
        return SUPPORTED if row["statistic"] > 0 else NOT_REPRODUCED
    return INCONCLUSIVE


def claim_tests(
    tuned: pd.DataFrame,
    haptic: pd.DataFrame,
    seed: int = 0,
    n_resamples: int = 9999,
    alpha: float = 0.05,
) -> pd.DataFrame:
    """Both claims' tests, one row per distinct comparison, Holm across all of them.

    ``tuned``: the tuned round's rows (every learner, both conditions, evaluation seeds);
    ``haptic``: the haptic round's (visual-haptic at each weight and reference). Claim 1:
    each NAC rule against REINFORCE per condition (log-rank, unpaired); claim 2: each
    haptic setting against the same learner's tuned visual runs (sign test, paired by
    seed). ``verdict``: supported, not reproduced (significant the other way), inconclusive,
    or not testable (an arm learns in under half the seeds; no test, p NaN).
    """
    tuned, haptic = primary(tuned), primary(haptic)
    comparisons = []
    reinforce = tuned[tuned.learner == "reinforce"]
    for learner in sorted(set(tuned.learner) - {"reinforce"}):
        for condition in CONDITIONS:
            a = tuned[(tuned.learner == learner) & (tuned.condition == condition)]
            b = reinforce[reinforce.condition == condition]
            if len(a) and len(b):
                setting = {"condition": condition, "haptic_weight": np.nan, "haptic_reference": ""}
                comparisons.append(
                    ("1: NAC faster than REINFORCE", learner, "reinforce", setting, a, b, False)
                )
    for (learner, weight, reference), a in haptic.groupby(
        ["learner", "haptic_weight", "haptic_reference"], sort=True
    ):
        b = tuned[(tuned.learner == learner) & (tuned.condition == "visual")]
        if len(b):
            setting = {"condition": "", "haptic_weight": weight, "haptic_reference": reference}
            comparisons.append(
                ("2: visual-haptic faster than visual", learner, learner, setting, a, b, True)
            )
    rows = []
    for claim, name_a, name_b, setting, a, b, paired in comparisons:
        a = a.assign(agent=name_a)
        b = b.assign(agent=name_b)
        arms = (
            f"{LEARNER_LABELS[name_a]}" + (" VH" if paired else ""),
            LEARNER_LABELS[name_b] + (" V" if paired else ""),
        )
        numbers = compare(a, b, seed=seed, n_resamples=n_resamples, paired=paired)
        reason = _testable(a, b, arms)
        if reason:
            numbers["p"] = float("nan")
        rows.append(
            {
                "claim": claim,
                "a": name_a,
                "b": name_b,
                **setting,
                "step_a": float(a.step.iloc[0]),
                "step_b": float(b.step.iloc[0]),
                **numbers,
                "reason": reason,
            }
        )
    table = pd.DataFrame(rows)
    table["p_holm"] = holm(table.p.to_numpy(float))
    table["verdict"] = [_outcome(r, alpha) for r in table.to_dict("records")]
    return table


BASELINE_NOTES = {
    "visual": "the pipeline's run (step 06); its updates ignore the return's scale",
    "visual_haptic": "the pipeline's run (step 06), at its haptic weight w = 0.573",
}
"""Why PPO's and CMA-ES's rows stand beside the tuned learners: PPO normalises its rewards
(VecNormalize) and CMA-ES ranks its candidates, so neither has a step size that the
return's unit sets."""


def tuned_comparison(
    summary: pd.DataFrame,
    baselines: pd.DataFrame | None = None,
    seed: int = 0,
    n_resamples: int = 9999,
) -> pd.DataFrame:
    """The tuned round per learner and condition (evaluation seeds), then PPO and CMA-ES
    from ``baselines`` (the pipeline's ``comparison_episodes_before_learned`` rows, if
    given): learner, condition, step, alpha, share learned, median episodes [CI], budget."""
    columns = ["learner", "condition", "step", "learning_rate", "n", "learned"]
    columns += ["median_episodes", "ci_low", "ci_high", "median_censored", "budget"]
    tuned = summary[summary["round"] == "tuned"][columns].assign(note="tuned on the tuning seeds")
    rows = [tuned]
    if baselines is not None:
        for (agent, condition), part in primary(baselines).groupby(["agent", "condition"]):
            if agent not in ("ppo", "cmaes"):
                continue
            episodes = part.episodes_before_learned.to_numpy(float)
            median, low, high = median_ci(episodes, n_resamples=n_resamples, seed=seed)
            share = float(part.learned.mean())
            rows.append(
                pd.DataFrame(
                    [
                        {
                            "learner": agent,
                            "condition": condition,
                            "n": len(part),
                            "learned": share,
                            "median_episodes": median,
                            "ci_low": low,
                            "ci_high": high,
                            "median_censored": share <= 0.5,
                            "budget": int(part.budget.max()),
                            "note": BASELINE_NOTES[condition],
                        }
                    ]
                )
            )
    return pd.concat(rows, ignore_index=True)


def _paired_ratio(x, y, axis):
    return np.median(x, axis=axis) / np.median(y, axis=axis)


def haptic_ratios(
    tuned: pd.DataFrame, haptic: pd.DataFrame, seed: int = 0, n_resamples: int = 9999
) -> pd.DataFrame:
    """Per haptic learner, weight and reference: the VH/V ratio of median episodes (both
    censored at the common horizon, paired by seed) with its paired bootstrap CI."""
    tuned, haptic = primary(tuned), primary(haptic)
    rows = []
    for (learner, weight, reference), vh in haptic.groupby(
        ["learner", "haptic_weight", "haptic_reference"], sort=True
    ):
        v = tuned[(tuned.learner == learner) & (tuned.condition == "visual")]
        if v.empty:
            continue
        common = sorted(set(vh.seed) & set(v.seed))
        vh, v = vh.set_index("seed").loc[common], v.set_index("seed").loc[common]
        horizon = float(min(vh.budget.min(), v.budget.min()))
        a = np.minimum(vh.episodes_before_learned.to_numpy(float), horizon)
        b = np.minimum(v.episodes_before_learned.to_numpy(float), horizon)
        ratio, low, high = percentile_ci(
            (a, b), _paired_ratio, True, n_resamples=n_resamples, seed=seed
        )
        rows.append(
            {
                "learner": learner,
                "haptic_weight": weight,
                "haptic_reference": reference,
                "step": float(vh.step.iloc[0]),
                "learned_vh": float(vh.learned.mean()),
                "learned_v": float(v.learned.mean()),
                "median_vh": float(np.median(a)),
                "median_v": float(np.median(b)),
                "ratio": ratio,
                "ratio_low": low,
                "ratio_high": high,
                "horizon": horizon,
            }
        )
    return pd.DataFrame(rows)


def plot_sensitivity(summary: pd.DataFrame) -> plt.Figure:
    """Share learned (top) and median episodes-before-learned with its CI (bottom) against
    alpha / table alpha, one line per learner, one column per condition; the two readings
    of the tables as printed are marked (returns in deg at 1, in rad at 1/57.3)."""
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
        for ax in axes[:, column]:
            ax.set_xscale("log")
            for x in (1.0, 1.0 / UNIT_RATIO):
                ax.axvline(x, color="0.6", lw=0.8, ls="--")
            ax.grid(alpha=0.3)
        axes[0, column].set_title(f"{condition.replace('_', '-')} reward (tuning seeds)")
        axes[0, column].set_ylim(-0.03, 1.03)
        axes[1, column].set_xlabel("alpha / the table's alpha (returns in deg)")
        for x, text in ((1.0, "as printed (deg)"), (1.0 / UNIT_RATIO, "as printed (rad)")):
            axes[0, column].annotate(
                text, (x, 1.0), xytext=(3, -10), textcoords="offset points", fontsize=7, color="0.4"
            )
    axes[0, 0].set_ylabel("share of seeds learned")
    axes[1, 0].set_ylabel("median episodes before learned\n(never learned = budget)")
    axes[0, 1].legend(fontsize=8, loc="lower right")
    fig.suptitle(
        "Step-size sensitivity (task-outcome criterion): each learner has its own best step size",
        fontsize=10,
    )
    return fig


def plot_haptic(ratios: pd.DataFrame) -> plt.Figure:
    """The VH/V ratio of median episodes against the haptic weight w (symlog: w = 0 at the
    left), one line per learner and reading of pK', with CIs; below 1 visual-haptic is faster."""
    fig, ax = plt.subplots(figsize=(7, 4.2), layout="constrained")
    palette = dict(zip(LEARNER_LABELS, sns.color_palette("colorblind", 4), strict=True))
    references = {"initial": "initial grasp", "optimum": "pK at the optimum"}
    for (learner, reference), rows in ratios.groupby(["learner", "haptic_reference"], sort=True):
        rows = rows.sort_values("haptic_weight")
        ax.errorbar(
            rows.haptic_weight,
            rows.ratio,
            yerr=[rows.ratio - rows.ratio_low, rows.ratio_high - rows.ratio],
            marker="o" if reference == "initial" else "s",
            ls="-" if reference == "initial" else "--",
            color=palette[learner],
            capsize=2,
            label=f"{LEARNER_LABELS[learner]}, pK' = {references[reference]}",
        )
    ax.axhline(1.0, color="0.5", lw=0.8)
    ax.set_xscale("symlog", linthresh=0.005)
    ax.set_xlabel("haptic weight w = k_H / k_V (r_stepV in deg); slides: 0.01 (deg) or 0.573 (rad)")
    ax.set_ylabel("median episodes, visual-haptic / visual")
    ax.set_title(
        "Claim 2 along the haptic weight: below 1, visual-haptic learns faster", fontsize=10
    )
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    return fig
