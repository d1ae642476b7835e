"""The sweeps' results as tables, verdicts and figures.

Every number is read from the learners' rows (:func:`~.job.run_job`) under the primary
criterion (task outcome), every learner censored at the **common horizon**, the smallest
budget of the sweep (eNAC's 1000 episodes; REINFORCE's table gives it 2000): a learner that
learned later counts as not learned, as in the claims' tests, so a step size is never
chosen for learning the tests do not see.

- :func:`summarise`: per setting (round, learner, step, condition, haptic weight and
  reference), the share learned and the median episodes-before-learned with its
  percentile-bootstrap CI (a lower bound when half or fewer learned).
- :func:`best_steps`: each learner's tuned step per condition on the tuning seeds: an
  uncensored median first (more than half learned), the smallest median, then the largest
  share learned, then the step nearest the middle of the group's grid (the table's value;
  in the haptic re-tune, the visual condition's best).
- :func:`claim_tests`: claim 1 (each NAC rule against REINFORCE, per condition) on the
  tuned evaluation runs and claim 2 (visual-haptic against visual, per learner, weight and
  reference), Holm-corrected across all of them (one family: every distinct comparison
  once; the w = 0 runs, with no haptic term, are a control outside the family). A test runs
  only where both arms learned in at least half the seeds; elsewhere the verdict is ``not
  testable: <arm> never learns`` or ``... learns in under half``.
- :func:`haptic_ratios`: the VH/V ratio of median episodes per learner, weight and
  reference, with a paired (seeds resampled jointly) bootstrap CI.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from ..metrics.bootstrap import percentile_ci
from ..metrics.paired import pair_by_seed
from ..metrics.stats import NOT_TESTABLE, compare, holm, median_ci, untestable, verdict
from ..metrics.survival import censor_at
from ..vocabulary import CONDITIONS, PRIMARY_CRITERION
from .app import JOB_NAME, LEARNED_NAME, PLAN_NAME

SETTING = ["round", "learner", "step", "condition", "haptic_weight", "haptic_reference"]
"""What names one setting's learners."""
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


def common_horizon(learned: pd.DataFrame) -> int:
    """The smallest budget of any learner: where every comparison is censored."""
    return int(learned.budget.min())


def jobs_table(folder: Path, rounds: Sequence[str]) -> pd.DataFrame:
    """One row per finished job of a run folder's ``rounds``: its round and entry, the job's
    fields, every config override it ran with, pK' (PDC), the CEM optimum of r_stepV(x_H)
    (deg), diverged learners and seconds (the record of how each number was made)."""
    rows = []
    for name in rounds:
        for path in sorted(
            Path(folder, name).glob(f"*/{JOB_NAME}"), key=lambda p: int(p.parent.name)
        ):
            record = json.loads(path.read_text())
            job = record["job"]
            rows.append(
                {
                    **job,
                    "index": record["index"],
                    "conditions": " ".join(job["conditions"]),
                    "overrides": " ".join(record["overrides"]),
                    "pk_reference_pdc": " ".join(f"{v:.6g}" for v in record["pk_reference_pdc"]),
                    "visual_optimum_deg": record["visual_optimum_deg"],
                    "n_diverged": record["n_diverged"],
                    "seconds": record["seconds"],
                }
            )
    return pd.DataFrame(rows)


def primary(learned: pd.DataFrame, horizon: int | None = None) -> pd.DataFrame:
    """The rows of the primary criterion (task outcome), censored at ``horizon`` (default
    :func:`common_horizon` of these rows), which becomes their ``budget``."""
    rows = learned[learned.criterion == PRIMARY_CRITERION]
    if rows.empty:
        return rows
    horizon = common_horizon(rows) if horizon is None else int(horizon)
    return censor_at(rows, horizon).assign(budget=horizon)


def _setting_keys(frame: pd.DataFrame) -> list[str]:
    return [c for c in SETTING if c in frame.columns]


def group_numbers(part: pd.DataFrame, seed: int = 0, n_resamples: int = 9999) -> dict:
    """One group of learners' n, share learned, median episodes with its bootstrap CI,
    whether the median is censored (half or fewer learned: a lower bound), and budget."""
    episodes = part.episodes_before_learned.to_numpy(float)
    median, low, high = median_ci(episodes, n_resamples=n_resamples, seed=seed)
    share = float(part.learned.mean())
    return {
        "n": len(part),
        "learned": share,
        "median_episodes": median,
        "ci_low": low,
        "ci_high": high,
        "median_censored": share <= 0.5,
        "budget": int(part.budget.max()),
    }


