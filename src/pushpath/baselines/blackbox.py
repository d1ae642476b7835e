"""A black-box baseline: CMA-ES over the open-loop sequence of H push directions.

A user who wants a good push and no policy would search the H = 12 directions
``(theta, alpha)`` (24 numbers) directly. One CMA-ES (``cma``'s
:class:`cma.CMAEvolutionStrategy`) per reward condition and seed searches
``z`` in ``[-1, 1]^(H A)`` (cma's ``bounds`` option with its default
``BoundTransform``: every candidate it hands out lies in the box), mapped
linearly onto the task's action box,

    U(z) = low + (z + 1) / 2 (high - low)        (H, A), rad on the push tasks,

from ``x0 = 0`` (the straight push, as eNAC's initial ``W = 0``) with step size
``blackbox.sigma0`` and cma's default population (``blackbox.popsize = 0``).

Episodes. Every candidate is one training episode, as an agent's: applied open
loop from a noisy start ``task.reset(noise)`` (standard-normal noise from the
learner's own ``torch.Generator``, seeded with its seed) and scored by the
study's return in the reward's unit (:meth:`~pushpath.tasks.StudyReturn.of_reward`);
cma minimises ``-return``. Every candidate counts against ``max_episodes``.
The last generation may be partial: its first ``max_episodes mod popsize``
candidates are run and logged but NOT told (cma adapts on whole generations),
so the final distribution is the last whole generation's. cma's own stopping
rules are not consulted: the budget alone ends a run, as for the agents.
cma uses only the ranks of the returns, so a positive rescaling of the return
(``visual_unit`` rad vs deg on the visual condition) leaves the search unchanged
(tested); on the visual-haptic condition the unit changes the weight of the
haptic term, and so the optimum.

Independence. Each learner's cma samples with its own ``numpy.random.Generator``
(seeded with the learner's seed, passed as cma's ``randn`` option, with cma's
``seed`` option ``nan`` so it never seeds or reads numpy's global RNG): a
learner's numbers do not depend on which other learners run (tested). All
candidates of all learners of a generation run as one batched task call.

Outputs (:class:`BlackboxRun`):

- ``log``: the agents' tidy format (:data:`pushpath.agents.LOG_COLUMNS`,
  ``agent = 'cmaes'``), one row per candidate episode: ``update`` the 1-based
  generation, ``baseline`` NaN, ``param_norm`` the norm of the distribution mean
  (normalised coordinates, cma's in-bounds ``xfavorite``) the candidate was
  sampled from, ``mean_action_<i>`` that mean's first action (rad);
- ``references``: R_init per learner, the analogue of an agent's initial stochastic
  policy (:func:`initial_distribution_return`);
- ``final_actions``: each learner's final distribution mean as a sequence ``(L, H, A)``
  (rad), learners in the log's order (e.g. to replay in physics);
- ``evaluations``: the shared frame (``agent, condition, seed, episode,
  visual_outcome``): after every ``metrics.eval_every`` training episodes and at 0,
  ``r_stepV(x_H)`` (deg) of the noise-free distribution mean from the nominal start;
  at episode ``e`` the mean in force is the one after the last generation told
  within the first ``e`` episodes (``floor(e / popsize)`` generations).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import cma
import numpy as np
import pandas as pd
import torch

from ..agents import LOG_COLUMNS
from ..agents.evaluation import EVALUATION_COLUMNS, evaluation_episodes
from ..metrics.optimum import open_loop_rollout, single_thread
from ..progress import Bar
from ..tasks import DTYPE, BatchedTask, StudyReturn

AGENT = "cmaes"


@dataclass
class BlackboxRun:
    """The CMA-ES learners' tidy log, their R_init and their noise-free evaluations."""

    log: pd.DataFrame  # LOG_COLUMNS, agent = 'cmaes'
    references: pd.DataFrame  # agent, condition, seed, r_init
    evaluations: pd.DataFrame  # EVALUATION_COLUMNS
    final_actions: torch.Tensor  # (L, H, A) each learner's final distribution mean, rad


def sequence_actions(task: BatchedTask, points: np.ndarray) -> torch.Tensor:
    """Action sequences ``(N, H, A)`` (the task's unit) of normalised points ``(N, H*A)``.

    ``[-1, 1]`` maps linearly onto ``[action_low, action_high]`` per action entry;
    row-major: entry ``t * A + a`` of a point is action ``a`` of step ``t``.
    """
    low, high = task.action_low.to(DTYPE), task.action_high.to(DTYPE)
    z = torch.as_tensor(np.asarray(points), dtype=DTYPE)
    return low + (z.reshape(-1, task.horizon, task.action_dim) + 1.0) * 0.5 * (high - low)


