"""What notebooks 04 and 05 show about a batch of learners: curves, finals, paths, figures.

- :func:`mean_curves`: per episode, the mean over seeds of each learner's
  trailing moving average (``window`` episodes), with a two-sided Student-t
  interval over seeds, ``mean +- t_{(1+level)/2, n-1} sd / sqrt(n)`` (``n``
  seeds; no interval for ``n < 2``). Seeds are independent learners, so the
  t-interval is the interval of the mean curve; it assumes roughly normal
  per-seed values, which a moving average helps.
- :func:`first_and_last` / :func:`summarise`: each learner's mean over its
  first and last ``window`` episodes, and per condition the mean of the last
  with the same t-interval and the fraction of learners whose last beats their first.
- :func:`train_reporting_divergence`: train, and when a learner diverges
  (:class:`DivergenceError`, :class:`SingularFisherError`) record which seed,
  condition and episode, drop it and train the others again (a learner's
  numbers do not depend on its batch, so the others are exactly what they
  were); the diverged learners are a result, never hidden.
- :func:`path_frame` and :func:`policy_diagnostics`: the mean policies' push
  paths (over the reward landscape) and whether their means sit outside the
  action box or their tanh units saturate.

Their figures are :mod:`.plots` (matplotlib is not loaded where only these are computed,
as in a worker process).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import pandas as pd
import torch
from scipy import stats

from ..config import AgentConfig
from ..tasks import BatchedTask
from .enac import SingularFisherError
from .learners import DivergenceError, Learners, TrainingResult
from .policies import MLPGaussianPolicy, normalise
from .rollout import mean_path

LEVEL = 0.95
SATURATED = 0.99
"""A tanh unit counts as saturated when ``|tanh| > SATURATED`` (its slope below 0.02)."""


def t_interval(values: np.ndarray, level: float = LEVEL) -> tuple[float, float, float]:
    """Mean and two-sided Student-t interval ``(mean, low, high)`` of independent values."""
    values = np.asarray(values, dtype=float)
    n = values.size
    mean = float(values.mean()) if n else float("nan")
    if n < 2:
        return mean, float("nan"), float("nan")
    half = stats.t.ppf(0.5 + level / 2, n - 1) * values.std(ddof=1) / np.sqrt(n)
    return mean, mean - half, mean + half


def smoothed(
    log: pd.DataFrame, value: str, window: int, keys: Sequence[str] = ("learner",)
) -> pd.Series:
    """Each learner's trailing moving average of ``value`` over ``window`` episodes.

    A learner is a distinct ``keys`` tuple. The first ``window - 1`` episodes
    average what there is so far (``min_periods=1``).
    """
    keys = list(keys)
    ordered = log.sort_values([*keys, "episode"])
    rolled = ordered.groupby(keys)[value].transform(
        lambda s: s.rolling(window, min_periods=1).mean()
    )
    return rolled.reindex(log.index)


def mean_curves(
    log: pd.DataFrame,
    values: Sequence[str] = ("return", "visual_outcome"),
    window: int = 50,
    by: Sequence[str] = ("condition",),
    level: float = LEVEL,
) -> pd.DataFrame:
    """Mean over seeds and t-interval, per episode, of each learner's moving average.

    Tidy: columns ``*by, metric, episode, n_seeds, mean, low, high, window, level``.
    """
    by = list(by)
    q = 0.5 + level / 2
    frames = []
    for value in values:
        smooth = smoothed(log, value, window, keys=list(dict.fromkeys([*by, "learner"])))
        data = log[[*by, "episode"]].assign(smooth=smooth)
        grouped = data.groupby([*by, "episode"]).smooth
        table = grouped.agg(["mean", "std", "count"]).reset_index()
        n = table["count"].to_numpy()
        t = np.where(n > 1, stats.t.ppf(q, np.maximum(n - 1, 1)), np.nan)
        half = t * table["std"].to_numpy() / np.sqrt(n)
        frames.append(
            table.assign(
                metric=value,
                n_seeds=n,
                low=table["mean"] - half,
                high=table["mean"] + half,
                window=window,
                level=level,
            )
        )
    curves = pd.concat(frames, ignore_index=True)
    return curves[[*by, "metric", "episode", "n_seeds", "mean", "low", "high", "window", "level"]]


def first_and_last(
    log: pd.DataFrame,
    values: Sequence[str] = ("return", "visual_outcome"),
    window: int = 50,
    by: Sequence[str] = ("condition",),
) -> pd.DataFrame:
    """Each learner's mean of ``value`` over its first and its last ``window`` episodes.

    Columns ``*by, seed, learner, metric, first, last, change``.
    """
    keys = list(dict.fromkeys([*by, "seed", "learner"]))
    last_episode = log.groupby(keys).episode.transform("max")
    first = log[log.episode <= window].groupby(keys)[list(values)].mean()
    last = log[log.episode > last_episode - window].groupby(keys)[list(values)].mean()
    rows = []
    for value in values:
        part = pd.DataFrame({"first": first[value], "last": last[value]}).reset_index()
        rows.append(part.assign(metric=value, change=part["last"] - part["first"]))
    return pd.concat(rows, ignore_index=True)[[*keys, "metric", "first", "last", "change"]]


def summarise(
    per_learner: pd.DataFrame, by: Sequence[str] = ("condition",), level: float = LEVEL
) -> pd.DataFrame:
    """Per ``by`` and metric: the last-window mean with its t-interval, the first-window
    mean, and the fraction of learners whose last-window mean beats their first."""
    rows = []
    for key, part in per_learner.groupby([*by, "metric"], sort=False):
        mean, low, high = t_interval(part["last"].to_numpy(), level)
        rows.append(
            {
                **dict(zip([*by, "metric"], key, strict=True)),
                "n_seeds": len(part),
                "first_mean": float(part["first"].mean()),
                "last_mean": mean,
                "last_low": low,
                "last_high": high,
                "fraction_improved": float((part["change"] > 0).mean()),
            }
        )
    return pd.DataFrame(rows)


def train_reporting_divergence(
    train: Callable[..., TrainingResult],
    task: BatchedTask,
    cfg: AgentConfig,
    learners: Learners,
    **kwargs,
) -> tuple[TrainingResult | None, pd.DataFrame]:
    """``train(task, cfg, learners, **kwargs)``, dropping and reporting diverged learners.

    Returns the result of the learners that did not diverge (``None`` if all
    did) and one row per diverged learner: ``seed, condition, episode, reason``.
    An initial ``initial_params`` keyword is subset along with the learners.
    """
    keep = list(range(len(learners)))
    diverged = []
    initial = kwargs.pop("initial_params", None)
    while keep:
        subset = learners.subset(keep)
        extra = dict(kwargs)
        if initial is not None:
            extra["initial_params"] = initial[keep]
        try:
            result = train(task, cfg, subset, **extra)
        except (DivergenceError, SingularFisherError) as error:
            diverged.append(
                {
                    "seed": subset.seeds[error.learner],
                    "condition": subset.conditions[error.learner],
                    "episode": error.episode,
                    "reason": error.reason,
                    "error": type(error).__name__,
                }
            )
            del keep[error.learner]
            continue
        return result, pd.DataFrame(diverged, columns=_DIVERGED_COLUMNS)
    return None, pd.DataFrame(diverged, columns=_DIVERGED_COLUMNS)


_DIVERGED_COLUMNS = ["seed", "condition", "episode", "reason", "error"]


def path_frame(task, result: TrainingResult, which: str = "final") -> pd.DataFrame:
    """The noise-free push path of each learner's mean policy, one row per learner and step.

    ``which``: ``'final'`` or ``'initial'`` parameters. Columns ``condition, seed,
    learner, step`` (0 = the nominal start), the state ``theta_deg, alpha_deg,
    length_mm`` and its step rewards ``r_stepV, r_stepH`` (NaN at step 0).
    """
    params = result.params if which == "final" else result.initial_params
    episodes = mean_path(task, result.policy, params)
    states = episodes.states[:, 0]  # (L, H+1, S)
    rewards = episodes.step_rewards[:, 0]  # (L, H, 2)
    n, steps = states.shape[:2]
    nan = torch.full((n, 1, 2), float("nan"), dtype=rewards.dtype)
    rewards = torch.cat([nan, rewards], dim=1)
    learners = result.learners
    index = np.repeat(np.arange(n), steps)
    return pd.DataFrame(
        {
            "condition": [learners.conditions[i] for i in index],
            "seed": [learners.seeds[i] for i in index],
            "learner": index,
            "parameters": which,
            "step": np.tile(np.arange(steps), n),
            "theta_deg": states[..., 0].reshape(-1).numpy(),
            "alpha_deg": states[..., 1].reshape(-1).numpy(),
            "length_mm": states[..., 2].reshape(-1).numpy(),
            "r_stepV": rewards[..., 0].reshape(-1).numpy(),
            "r_stepH": rewards[..., 1].reshape(-1).numpy(),
        }
    )


def policy_diagnostics(task, result: TrainingResult) -> pd.DataFrame:
    """Per learner: parameter norms, and how the final mean policy acts along its own path.

    ``mean_outside_box``: fraction of the ``H`` mean actions along the mean path
    outside the task's action box; ``mean_beyond_2sigma``: fraction more than
    ``2 sigma`` outside it (there over 97.7% of the samples clip to the same
    bound, so the return barely depends on the sample and the score-function
    gradient is noise); ``saturated_units``: for the MLP policy,
    fraction of tanh units with ``|tanh| > SATURATED`` there (NaN for others);
    ``max_abs_mean_deg``: the largest |mean action| there, in degrees.
    """
    policy, params = result.policy, result.params
    states = mean_path(task, policy, params).states[:, 0, :-1]  # (L, H, S): where it acts
    means = policy.mean(params, states)  # (L, H, A)
    outside = (means < task.action_low) | (means > task.action_high)
    margin = 2.0 * policy.sigma
    beyond = (means < task.action_low - margin) | (means > task.action_high + margin)
    saturated = torch.full((params.shape[0],), float("nan"), dtype=params.dtype)
    if isinstance(policy, MLPGaussianPolicy):
        w1, b1, _, _ = policy.unpack(params)
        z = normalise(states, policy.state_low, policy.state_high)
        hidden = torch.tanh(z @ w1.transpose(1, 2) + b1.unsqueeze(1))
        saturated = (hidden.abs() > SATURATED).to(params.dtype).mean(dim=(1, 2))
    learners = result.learners
    return pd.DataFrame(
        {
            "condition": list(learners.conditions),
            "seed": list(learners.seeds),
            "learner": np.arange(len(learners)),
            "initial_param_norm": torch.linalg.vector_norm(result.initial_params, dim=1).numpy(),
            "final_param_norm": torch.linalg.vector_norm(params, dim=1).numpy(),
            "mean_outside_box": outside.any(-1).to(params.dtype).mean(-1).numpy(),
            "mean_beyond_2sigma": beyond.any(-1).to(params.dtype).mean(-1).numpy(),
            "saturated_units": saturated.numpy(),
            "max_abs_mean_deg": torch.rad2deg(means.abs().amax(dim=(1, 2))).numpy(),
        }
    )
