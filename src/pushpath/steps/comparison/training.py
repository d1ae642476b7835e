"""Notebook 06's learners: every study agent (one cell each) and the baselines, trained and
measured on the simulator."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import pandas as pd
from joblib import delayed

from ...agents.registry import agent_spec
from ...baselines.blackbox import train_cmaes
from ...baselines.ppo_batched import ppo_jobs, ppo_run
from ...config import ConfigError, ConfigFamily
from ...jobs import Call, start_jobs
from ...metrics.optimum import Optimum
from ...readings import sweep_axes
from ...readings.cell import Cell, measure, run_cell
from ...surrogate import RBFNPushTask, Simulator
from ...vocabulary import CONDITIONS, STUDY_AGENTS
from .labels import labelled


def agent_families(family: ConfigFamily, agents: Sequence[str]) -> dict[str, ConfigFamily]:
    """Each agent's config family (the user's overrides, that agent); a ConfigError unless
    the agents share gamma and H (one return, one optimum)."""
    for agent in agents:
        agent_spec(agent)  # an unknown agent: a ConfigError naming the known ones
    families = {a: ConfigFamily(family.variant_overrides({"agent": a})) for a in agents}
    for key in ("gamma", "horizon"):
        values = {a: getattr(f.cfg.agent, key) for a, f in families.items()}
        if len(set(values.values())) > 1:
            raise ConfigError(
                f"the comparison measures every agent against one optimum of one return, "
                f"but agent.{key} differs: {values}; set them equal"
            )
    return families


@dataclass
class Trained:
    """Every learner of the comparison, measured."""

    cells: dict[str, Cell]
    """The study's agents: agent -> its cell (training result, evaluations, criteria)."""
    learned: pd.DataFrame
    """Both criteria per learner of every agent and baseline (column ``criterion``)."""
    log: pd.DataFrame
    """The tidy learning log of every agent and baseline."""
    references: pd.DataFrame
    evaluations: pd.DataFrame
    visual_optimum: Optimum
    return_optima: dict[str, Optimum]
    alongside: dict[str, Any] = field(default_factory=dict)
    """The results of :func:`train_all`'s ``alongside`` jobs, by name."""


def train_all(
    family: ConfigFamily,
    surrogate: Simulator,
    agents: Sequence[str] = STUDY_AGENTS,
    n_jobs: int = 0,
    alongside: Mapping[str, Call] | None = None,
) -> Trained:
    """Train the agents (one cell each, sharing the optima) and the two baselines.

    The baselines run in ``n_jobs`` worker processes (:func:`~pushpath.jobs.start_jobs`)
    while this process trains the agents (``n_jobs`` 1: in this process, after them);
    ``alongside``: more jobs by name, after the baselines (their results:
    :attr:`Trained.alongside`).
    """
    families = agent_families(family, agents)
    cfg = next(iter(families.values())).cfg
    task = RBFNPushTask.from_config(surrogate, cfg)
    rewards = {name: family.variant(reward=name).reward for name in CONDITIONS}
    gamma, seeds = cfg.agent.gamma, [cfg.seed + i for i in range(cfg.n_seeds)]
    ppo_seeds = [cfg.seed + i for i in range(cfg.ppo.n_seeds)]
    jobs = {
        f"ppo {c}": job
        for c, job in ppo_jobs(task, rewards, gamma, cfg.ppo, cfg.metrics, ppo_seeds).items()
    }
    jobs["cmaes"] = delayed(train_cmaes)(task, rewards, gamma, cfg.blackbox, cfg.metrics, seeds)
    extra = dict(alongside or {})
    if clash := set(extra) & set(jobs):
        raise ValueError(f"alongside jobs named as the baselines' jobs: {sorted(clash)}")
    jobs.update(extra)
    # the baselines run in worker processes from here on, while this process trains the rest
    with start_jobs(jobs, n_jobs) as background:  # an error here ends them too
        cells, optima = {}, None
        for agent, agent_family in families.items():
            cells[agent] = cell = run_cell(agent_family, surrogate, optima, keep=True)
            optima = (cell.visual_optimum, cell.return_optima)
        done = background()
    ppo, cmaes = ppo_run(done[f"ppo {c}"] for c in rewards), done["cmaes"]
    visual, return_optima = optima
    r_opt = {name: optimum.nominal_return for name, optimum in return_optima.items()}
    baselines = []
    for run in (ppo, cmaes):
        references = run.references.assign(r_opt=run.references.condition.map(r_opt))
        baselines.append((run.log, run.evaluations, references))
    learned = [c.learned.drop(columns=["arm", *sweep_axes()]) for c in cells.values()]
    learned += [measure(log, ev, refs, visual, cfg.metrics) for log, ev, refs in baselines]
    logs = [c.result.log for c in cells.values() if c.result is not None]
    return Trained(
        cells=cells,
        learned=labelled(pd.concat(learned, ignore_index=True)),
        log=pd.concat([*logs, *(log for log, _, _ in baselines)], ignore_index=True),
        references=pd.concat(
            [*(c.references for c in cells.values()), *(r for _, _, r in baselines)],
            ignore_index=True,
        ),
        evaluations=pd.concat(
            [*(c.evaluations for c in cells.values()), *(e for _, e, _ in baselines)],
            ignore_index=True,
        ),
        visual_optimum=visual,
        return_optima=return_optima,
        alongside={name: done[name] for name in extra},
    )
