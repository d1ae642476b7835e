"""'Episodes before learned': the two criteria, stated and computed.

The primary criterion (issue 11) is the task itself, :func:`task_outcome_learned`: the
visual outcome r_stepV(x_H) of the noise-free policy mean on a fixed evaluation schedule
(:mod:`pushpath.agents.evaluation`), normalised between the initial policy mean and the
CEM optimum of the visual outcome, one yardstick for every agent and reward condition.
The study's return-based criterion below is the secondary one.

For every learner (one agent, reward condition and seed) of a tidy learning
log (:data:`pushpath.agents.LOG_COLUMNS`):

    normalised_e = (R_e - R_init) / (R_opt - R_init)           per episode e
    MA_e         = mean(normalised_{e-w+1} .. normalised_e)    trailing, full windows: e >= w
    learned at   = the first e with MA_e >= threshold

with ``w = metrics.window`` and ``threshold = metrics.learned_threshold``.

- ``R_e``: the study's return of episode ``e`` (the log's ``return`` column; a
  noisy sample: exploration noise and initial-state noise).
- ``R_init``: the **Monte Carlo expected return of the learner's initial
  policy** (its initial parameters, with its own sigma and the task's
  initial-state noise), :func:`pushpath.agents.evaluate` over
  ``metrics.eval_episodes`` episodes with ``metrics.eval_seed``. So
  ``normalised`` is 0 on average at the start, whatever the learner's draw.
- ``R_opt``: the offline optimum of the same simulator and reward condition
  (:func:`pushpath.metrics.optimum.cem_optimum`), by default its noise-free
  return from the nominal start (``which="nominal"``); ``"expected"`` uses its
  Monte Carlo return under the initial-state noise.

A learner that never meets the criterion within its budget (the number of
episodes in its log) is **censored**: ``learned=False`` and
``episodes_before_learned = budget``. It is kept, never dropped; the
statistics (:mod:`.stats`) say how censored runs enter a comparison.

A fixed-sigma Gaussian policy cannot reach the noise-free optimum on average:
``r_ceiling`` in :func:`reference_returns` is the optimum sequence's expected
return under the agent's action noise, and ``attainable`` its normalised value;
when ``attainable < threshold`` the criterion cannot be met by that agent.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from ..agents import TrainingResult, evaluate
from ..tasks import BatchedTask
from .optimum import Optimum, noisy_sequence_return

KEYS = ["agent", "condition", "seed"]
"""A learner's identity across logs (``learner`` is only its index inside one batch)."""

RESULT_COLUMNS = {
    "agent": "'reinforce', 'nac' or 'ppo'",
    "condition": "reward condition",
    "seed": "the learner's seed",
    "episodes_before_learned": "first episode whose trailing moving average reaches the "
    "threshold; the budget when never (censored)",
    "learned": "False: censored at the budget",
    "budget": "episodes in the learner's log",
    "final_normalised": "mean normalised return over the last window episodes",
    "initial_visual_outcome": "mean r_stepV(x_H) over the first window episodes",
    "final_visual_outcome": "mean r_stepV(x_H) over the last window episodes",
    "r_init": "R_init: Monte Carlo expected return of the initial policy",
    "r_opt": "R_opt: the offline optimum's return (CEM)",
}


def reference_returns(
    result: TrainingResult,
    task: BatchedTask,
    optima: Mapping[str, Optimum],
    gamma: float,
    metrics_cfg,
    which: str = "nominal",
) -> pd.DataFrame:
    """R_init and R_opt of each learner of a training batch: one row per learner.

    ``optima`` maps each reward condition to its :class:`Optimum` on ``task``;
    ``gamma`` is the agent's (the study's return). Columns: agent, condition,
    seed, r_init, r_opt, r_ceiling (the optimum sequence's expected return
    under the agent's sigma), attainable (its normalised value).
    """
    learners = result.learners
    r_init = evaluate(
        task,
        result.policy,
        result.initial_params,
        learners.reward_weights,
        gamma,
        learners.end_factor,
        metrics_cfg.eval_episodes,
        metrics_cfg.eval_seed,
    )
    rows, ceilings = [], {}  # the ceiling is one per condition and reward: computed once
    for i, (seed, condition) in enumerate(zip(learners.seeds, learners.conditions, strict=True)):
        optimum = optima[condition]
        k = learners.reward_weights[i]
        key = (condition, tuple(float(w) for w in k))
        if key not in ceilings:
            ceilings[key] = noisy_sequence_return(
                task,
                optimum.actions,
                k,
                gamma,
                learners.end_factor,
                metrics_cfg.eval_episodes,
                metrics_cfg.eval_seed,
                action_sigma=result.policy.sigma,
            )
        ceiling = ceilings[key]
        rows.append(
            {
                "agent": result.agent,
                "condition": condition,
                "seed": seed,
                "r_init": float(r_init[i]),
                "r_opt": optimum_return(optimum, which),
                "r_ceiling": ceiling,
            }
        )
    frame = pd.DataFrame(rows)
    frame["attainable"] = (frame["r_ceiling"] - frame["r_init"]) / (
        frame["r_opt"] - frame["r_init"]
    )
    return frame


