"""The study's comparison, end to end on the learned simulator (notebook 06).

Trains the four conditions (REINFORCE and eNAC, visual-only and visual-haptic;
each agent's two conditions in one batch), finds each condition's offline
optimum (CEM), normalises the returns between each learner's initial policy
and that optimum, and measures "episodes before learned". PPO on the same
simulator is the modern baseline.
"""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from .agents import Learners, TrainingResult, train_enac, train_reinforce
from .config import ConfigError, load_config, overrides_for_agent, overrides_for_reward
from .metrics.learned import reference_returns
from .metrics.optimum import Optimum, cem_optimum, single_thread
from .surrogate import RBFNPushTask, Surrogate

AGENTS = ("reinforce", "nac")
CONDITIONS = ("visual", "visual_haptic")


@dataclass
class Comparison:
    """Everything the comparison measured."""

    results: dict[str, TrainingResult]
    """Agent name -> its batched training result (both conditions, all seeds)."""
    optima: dict[str, Optimum]
    """Condition -> CEM optimum on the simulator."""
    log: pd.DataFrame
    """Tidy learning log of all agents (one row per agent, condition, seed, episode)."""
    references: pd.DataFrame
    """R_init, R_opt per learner (columns agent, condition, seed, r_init, r_opt, ...)."""
    tasks: dict[str, RBFNPushTask]


def condition_configs(overrides: list[str]) -> dict[str, object]:
    """The reward config of each condition under the user's overrides (overrides_for_reward)."""
    return {name: load_config(overrides_for_reward(overrides, name)).reward for name in CONDITIONS}


def agent_config(overrides: list[str], agent: str):
    """The composed config of ``agent`` under the user's overrides (see overrides_for_agent)."""
    return load_config(overrides_for_agent(overrides, agent))


def run_comparison(
    overrides: list[str], surrogate: Surrogate, progress: bool = False
) -> Comparison:
    """Train both agents under both conditions, find the optima, compute R_init and R_opt."""
    with single_thread():  # small tensors: a second thread only adds contention
        return _run_comparison(overrides, surrogate, progress)


def _run_comparison(overrides: list[str], surrogate: Surrogate, progress: bool) -> Comparison:
    rewards = condition_configs(overrides)
    agents = {agent: agent_config(overrides, agent).agent for agent in AGENTS}
    for key in ("gamma", "horizon"):
        values = {agent: getattr(cfg, key) for agent, cfg in agents.items()}
        if len(set(values.values())) > 1:
            raise ConfigError(
                f"the comparison normalises both agents against one optimum of one "
                f"return, but agent.{key} differs: {values}; set them equal"
            )
    results, tasks, references, logs = {}, {}, [], []
    optima: dict[str, Optimum] = {}
    for agent in AGENTS:
        cfg = agent_config(overrides, agent)
        task = RBFNPushTask.from_config(surrogate, cfg)
        tasks[agent] = task
        if not optima:
            for name, reward in rewards.items():
                optima[name] = cem_optimum(
                    task, reward.k, cfg.agent.gamma, reward.end_factor, cfg.metrics
                )
        learners = Learners.grid([cfg.seed + i for i in range(cfg.n_seeds)], list(rewards.values()))
        trainer = train_reinforce if agent == "reinforce" else train_enac
        result = trainer(task, cfg.agent, learners, progress=progress)
        results[agent] = result
        logs.append(result.log)
        references.append(reference_returns(result, task, optima, cfg.agent.gamma, cfg.metrics))
    return Comparison(
        results,
        optima,
        pd.concat(logs, ignore_index=True),
        pd.concat(references, ignore_index=True),
        tasks,
    )


def _ppo_job(overrides: list[str], surrogate: Surrogate, condition: str, seed: int):
    from .baselines.ppo import train_ppo

    cfg = agent_config(overrides, "nac")  # the study's gamma (0.8) and H (12), as the agents'
    task = RBFNPushTask.from_config(surrogate, cfg)
    reward = condition_configs(overrides)[condition]
    return train_ppo(
        task,
        reward,
        cfg.agent.gamma,
        cfg.ppo,
        [seed],
        cfg.metrics.eval_episodes,
        cfg.metrics.eval_seed,
    )


def run_ppo(
    overrides: list[str], surrogate: Surrogate, optima: dict[str, Optimum], n_jobs: int = 0
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """PPO learners (``ppo.n_seeds`` per condition), one process per job (joblib).

    Returns the tidy log and the references (R_init of each initial PPO policy, R_opt
    of the condition's CEM optimum). Each learner is seeded: the same numbers for
    any ``n_jobs`` (0: one per core).
    """
    from joblib import Parallel, delayed

    cfg = load_config(overrides)
    jobs = [(condition, cfg.seed + i) for condition in CONDITIONS for i in range(cfg.ppo.n_seeds)]
    runs = Parallel(n_jobs=n_jobs or -1)(
        delayed(_ppo_job)(overrides, surrogate, condition, seed) for condition, seed in jobs
    )
    log = pd.concat([run.log for run in runs], ignore_index=True)
    references = pd.concat([run.initial_returns for run in runs], ignore_index=True)
    references["r_opt"] = references.condition.map(
        {name: optimum.nominal_return for name, optimum in optima.items()}
    )
    return log, references
