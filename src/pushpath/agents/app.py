"""The training app: ``n_seeds`` learners of one agent under one reward condition.

A Hydra app over the repo's ``conf/``, so overrides and multirun sweeps work::

    python -m pushpath.agents.app agent=nac reward=visual_haptic n_seeds=30
    python -m pushpath.agents.app -m agent=reinforce,nac reward=visual,visual_haptic \\
        hydra/launcher=joblib            # or hydra/launcher=submitit_local

Learner ``i`` uses seed ``cfg.seed + i``. Each run (each sweep job) writes to
its folder (``train.output_dir`` when set, else Hydra's run or sweep job dir):

- ``learning_log.csv``: the tidy log, one row per seed and episode
  (:data:`pushpath.agents.LOG_COLUMNS`);
- ``final_params.csv``: each learner's initial and final policy parameters,
  one row per learner and parameter index;
- ``run.json``: agent, reward condition, seeds, task, episodes, seconds, and
  the sha256 of the composed config;
- ``config.yaml`` and ``overrides.yaml``: the composed config and the overrides of the job.

The last three are written only after the log: a failed run leaves no provenance
claiming a log it did not write.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import hydra
import pandas as pd
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from ..config import CONF_DIR, ConfigError, PushPathConfig, config_hash, to_validated
from ..config.store import register
from ..files import write_csv_atomic, write_json_atomic, write_text_atomic
from ..surrogate.model import SurrogateFileError
from ..tasks import BatchedTask
from ..tasks.lqr import LinearQuadraticTask
from .learners import DivergenceError, Learners, TrainingResult, save_log
from .registry import agent_spec

LOG_NAME = "learning_log.csv"
PARAMS_NAME = "final_params.csv"
SUMMARY_NAME = "run.json"
CONFIG_NAME = "config.yaml"
OVERRIDES_NAME = "overrides.yaml"

register()  # the structured schemas must be in Hydra's ConfigStore before @hydra.main composes


def make_task(cfg: PushPathConfig) -> BatchedTask:
    """The task the learners train on, from ``cfg.task``: the RBFN simulator or the LQR."""
    if cfg.task.name == "lqr":
        return LinearQuadraticTask.default(
            horizon=cfg.agent.horizon, initial_std=cfg.task.initial_std
        )
    if cfg.task.name == "rbfn":
        from ..surrogate import RBFNPushTask, configured_simulator

        return RBFNPushTask.from_config(configured_simulator(cfg), cfg)
    raise ConfigError(f"task.name={cfg.task.name!r}: known tasks are 'rbfn' and 'lqr'")


def train(
    cfg: PushPathConfig, task: BatchedTask | None = None, progress: bool = False
) -> TrainingResult:
    """Train ``cfg.n_seeds`` learners of ``cfg.agent`` under ``cfg.reward``, batched."""
    task = task if task is not None else make_task(cfg)
    seeds = [cfg.seed + i for i in range(cfg.n_seeds)]
    learners = Learners.grid(seeds, [cfg.reward])
    return agent_spec(cfg.agent.name).train(task, cfg.agent, learners, progress)


def output_dir_of(cfg: PushPathConfig) -> Path:
    if cfg.train.output_dir:
        return Path(cfg.train.output_dir)
    if HydraConfig.initialized():
        return Path(HydraConfig.get().runtime.output_dir)
    raise ConfigError("no output folder: set train.output_dir or run under Hydra")


def params_frame(result: TrainingResult) -> pd.DataFrame:
    """Initial and final parameters, one row per learner and parameter index."""
    n, n_params = result.params.shape
    learners = result.learners
    index = [(i, p) for i in range(n) for p in range(n_params)]
    return pd.DataFrame(
        {
            "agent": result.agent,
            "condition": [learners.conditions[i] for i, _ in index],
            "seed": [learners.seeds[i] for i, _ in index],
            "learner": [i for i, _ in index],
            "param": [p for _, p in index],
            "initial": result.initial_params.reshape(-1).numpy(),
            "final": result.params.reshape(-1).numpy(),
        }
    )


def run(cfg: DictConfig, output_dir: Path | None = None) -> Path:
    """Validate the composed config, train, write the log; returns the log's path."""
    validated = to_validated(cfg)
    folder = Path(output_dir) if output_dir is not None else output_dir_of(validated)
    progress = validated.train.progress and sys.stderr.isatty()
    task = make_task(validated)
    start = time.perf_counter()
    result = train(validated, task, progress=progress)
    seconds = time.perf_counter() - start
    path = save_log(result.log, folder / LOG_NAME)
    write_csv_atomic(folder / PARAMS_NAME, params_frame(result))
    write_json_atomic(
        folder / SUMMARY_NAME,
        {
            "agent": validated.agent.name,
            "reward": validated.reward.name,
            "seeds": list(result.learners.seeds),
            "task": type(task).__name__,
            "episodes": validated.agent.max_episodes,
            "seconds": round(seconds, 3),
            "config_sha256": config_hash(cfg),
        },
    )
    write_text_atomic(folder / CONFIG_NAME, OmegaConf.to_yaml(cfg))
    write_text_atomic(folder / OVERRIDES_NAME, OmegaConf.to_yaml(_job_overrides()))
    return path


def _job_overrides() -> list[str]:
    if HydraConfig.initialized():
        return list(HydraConfig.get().overrides.task)
    return []


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base="1.3")
def main(cfg: DictConfig) -> None:
    from ..density.dataset import DatasetError  # only a gp/thin_plate simulator reads it

    try:
        path = run(cfg)
    except (
        ConfigError,
        FileNotFoundError,
        SurrogateFileError,
        DatasetError,
        DivergenceError,
    ) as error:
        # a damaged or missing simulator or data set, a diverging learner: one line, no traceback,
        # and no run folder left behind with nothing in it
        if HydraConfig.initialized():
            folder = Path(HydraConfig.get().runtime.output_dir)
            for empty in (folder, folder.parent):  # the run's folder, then its agent_reward one
                if empty.is_dir() and not any(empty.iterdir()):
                    empty.rmdir()
        raise SystemExit(f"pushpath train: {error}") from None
    print(f"pushpath train: wrote {path}")


if __name__ == "__main__":
    from ..config.paths import mark_launcher

    mark_launcher()
    main()