def summarise(
    learned: pd.DataFrame, horizon: int | None = None, seed: int = 0, n_resamples: int = 9999
) -> pd.DataFrame:
    """One row per setting: alpha, n, share learned, median episodes [CI], censored flag
    (half or fewer learned: the median is a lower bound), diverged learners, ``budget`` (the
    horizon every learner is censored at, :func:`primary`)."""
    rows = []
    frame = primary(learned, horizon).assign(haptic_weight=lambda f: f.haptic_weight.fillna(-1.0))
    for key, part in frame.groupby(_setting_keys(frame), sort=True, dropna=False):
        rows.append(
            {
                **dict(zip(_setting_keys(frame), key, strict=True)),
                "alpha_factor": float(part.alpha_factor.iloc[0]),
                "learning_rate": float(part.learning_rate.iloc[0]),
                **group_numbers(part, seed, n_resamples),
                "n_diverged": int(part.diverged.sum()),
            }
        )
    table = pd.DataFrame(rows)
    table["haptic_weight"] = table.haptic_weight.where(table.haptic_weight >= 0.0)
    return table


def _choose(part: pd.DataFrame) -> pd.Series:
    """The best row of one group's settings: an uncensored median first, the smallest
    median, the largest share learned, then the step nearest the middle of the group's grid."""
    ranked = part.assign(distance=(part.step - part.step.median()).abs()).sort_values(
        ["median_censored", "median_episodes", "learned", "distance"],
        ascending=[True, True, False, True],
    )
    return ranked.iloc[0].drop("distance")


def _good_range(part: pd.DataFrame, best_step: float) -> tuple[float, bool]:
    """The decades of alpha (log10 of the outermost grid points' ratio) of the run of
    consecutive steps around ``best_step`` where at least half the seeds learned, and
    whether that run reaches the grid's edge (then the range is a lower bound). NaN when
    the best step itself has fewer than half learned."""
    grid = part.sort_values("step").reset_index(drop=True)
    good = (grid.learned >= 0.5).to_numpy()
    at = int(np.flatnonzero(grid.step.to_numpy() == best_step)[0])
    if not good[at]:
        return float("nan"), False
    low, high = at, at
    while low > 0 and good[low - 1]:
        low -= 1
    while high < len(grid) - 1 and good[high + 1]:
        high += 1
    width = math.log10(grid.alpha_factor[high] / grid.alpha_factor[low])
    return width, bool(low == 0 or high == len(grid) - 1)


def best_steps(summary: pd.DataFrame, by: Sequence[str] = ("learner", "condition")) -> pd.DataFrame:
    """Each group's (default: learner and condition) best setting (:func:`_choose`), with
    ``width_decades`` and ``width_at_edge`` (:func:`_good_range`)."""
    rows = []
    for _, part in summary.groupby(list(by), sort=False, dropna=False):
        best = _choose(part)
        width, at_edge = _good_range(part, best.step)
        rows.append({**best.to_dict(), "width_decades": width, "width_at_edge": at_edge})
    return pd.DataFrame(rows)


CONTROL = "control: no haptic term"
"""The verdict column of the w = 0 rows: the visual return trained as the visual-haptic
condition, a check of the comparison itself, outside the claims' family."""


def _testable(numbers: dict, names: tuple[str, str]) -> str:
    """'' when both arms learned in at least half the seeds (at the common horizon, as
    :func:`~pushpath.metrics.stats.compare` counts them), else the verdict that says why the
    claim is not testable."""
    reason = untestable(numbers, names)
    return f"{NOT_TESTABLE}: {reason}" if reason else ""


def _outcome(row: dict, alpha: float) -> str:
    """The row's not-testable reason, the control's label, or the study's verdict rule
    (:func:`~pushpath.metrics.stats.verdict`) on its numbers."""
    if row["reason"]:
        return row["reason"]
    if row["control"]:
        return CONTROL
    return verdict(row, alpha).outcome


def _haptic_pairs(tuned: pd.DataFrame, haptic: pd.DataFrame):
    """Each haptic setting's rows with the same learner's tuned visual rows:
    ``((learner, w, reference), visual_haptic_rows, visual_rows)``, where both exist."""
    for key, visual_haptic in haptic.groupby(
        ["learner", "haptic_weight", "haptic_reference"], sort=True
    ):
        visual = tuned[(tuned.learner == key[0]) & (tuned.condition == "visual")]
        if len(visual):
            yield key, visual_haptic, visual


