"""The sweeps' Hydra app: one job is one entry of a round's plan file.

``pushpath sensitivity`` writes each round's ``plan.json`` (the settings, the user's
pushpath overrides, the jobs) and runs the round as a multirun over the entries, on any
launcher::

    python -m pushpath.sensitivity.app -m plan=runs/sensitivity/<name>/curves/plan.json \\
        index=0,1,2 hydra/launcher=joblib hydra.sweep.dir=runs/sensitivity/<name>/curves

Entry ``i`` runs in the sweep folder's ``i/`` (``hydra.sweep.subdir: ${index}``).

Each job writes ``learned.csv`` (:func:`~.job.run_job`'s rows) and, last, ``job.json``
(the job, its summary, seconds): a folder without ``job.json`` is not finished. A job whose
folder already holds the ``job.json`` of the same job and overrides is skipped, so an
interrupted round reruns only what it had not finished.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import hydra
from hydra.core.config_store import ConfigStore
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from ..config import CONF_DIR, ConfigError
from ..config.store import register
from ..density import DatasetError
from ..files import write_csv_atomic, write_json_atomic
from ..surrogate.model import SurrogateFileError
from .job import run_job
from .plan import Job, Settings, job_overrides

APP_CONFIG = "sensitivity"
"""``conf/sensitivity.yaml``: the settings, and the app's plan and index."""
LEARNED_NAME = "learned.csv"
JOB_NAME = "job.json"
PLAN_NAME = "plan.json"


@dataclass
class SensitivityApp:
    """``conf/sensitivity.yaml``: what the sweeps span and which job to run."""

    settings: Settings = field(default_factory=Settings)
    """what the sweeps span"""
    plan: str = ""
    """a round's plan file (plan.json)"""
    index: int = 0
    """the job's entry in it"""


def register_app() -> None:
    """The app's schema in Hydra's ConfigStore (and the repo's resolvers and schemas)."""
    register()
    ConfigStore.instance().store(name=f"{APP_CONFIG}_schema", node=SensitivityApp)


def read_plan(path: Path) -> tuple[Settings, list[str], list[Job]]:
    """A plan file's settings, pushpath overrides and jobs; a ConfigError names a missing or
    malformed file."""
    try:
        plan = json.loads(Path(path).read_text())
        settings = OmegaConf.to_object(OmegaConf.merge(Settings(), plan["settings"]))
        jobs = [Job.from_dict(entry) for entry in plan["jobs"]]
        return settings, list(plan["overrides"]), jobs
    except (OSError, ValueError, KeyError) as error:
        raise ConfigError(
            f"plan={path}: not a plan file ({error}); run pushpath sensitivity"
        ) from None


def done(folder: Path, job: Job, overrides: list[str], settings: Settings) -> bool:
    """Whether ``folder`` already holds this job's finished result: the same job, trained
    with the same config overrides (the user's and the job's: settings and tables included)."""
    path = folder / JOB_NAME
    if not path.is_file() or not (folder / LEARNED_NAME).is_file():
        return False
    try:
        record = json.loads(path.read_text())
    except ValueError:
        return False
    full = [*overrides, *job_overrides(job, settings)]
    return record.get("job") == job.as_dict() and record.get("overrides") == full


def run_entry(plan: Path, index: int, folder: Path) -> Path:
    """Run entry ``index`` of ``plan`` into ``folder`` (unless already done there); returns
    its job.json."""
    settings, overrides, jobs = read_plan(plan)
    if not 0 <= index < len(jobs):
        raise ConfigError(f"index={index}: the plan has jobs 0..{len(jobs) - 1}")
    job = jobs[index]
    if done(folder, job, overrides, settings):
        return folder / JOB_NAME
    (folder / JOB_NAME).unlink(missing_ok=True)  # a rerun in the same folder is not done yet
    start = time.perf_counter()
    learned, summary = run_job(job, settings, overrides)
    folder.mkdir(parents=True, exist_ok=True)
    write_csv_atomic(folder / LEARNED_NAME, learned)
    return write_json_atomic(
        folder / JOB_NAME,
        {
            "index": index,
            "job": job.as_dict(),
            "user_overrides": overrides,
            **summary,
            "seconds": round(time.perf_counter() - start, 1),
        },
    )


register_app()  # before @hydra.main composes


@hydra.main(config_path=str(CONF_DIR), config_name=APP_CONFIG, version_base="1.3")
def main(cfg: DictConfig) -> None:
    if not cfg.plan:
        raise SystemExit("pushpath sensitivity: plan= is empty; run pushpath sensitivity")
    folder = Path(HydraConfig.get().runtime.output_dir)
    try:
        path = run_entry(Path(cfg.plan), int(cfg.index), folder)
    except (ConfigError, FileNotFoundError, SurrogateFileError, DatasetError) as error:
        raise SystemExit(f"pushpath sensitivity: {error}") from None
    print(f"pushpath sensitivity: wrote {path}")


if __name__ == "__main__":
    from ..config.paths import mark_launcher

    mark_launcher()
    main()
