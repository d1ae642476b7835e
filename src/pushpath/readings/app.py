"""The sweep's Hydra app: one job is one cell (:func:`~pushpath.readings.cell.run_cell`).

A multirun over ``conf/readings.yaml``'s grid is the whole sweep, on any Hydra
launcher (``pushpath sweep`` builds the command)::

    python -m pushpath.readings.app -m +arm=nac_standard,reinforce_tuned \\
        lobe=main,minor hydra/launcher=joblib
    ... hydra/launcher=slurm            # conf/hydra/launcher/slurm.yaml

Each job writes to its folder: ``learned.csv`` (:data:`~.cell.LEARNED_COLUMNS`),
``evaluations.csv.gz`` (the task outcome of every evaluation) and, last, ``cell.json``
(the cell, its overrides, seconds, the config's sha256): a job folder without
``cell.json`` is not finished and :func:`~pushpath.readings.report.collect` refuses it.
"""

from __future__ import annotations

import gzip
import time
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from ..config import CONF_DIR, ConfigError, ConfigFamily, config_hash
from ..config.store import register
from ..density import DatasetError
from ..files import write_bytes_atomic, write_csv_atomic, write_json_atomic
from ..surrogate import configured_simulator
from ..surrogate.model import SurrogateFileError
from . import SWEEP_CONFIG, axis_values
from .cell import arm_of, run_cell

LEARNED_NAME = "learned.csv"
EVALUATIONS_NAME = "evaluations.csv.gz"
CELL_NAME = "cell.json"

register()  # the structured schemas must be in Hydra's ConfigStore before @hydra.main composes


def run_job(overrides: list[str], folder: Path) -> Path:
    """Run the cell of ``overrides`` and write its files to ``folder``; returns cell.json."""
    family = ConfigFamily(overrides)
    arm_of(family.cfg)  # a cell of the sweep trains one of its arms: refuse others now
    (folder / CELL_NAME).unlink(missing_ok=True)  # a rerun in the same folder is not done yet
    start = time.perf_counter()
    cell = run_cell(family, configured_simulator(family.cfg))
    seconds = time.perf_counter() - start
    folder.mkdir(parents=True, exist_ok=True)
    write_csv_atomic(folder / LEARNED_NAME, cell.learned)
    write_bytes_atomic(
        folder / EVALUATIONS_NAME,
        gzip.compress(cell.evaluations.to_csv(index=False).encode(), mtime=0),
    )
    return write_json_atomic(
        folder / CELL_NAME,
        {
            "arm": cell.arm,
            **axis_values(family.cfg),
            "overrides": list(overrides),
            "n_seeds": family.cfg.n_seeds,
            "n_diverged": len(cell.diverged),
            "visual_optimum_deg": cell.visual_optimum.visual_outcome,
            "seconds": round(seconds, 1),
            "config_sha256": config_hash(family.cfg),
        },
    )


@hydra.main(config_path=str(CONF_DIR), config_name=SWEEP_CONFIG, version_base="1.3")
def main(cfg: DictConfig) -> None:
    overrides = list(HydraConfig.get().overrides.task)  # before ConfigFamily composes anew
    folder = Path(HydraConfig.get().runtime.output_dir)
    try:
        path = run_job(overrides, folder)
    except (ConfigError, FileNotFoundError, SurrogateFileError, DatasetError) as error:
        raise SystemExit(f"pushpath sweep: {error}") from None
    print(f"pushpath sweep: wrote {path}")


if __name__ == "__main__":
    from ..config.paths import mark_launcher

    mark_launcher()
    main()
