"""PPO's hyper-parameter search: a Hydra app, one job per configuration.

Each job trains PPO on the seeds ``ppo.search_seeds`` (kept apart from the comparison's
``0 .. ppo.n_seeds - 1``) under both reward conditions, on the composed config (the
primary reading by default), and scores the configuration by its task outcome::

    python -m pushpath.baselines.ppo_search -m \\
        ppo.learning_rate=3e-4,1e-3,3e-3,1e-2 ppo.rollout_episodes=10,20 \\
        hydra/launcher=joblib hydra.launcher.n_jobs=2     # or hydra/launcher=slurm

The grid (8 configurations, the one behind ``conf/ppo/default.yaml``): the learning
rate, PPO's step size, whose default 3e-4 comes from benchmarks of a million steps, not
50-100 updates (from 3e-4 up by half decades until the score drops: 1e-2 scored below
3e-3); the rollout size, which trades the number of
updates (100 or 50, the issue's floor) against the gradient noise of each. ``n_epochs``
and ``ent_coef`` stay SB3's (10, 0): 10 epochs on 240 steps already reuse each rollout
hard, and the policy's std is learned (exploration needs no bonus to start). A job
(6 learners: 3 seeds x 2 conditions) took about 50-100 s on one core when each learner
was its own SB3 model, as when the committed table was made; its learners now train as
one batch per condition (:mod:`.ppo_batched`).

Score (:func:`search_score`): per learner, its evaluations' ``visual_outcome``
normalised between its episode-0 evaluation (0) and the CEM optimum of the visual
outcome (1; :func:`~pushpath.metrics.optimum.visual_outcome_optimum`, deg),
averaged over the evaluation schedule (the area under the normalised task-outcome
curve); the score is the mean over seeds and conditions. Every job writes into its
folder (Hydra's job dir, under ``runs/ppo_search/``):

- ``search_score.json``: the job's overrides, the ``ppo`` values, ``score``,
  ``optimum_visual_outcome`` (deg), ``seconds``;
- ``search_evaluations.csv``: the learners' evaluations (with ``normalised``).

:func:`collect` reads multirun folders into one table (one row per job)::

    python -c "from pushpath.baselines.ppo_search import collect; \\
        collect('runs/ppo_search/sweep/<time>').to_csv('ppo_search_table.csv', index=False)"
"""

from __future__ import annotations

import dataclasses
import json
import time
from pathlib import Path

import hydra
import pandas as pd
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from ..config import CONF_DIR, ConfigFamily, PushPathConfig, to_validated
from ..config.store import register
from ..files import write_csv_atomic, write_json_atomic
from ..metrics import learned
from ..metrics.optimum import visual_outcome_optimum
from ..surrogate import RBFNPushTask, configured_simulator
from ..vocabulary import CONDITIONS
from .ppo_batched import run_ppo_learners

SCORE_NAME = "search_score.json"
EVALUATIONS_NAME = "search_evaluations.csv"

register()  # the structured schemas must be in Hydra's ConfigStore before @hydra.main composes


def normalised_outcomes(evaluations: pd.DataFrame, optimum: float) -> pd.Series:
    """Each evaluation's ``visual_outcome`` as a fraction of its learner's way from its
    episode-0 evaluation to ``optimum`` (deg): the primary criterion's normalisation
    (:func:`pushpath.metrics.learned.normalised_outcomes`), in the evaluations' row order."""
    frame = learned.normalised_outcomes(evaluations.reset_index(names="row"), optimum)
    return frame.set_index("row")["normalised"].sort_index().rename_axis(evaluations.index.name)


def search_score(evaluations: pd.DataFrame, optimum: float) -> float:
    """Mean over learners of the mean normalised outcome over the evaluation schedule."""
    normalised = evaluations.assign(normalised=normalised_outcomes(evaluations, optimum))
    return float(normalised.groupby(["condition", "seed"]).normalised.mean().mean())


def score_configuration(cfg: PushPathConfig, overrides: list[str], n_jobs: int = 1) -> dict:
    """Train ``cfg.ppo.search_seeds`` under both conditions and score them (module doc).

    Returns the score file's content and, under ``"evaluations"``, the evaluations.
    """
    family = ConfigFamily(overrides)
    rewards = {name: family.variant(reward=name).reward for name in CONDITIONS}
    task = RBFNPushTask.from_config(configured_simulator(cfg), cfg)
    optimum = visual_outcome_optimum(task, cfg.metrics).visual_outcome
    start = time.perf_counter()
    run = run_ppo_learners(
        task, rewards, cfg.agent.gamma, cfg.ppo, cfg.metrics, cfg.ppo.search_seeds, n_jobs
    )
    seconds = time.perf_counter() - start
    evaluations = run.evaluations.assign(normalised=normalised_outcomes(run.evaluations, optimum))
    return {
        "overrides": list(overrides),
        "ppo": dataclasses.asdict(cfg.ppo),
        "score": search_score(run.evaluations, optimum),
        "optimum_visual_outcome": optimum,
        "seconds": round(seconds, 3),
        "evaluations": evaluations,
    }


def run(cfg: DictConfig, output_dir: Path | None = None) -> Path:
    """One search job: score the composed config, write its files; returns the score file."""
    validated = to_validated(cfg)
    folder = Path(output_dir or HydraConfig.get().runtime.output_dir)
    overrides = list(HydraConfig.get().overrides.task) if HydraConfig.initialized() else []
    result = score_configuration(validated, overrides)
    write_csv_atomic(folder / EVALUATIONS_NAME, result.pop("evaluations"))
    return write_json_atomic(folder / SCORE_NAME, result)


def collect(*sweep_dirs: Path) -> pd.DataFrame:
    """One row per job of the multirun folders: the ``ppo`` values searched over (those
    that vary), ``score``, ``seconds``, the job's ``overrides``; best score first."""
    rows = []
    paths = [path for folder in sweep_dirs for path in sorted(Path(folder).glob(f"*/{SCORE_NAME}"))]
    for path in paths:
        result = json.loads(path.read_text())
        rows.append(
            {
                **{f"ppo.{k}": v for k, v in result["ppo"].items() if k != "search_seeds"},
                "score": result["score"],
                "seconds": result["seconds"],
                "overrides": " ".join(result["overrides"]),
            }
        )
    table = pd.DataFrame(rows)
    if table.empty:
        raise FileNotFoundError(f"no {SCORE_NAME} under {', '.join(map(str, sweep_dirs))}")
    settings = [c for c in table.columns if c.startswith("ppo.")]
    varied = [c for c in settings if table[c].nunique() > 1]
    table = table.drop(columns=[c for c in settings if c not in varied])
    return table.sort_values("score", ascending=False, ignore_index=True)


@hydra.main(config_path=str(CONF_DIR), config_name="ppo_search", version_base="1.3")
def main(cfg: DictConfig) -> None:
    path = run(cfg)
    print(f"pushpath ppo_search: wrote {path}")


if __name__ == "__main__":
    from ..config.paths import mark_launcher

    mark_launcher()
    main()