def make_strategy(task: BatchedTask, blackbox_cfg: Any, seed: int) -> cma.CMAEvolutionStrategy:
    """A CMA-ES at ``x0 = 0`` in ``[-1, 1]^(H A)`` sampling from its own generator (``seed``)."""
    rng = np.random.default_rng(seed)
    options = {
        "bounds": [-1.0, 1.0],
        "randn": lambda *shape: rng.standard_normal(shape),
        "seed": np.nan,  # cma: "do nothing" to numpy's global RNG
        "verbose": -9,
        "verb_disp": 0,
        "verb_log": 0,  # no outcmaes/ files
    }
    if blackbox_cfg.popsize:
        options["popsize"] = blackbox_cfg.popsize
    x0 = np.zeros(task.horizon * task.action_dim)
    return cma.CMAEvolutionStrategy(x0, blackbox_cfg.sigma0, options)


def distribution_mean(strategy: cma.CMAEvolutionStrategy) -> np.ndarray:
    """The distribution mean ``(H*A,)`` in the box (cma's ``xfavorite``: the mean, repaired)."""
    return np.asarray(strategy.result.xfavorite, dtype=float)


def reward_conditions(rewards: Mapping[str, Any] | Sequence[Any]) -> list[tuple[str, Any]]:
    """``(condition name, reward config)`` pairs of a dict by name or a list of reward configs."""
    if isinstance(rewards, Mapping):
        return list(rewards.items())
    return [(reward.name, reward) for reward in rewards]


def initial_distribution_return(
    task: BatchedTask, study_return: StudyReturn, blackbox_cfg: Any, episodes: int, seed: int
) -> float:
    """Monte Carlo mean return of CMA-ES's initial search distribution (R_init).

    ``episodes`` candidates sampled from the initial distribution (``x0 = 0``,
    ``sigma0``, cma's bound transform, its generator seeded with ``seed``), each
    from a start with the task's initial-state noise (``seed``'s torch generator):
    the analogue of an agent's initial stochastic policy. One value for every
    learner of a condition (they all start from the same distribution). With
    ``seed`` equal to a learner's seed, its first ``popsize`` samples are that
    learner's first generation (same streams): shared draws, not a bias.
    """
    points = np.asarray(make_strategy(task, blackbox_cfg, seed).ask(episodes))
    generator = torch.Generator().manual_seed(seed)
    noise = torch.randn(episodes, task.state_dim, generator=generator, dtype=DTYPE)
    _, step_rewards = open_loop_rollout(task, sequence_actions(task, points), noise)
    return float(study_return.total(step_rewards).mean())


@torch.inference_mode()  # nothing here is differentiated: skip autograd's bookkeeping
def train_cmaes(
    task: BatchedTask,
    rewards: Mapping[str, Any] | Sequence[Any],
    gamma: float,
    blackbox_cfg: Any,
    metrics_cfg: Any,
    seeds: Sequence[int],
) -> BlackboxRun:
    """One CMA-ES per reward condition and seed, ``blackbox_cfg.max_episodes`` episodes each.

    ``rewards``: reward configs (:class:`~pushpath.config.RewardConfig`), a dict by
    condition name or a list (named by ``reward.name``); ``gamma``: the study's
    discount inside the return (``agent.gamma``); ``blackbox_cfg``: a
    :class:`~pushpath.config.comparison.BlackboxConfig`; ``metrics_cfg``: a
    :class:`~pushpath.config.MetricsConfig` (``eval_every``, ``eval_episodes``,
    ``eval_seed``); learner ``(condition, seeds[i])`` samples with seed ``seeds[i]``
    (the conditions are paired: same seeds, same noise). See the module docstring.
    """
    conditions = reward_conditions(rewards)
    learners = [(name, reward, int(seed)) for name, reward in conditions for seed in seeds]
    study_returns = {name: StudyReturn.of_reward(reward, gamma) for name, reward in conditions}
    with single_thread():
        history, chunks, popsize = _search(task, learners, study_returns, blackbox_cfg)
        evaluations = _evaluations(task, learners, history, popsize, blackbox_cfg, metrics_cfg)
        r_init = {
            name: initial_distribution_return(
                task, study_return, blackbox_cfg, metrics_cfg.eval_episodes, metrics_cfg.eval_seed
            )
            for name, study_return in study_returns.items()
        }
    references = pd.DataFrame(
        [
            {"agent": AGENT, "condition": name, "seed": seed, "r_init": r_init[name]}
            for name, _, seed in learners
        ]
    )
    final_actions = sequence_actions(task, history[-1])
    return BlackboxRun(_log(task, learners, chunks), references, evaluations, final_actions)


