"""The open choices of the comparison, swept as one experiment (issue 11).

A *cell* trains one agent arm (:data:`ARMS`: an agent with one of its open settings)
under both reward conditions for one reading of the task (the return's visual unit and
the task's lobe) and measures both criteria (:mod:`.cell`). The sweep is the Hydra multirun
grid over cells (:func:`sweep_grid`) (:mod:`.app`; any launcher: joblib, submitit/SLURM); a
*reading* joins a NAC arm and a REINFORCE arm of one unit and lobe under one criterion,
and :mod:`.report` gives each claim's verdict per reading.
"""

from __future__ import annotations

ARMS = {
    "nac_standard": ("nac", "update", "standard"),
    "nac_scale_free": ("nac", "update", "scale_free"),
    "reinforce_lr_5e-3": ("reinforce", "learning_rate", 0.005),
    "reinforce_lr_5e-4": ("reinforce", "learning_rate", 0.0005),
}
"""Arm name (``conf/arm/<name>.yaml``) -> (agent, agent field, value)."""

SWEEP_CONFIG = "readings"
"""``conf/readings.yaml``: the sweep's primary config, whose ``hydra.sweeper.params`` is the
grid (the single place it is written)."""


def sweep_grid() -> dict[str, list[str]]:
    """The multirun grid of ``conf/readings.yaml``: Hydra override key -> its values."""
    from omegaconf import OmegaConf

    from ..config import CONF_DIR

    params = OmegaConf.load(CONF_DIR / f"{SWEEP_CONFIG}.yaml").hydra.sweeper.params
    return {key: str(values).split(",") for key, values in params.items()}


CRITERIA = ("task_outcome", "return")
"""The criteria every cell measures: the primary (task outcome) and the study's return."""

PRIMARY = {
    "visual_unit": "rad",
    "lobe": "main",
    "nac_update": "standard",
    "reinforce_lr": 0.005,
    "criterion": "task_outcome",
}
"""The primary reading: the slides' evidence (units, lobe), their agents' tables, the task."""


def grid_overrides(grid: dict[str, list]) -> list[str]:
    """The grid as Hydra multirun override strings (``key=v1,v2``)."""
    return [f"{key}={','.join(str(v) for v in values)}" for key, values in grid.items()]