def claim_tests(
    tuned: pd.DataFrame,
    haptic: pd.DataFrame,
    horizon: int | None = None,
    seed: int = 0,
    n_resamples: int = 9999,
    alpha: float = 0.05,
) -> pd.DataFrame:
    """Both claims' tests, one row per distinct comparison, Holm across all of them but the
    w = 0 controls (``control``; their verdict :data:`CONTROL`, their ``p_holm`` NaN).

    ``tuned``: the tuned round's rows (every learner, both conditions, evaluation seeds);
    ``haptic``: the haptic round's (visual-haptic at each weight and reference). Claim 1:
    each NAC rule against REINFORCE per condition (log-rank, unpaired); claim 2: each
    haptic setting against the same learner's tuned visual runs (sign test, paired by
    seed). ``verdict``: supported, not reproduced (significant the other way), inconclusive,
    or not testable (an arm learns in under half the seeds; no test, p NaN). ``horizon``:
    where every learner is censored (default: the smallest budget of either frame).
    """
    if horizon is None:
        horizon = common_horizon(pd.concat([tuned, haptic]))
    tuned, haptic = primary(tuned, horizon), primary(haptic, horizon)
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
    for (learner, weight, reference), a, b in _haptic_pairs(tuned, haptic):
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
        reason = _testable(numbers, arms)
        if reason:
            numbers["p"] = float("nan")
        control = paired and setting["haptic_weight"] == 0.0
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
                "control": control,
            }
        )
    table = pd.DataFrame(rows)
    table["p_holm"] = holm(table.p.where(~table.control).to_numpy(float))  # controls: no claim
    table["verdict"] = [_outcome(r, alpha) for r in table.to_dict("records")]
    return table


BASELINE_NOTE = "the pipeline's run (step 06); its updates ignore the return's scale"
"""Why PPO's and CMA-ES's visual rows stand beside the tuned learners: PPO normalises its
rewards (VecNormalize) and CMA-ES ranks its candidates, so neither has a step size that the
return's unit sets. Their visual-haptic runs are at the pipeline's haptic weight only (the
slides' k with returns in deg: w = 0.01), with no weight re-tuned, so they are left out."""


def tuned_comparison(summary: pd.DataFrame) -> pd.DataFrame:
    """The tuned round per learner and condition (evaluation seeds): learner, condition,
    step, alpha, share learned, median episodes [CI], budget, note."""
    columns = ["learner", "condition", "step", "learning_rate", "n", "learned"]
    columns += ["median_episodes", "ci_low", "ci_high", "median_censored", "budget"]
    tuned = summary[summary["round"] == "tuned"][columns]
    return tuned.assign(note="tuned on the tuning seeds").reset_index(drop=True)


def baseline_rows(
    learned: pd.DataFrame, horizon: int, seed: int = 0, n_resamples: int = 9999
) -> pd.DataFrame:
    """PPO's and CMA-ES's visual runs (the pipeline's ``comparison_episodes_before_learned``
    rows) as :func:`tuned_comparison`'s rows, censored at ``horizon`` (:data:`BASELINE_NOTE`).
    They are joined where the record is shown, not stored in it: the record does not depend
    on the pipeline's run."""
    rows = []
    for (agent, condition), part in primary(learned, horizon).groupby(["agent", "condition"]):
        if agent in ("ppo", "cmaes") and condition == "visual":
            numbers = group_numbers(part, seed, n_resamples)
            rows.append({"learner": agent, "condition": condition, **numbers})
    return pd.DataFrame(rows).assign(note=BASELINE_NOTE)


def _paired_ratio(x, y, axis):
    return np.median(x, axis=axis) / np.median(y, axis=axis)


def haptic_ratios(
    tuned: pd.DataFrame,
    haptic: pd.DataFrame,
    horizon: int | None = None,
    seed: int = 0,
    n_resamples: int = 9999,
) -> pd.DataFrame:
    """Per haptic learner, weight and reference: the VH/V ratio of median episodes (both
    censored at the common horizon, paired by seed) with its paired bootstrap CI;
    ``censored`` when half or fewer of either side learned (a ratio of lower bounds: 1.00
    then says nothing about which learns faster)."""
    if horizon is None:
        horizon = common_horizon(pd.concat([tuned, haptic]))
    tuned, haptic = primary(tuned, horizon), primary(haptic, horizon)
    rows = []
    for (learner, weight, reference), vh, v in _haptic_pairs(tuned, haptic):
        vh, v = pair_by_seed(vh, v)
        a = vh.episodes_before_learned.to_numpy(float)
        b = v.episodes_before_learned.to_numpy(float)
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
                "censored": bool(vh.learned.mean() <= 0.5 or v.learned.mean() <= 0.5),
                "horizon": horizon,
            }
        )
    return pd.DataFrame(rows)