def optimum_return(optimum: Optimum, which: str = "nominal") -> float:
    """R_opt of an optimum: ``"nominal"`` (noise-free) or ``"expected"`` (initial-state noise)."""
    if which == "nominal":
        return optimum.nominal_return
    if which == "expected":
        return optimum.expected_return
    raise ValueError(f"which={which!r}: use 'nominal' or 'expected'")


def normalised_returns(log: pd.DataFrame, references: pd.DataFrame) -> pd.DataFrame:
    """The log with ``r_init``, ``r_opt`` and ``normalised`` columns (one row per episode).

    ``references`` has one row per learner (KEYS, r_init, r_opt). Raises
    ValueError for a learner without references or with ``R_opt <= R_init``.
    """
    refs = references[[*KEYS, "r_init", "r_opt"]]
    merged = log.merge(refs, on=KEYS, how="left", validate="many_to_one")
    missing = merged["r_init"].isna() | merged["r_opt"].isna()
    if missing.any():
        row = merged[missing].iloc[0]
        raise ValueError(f"no R_init/R_opt for learner {dict(row[KEYS])}")
    gap = merged["r_opt"] - merged["r_init"]
    if (gap <= 0).any():
        row = merged[gap <= 0].iloc[0]
        raise ValueError(
            f"R_opt={row['r_opt']:.4g} <= R_init={row['r_init']:.4g} for learner "
            f"{dict(row[KEYS])}: the initial policy is already optimal, the criterion is undefined"
        )
    merged["normalised"] = (merged["return"] - merged["r_init"]) / gap
    return merged


def trailing_mean(values: np.ndarray, window: int) -> np.ndarray:
    """Trailing moving average ``(N,)`` of ``values (N,)``: NaN until a full window (e < w)."""
    out = np.full(len(values), np.nan)
    if len(values) >= window:  # each window summed on its own: no cumsum round-off
        out[window - 1 :] = np.lib.stride_tricks.sliding_window_view(values, window).mean(-1)
    return out


def first_learned(normalised: np.ndarray, threshold: float, window: int) -> int | None:
    """1-based episode at which the trailing mean first reaches ``threshold``, or None."""
    hits = np.flatnonzero(trailing_mean(normalised, window) >= threshold)
    return int(hits[0]) + 1 if hits.size else None


def episodes_before_learned(
    log: pd.DataFrame,
    references: pd.DataFrame,
    threshold: float,
    window: int,
) -> pd.DataFrame:
    """One row per learner (columns :data:`RESULT_COLUMNS`), censored runs flagged.

    ``log``: the tidy learning log (any agents, conditions, seeds; episodes
    1..budget per learner); ``references``: R_init and R_opt per learner
    (:func:`reference_returns` or your own, columns KEYS, r_init, r_opt).
    """
    return learned_by_setting(log, references, [(threshold, window)])[(threshold, window)]


def learned_by_setting(
    log: pd.DataFrame, references: pd.DataFrame, settings: Sequence[tuple[float, int]]
) -> dict[tuple[float, int], pd.DataFrame]:
    """:func:`episodes_before_learned` for every ``(threshold, window)`` of ``settings``,
    the log normalised and split by learner once: setting -> its table."""
    frame = normalised_returns(log, references).sort_values([*KEYS, "episode"])
    rows: dict[tuple[float, int], list[dict]] = {setting: [] for setting in settings}
    for key, runs in frame.groupby(KEYS, sort=True):
        normalised = runs["normalised"].to_numpy()
        visual = runs["visual_outcome"].to_numpy()
        budget = len(runs)
        ids = dict(zip(KEYS, key, strict=True))
        reference = {name: float(runs[name].iloc[0]) for name in ("r_init", "r_opt")}
        for threshold, window in rows:
            episode = first_learned(normalised, threshold, window)
            rows[(threshold, window)].append(
                {
                    **ids,
                    "episodes_before_learned": budget if episode is None else episode,
                    "learned": episode is not None,
                    "budget": budget,
                    "final_normalised": float(normalised[-window:].mean()),
                    "initial_visual_outcome": float(visual[:window].mean()),
                    "final_visual_outcome": float(visual[-window:].mean()),
                    **reference,
                }
            )
    columns = list(RESULT_COLUMNS)
    return {setting: pd.DataFrame(table, columns=columns) for setting, table in rows.items()}