def _search(task, learners, study_returns, blackbox_cfg):
    """Run every learner's CMA-ES to the budget, one batched task call per generation.

    Returns the distribution means after 0, 1, .. told generations ``(G+1, L, D)``,
    one dict of arrays per generation (its episodes' outcomes, ``(L, n)``) and the
    population size.
    """
    budget, h, a, s = blackbox_cfg.max_episodes, task.horizon, task.action_dim, task.state_dim
    strategies = [make_strategy(task, blackbox_cfg, seed) for _, _, seed in learners]
    generators = [torch.Generator().manual_seed(seed) for _, _, seed in learners]
    per_learner = [study_returns[name] for name, _, _ in learners]
    popsize = strategies[0].popsize
    means = [np.stack([distribution_mean(es) for es in strategies])]
    chunks, done, generation = [], 0, 0
    with Bar(budget, f"CMA-ES ({len(learners)} learners)", "episodes", show=False) as bar:
        while done < budget:
            generation += 1
            n = min(popsize, budget - done)  # a partial last generation: run, log, do not tell
            asked = [es.ask() for es in strategies]
            points = np.stack([np.asarray(x[:n]) for x in asked])  # (L, n, D)
            noise = torch.stack(
                [torch.randn(popsize, s, generator=g, dtype=DTYPE)[:n] for g in generators]
            )
            _, step_rewards = open_loop_rollout(
                task, sequence_actions(task, points.reshape(-1, h * a)), noise.reshape(-1, s)
            )
            step_rewards = step_rewards.reshape(len(learners), n, h, 2)
            returns = torch.stack(
                [r.total(x) for r, x in zip(per_learner, step_rewards, strict=True)]
            )
            haptic = torch.stack(
                [r.terms(x).haptic for r, x in zip(per_learner, step_rewards, strict=True)]
            )
            chunks.append(
                {
                    "update": np.full(n, generation),
                    "episode": done + np.arange(1, n + 1),
                    "return": returns.numpy(),
                    "visual_outcome": step_rewards[:, :, -1, 0].numpy(),
                    "haptic_outcome": step_rewards[:, :, -1, 1].numpy(),
                    "haptic_term": haptic.numpy(),
                    "mean": means[-1],  # (L, D): the distribution the candidates came from
                }
            )
            if n == popsize:
                for es, x, r in zip(strategies, asked, returns, strict=True):
                    es.tell(x, (-r).tolist())
                means.append(np.stack([distribution_mean(es) for es in strategies]))
            done += n
            bar.update(n)
    return np.stack(means), chunks, popsize


def _log(task, learners, chunks) -> pd.DataFrame:
    """The tidy log (LOG_COLUMNS with ``mean_action_<i>`` expanded), learner-major."""
    frames = []
    for index, (name, _, seed) in enumerate(learners):
        columns: dict[str, Any] = {"agent": AGENT, "condition": name, "seed": seed}
        columns["learner"] = index
        for key in ("episode", "update"):
            columns[key] = np.concatenate([c[key] for c in chunks])
        for key in ("return", "visual_outcome", "haptic_outcome", "haptic_term"):
            columns[key] = np.concatenate([c[key][index] for c in chunks])
        columns["baseline"] = np.nan
        mean = np.concatenate(
            [np.repeat(c["mean"][index][None], len(c["update"]), 0) for c in chunks]
        )
        columns["param_norm"] = np.linalg.norm(mean, axis=1)
        first_action = sequence_actions(task, mean)[:, 0].numpy()
        for i in range(task.action_dim):
            columns[f"mean_action_{i}"] = first_action[:, i]
        frames.append(pd.DataFrame(columns))
    log = pd.concat(frames, ignore_index=True)
    order = [c for c in LOG_COLUMNS if c != "mean_action_<i>"]
    return log[order + [f"mean_action_{i}" for i in range(task.action_dim)]]


def _evaluations(task, learners, history, popsize, blackbox_cfg, metrics_cfg) -> pd.DataFrame:
    """``r_stepV(x_H)`` of the noise-free mean in force at episodes 0, eval_every, .., budget."""
    schedule = np.asarray(evaluation_episodes(metrics_cfg.eval_every, blackbox_cfg.max_episodes))
    told = np.minimum(schedule // popsize, len(history) - 1)
    points = history[told].transpose(1, 0, 2)  # (L, J, D)
    _, step_rewards = open_loop_rollout(
        task, sequence_actions(task, points.reshape(-1, points.shape[-1]))
    )
    outcome = step_rewards[:, -1, 0].reshape(len(learners), len(schedule)).numpy()
    return pd.DataFrame(
        [
            {
                "agent": AGENT,
                "condition": name,
                "seed": seed,
                "episode": int(e),
                "visual_outcome": v,
            }
            for (name, _, seed), row in zip(learners, outcome, strict=True)
            for e, v in zip(schedule, row, strict=True)
        ],
        columns=EVALUATION_COLUMNS,
    )