def normalised_curves(log: pd.DataFrame, references: pd.DataFrame, window: int) -> pd.DataFrame:
    """Per agent, condition and episode: median and quartiles over seeds of the learning signals.

    Columns: agent, condition, episode, n_seeds, and ``<signal>_median/_q25/_q75`` for
    signal in ``normalised``, ``normalised_ma`` (trailing mean, window ``window``),
    ``visual_outcome`` (r_stepV(x_H)) and ``visual_outcome_ma``.
    """
    frame = normalised_returns(log, references).sort_values([*KEYS, "episode"])
    grouped = frame.groupby(KEYS, sort=False)
    frame["normalised_ma"] = grouped["normalised"].transform(
        lambda v: trailing_mean(v.to_numpy(), window)
    )
    frame["visual_outcome_ma"] = grouped["visual_outcome"].transform(
        lambda v: trailing_mean(v.to_numpy(), window)
    )
    signals = ["normalised", "normalised_ma", "visual_outcome", "visual_outcome_ma"]
    by_episode = frame.groupby(["agent", "condition", "episode"], sort=True)
    out = by_episode["seed"].nunique().rename("n_seeds").to_frame()
    for signal in signals:
        column = by_episode[signal]
        out[f"{signal}_median"] = column.median()
        out[f"{signal}_q25"] = column.quantile(0.25)
        out[f"{signal}_q75"] = column.quantile(0.75)
    return out.reset_index()


def visual_outcome_summary(log: pd.DataFrame, window: int) -> pd.DataFrame:
    """The visual task outcome r_stepV(x_H) per learner: first and last ``window`` episodes.

    Comparable across reward conditions (the return is not: visual-haptic adds
    a haptic term). Columns: agent, condition, seed, initial, final, change.
    """
    frame = log.sort_values([*KEYS, "episode"])
    grouped = frame.groupby(KEYS, sort=True)["visual_outcome"]
    out = pd.DataFrame(
        {
            "initial": grouped.apply(lambda v: float(v.iloc[:window].mean())),
            "final": grouped.apply(lambda v: float(v.iloc[-window:].mean())),
        }
    )
    out["change"] = out["final"] - out["initial"]
    return out.reset_index()


def optimum_table(optima: Mapping[str, Optimum]) -> pd.DataFrame:
    """One row per reward condition: the optimum's returns, visual outcome, final state."""
    rows = []
    for condition, optimum in optima.items():
        final = optimum.states[-1]
        rows.append(
            {
                "condition": condition,
                "nominal_return": optimum.nominal_return,
                "expected_return": optimum.expected_return,
                "visual_outcome": optimum.visual_outcome,
                **{f"final_state_{i}": float(v) for i, v in enumerate(final)},
                "iterations": len(optimum.history),
            }
        )
    return pd.DataFrame(rows)


TASK_OUTCOME_COLUMNS = {
    "agent": "the learner's agent",
    "condition": "reward condition",
    "seed": "the learner's seed",
    "episodes_before_learned": "training episodes before the first evaluation at the "
    "threshold that the next eval_keep evaluations keep; the budget when never (censored)",
    "learned": "False: censored at the budget",
    "budget": "training episodes of the learner (its last evaluation)",
    "final_outcome": "normalised task outcome of the evaluation at the horizon",
    "auc_outcome": "mean normalised task outcome over the evaluations up to the horizon",
    "initial_visual_outcome": "r_stepV(x_H) of the initial policy mean (deg)",
    "final_visual_outcome": "r_stepV(x_H) of the policy mean at the horizon (deg)",
    "optimum_visual_outcome": "the CEM optimum of r_stepV(x_H) on the simulator (deg)",
}
"""The primary criterion's per-learner table (:func:`task_outcome_learned`)."""


def normalised_outcomes(evaluations: pd.DataFrame, optimum_outcome: float) -> pd.DataFrame:
    """The evaluations with ``normalised = (v - v_0) / (v_opt - v_0)`` per learner.

    ``v`` is an evaluation's ``visual_outcome`` (deg), ``v_0`` the learner's evaluation at
    episode 0 (its initial policy mean), ``v_opt`` = ``optimum_outcome``, the offline optimum
    of r_stepV(x_H) on the same simulator: one yardstick for every agent and both reward
    conditions. ValueError for a learner without an episode-0 evaluation or already at the
    optimum.
    """
    frame = evaluations.sort_values([*KEYS, "episode"]).reset_index(drop=True)
    first = frame.groupby(KEYS, sort=False)["episode"].transform("min")
    if (first != 0).any():
        row = frame[first != 0].iloc[0]
        raise ValueError(f"learner {dict(row[KEYS])} has no evaluation at episode 0")
    initial = frame.groupby(KEYS, sort=False)["visual_outcome"].transform("first")
    gap = optimum_outcome - initial
    if (gap <= 0).any():
        row = frame[gap <= 0].iloc[0]
        raise ValueError(
            f"the initial policy of learner {dict(row[KEYS])} is already at the optimum "
            f"({row['visual_outcome']:.4g} >= {optimum_outcome:.4g} deg): the criterion is "
            "undefined"
        )
    return frame.assign(
        initial_visual_outcome=initial, normalised=(frame["visual_outcome"] - initial) / gap
    )


def first_kept(normalised: np.ndarray, threshold: float, keep: int) -> int | None:
    """Index of the first value ``>= threshold`` that the next ``keep`` values keep, or None.

    A hit closer than ``keep`` evaluations to the end cannot be confirmed: None.
    """
    above = np.asarray(normalised) >= threshold
    if len(above) <= keep:
        return None
    windows = np.lib.stride_tricks.sliding_window_view(above, keep + 1).all(-1)
    hits = np.flatnonzero(windows)
    return int(hits[0]) if hits.size else None


def task_outcome_learned(
    evaluations: pd.DataFrame,
    optimum_outcome: float,
    threshold: float,
    keep: int,
    horizon: int | None = None,
) -> pd.DataFrame:
    """The primary criterion, one row per learner (columns :data:`TASK_OUTCOME_COLUMNS`).

    ``evaluations``: the frame of :mod:`pushpath.agents.evaluation` (any agents; episodes
    0, every, ..., budget). Learned at the first evaluation whose normalised outcome
    (:func:`normalised_outcomes`) is at ``threshold`` and stays there for the next ``keep``
    evaluations; ``episodes_before_learned`` is its episode, else the budget (censored).
    ``final_outcome`` and ``auc_outcome`` are read at ``horizon`` (default: each learner's
    budget): give the common budget when agents with other budgets are compared.
    """
    frame = normalised_outcomes(evaluations, optimum_outcome)
    rows = []
    for key, runs in frame.groupby(KEYS, sort=True):
        episodes, normalised = runs["episode"].to_numpy(), runs["normalised"].to_numpy()
        budget = int(episodes[-1])
        hit = first_kept(normalised, threshold, keep)
        upto = episodes <= (budget if horizon is None else horizon)
        rows.append(
            {
                **dict(zip(KEYS, key, strict=True)),
                "episodes_before_learned": budget if hit is None else int(episodes[hit]),
                "learned": hit is not None,
                "budget": budget,
                "final_outcome": float(normalised[upto][-1]),
                "auc_outcome": float(normalised[upto].mean()),
                "initial_visual_outcome": float(runs["initial_visual_outcome"].iloc[0]),
                "final_visual_outcome": float(runs["visual_outcome"].to_numpy()[upto][-1]),
                "optimum_visual_outcome": float(optimum_outcome),
            }
        )
    return pd.DataFrame(rows, columns=list(TASK_OUTCOME_COLUMNS))


def outcome_curves(evaluations: pd.DataFrame, optimum_outcome: float) -> pd.DataFrame:
    """Per agent, condition and evaluation episode: median and quartiles over seeds of the
    normalised task outcome and of r_stepV(x_H) (deg). Columns: agent, condition, episode,
    n_seeds, ``normalised_median/_q25/_q75``, ``visual_outcome_median/_q25/_q75``."""
    frame = normalised_outcomes(evaluations, optimum_outcome)
    grouped = frame.groupby(["agent", "condition", "episode"], sort=True)
    out = grouped["seed"].nunique().rename("n_seeds").to_frame()
    for signal in ("normalised", "visual_outcome"):
        out[f"{signal}_median"] = grouped[signal].median()
        out[f"{signal}_q25"] = grouped[signal].quantile(0.25)
        out[f"{signal}_q75"] = grouped[signal].quantile(0.75)
    return out.reset_index()
