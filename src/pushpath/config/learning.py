"""Schema of the learning run: which task the learners train on, and where the log goes.

Groups ``task`` and ``train`` (values in ``conf/task/*.yaml``,
``conf/train/default.yaml``). The agents' own parameters are in
:class:`~pushpath.config.schema.ReinforceConfig` / ``NACConfig``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from .fields import param

TASKS = ("rbfn", "lqr")


@dataclass
class LQRTaskConfig:
    """The linear-quadratic test task (pushpath.tasks.lqr), push-shaped: S = 3, A = 2."""

    STATE_DIM: ClassVar[int] = 3
    ACTION_DIM: ClassVar[int] = 2
    name: str = param("task the learners train on", choices=TASKS)
    initial_std: float = param("std of the initial state around its mean, state units", ge=0.0)


@dataclass
class RBFNTaskConfig:
    """The study's task: the RBFN simulator fitted in notebook 03 (pushpath.surrogate)."""

    STATE_DIM: ClassVar[int] = 3  # the RBFN's input: [theta, alpha, P_l]
    ACTION_DIM: ClassVar[int] = 2  # the next increment's direction (theta, alpha)
    name: str = param("task the learners train on", choices=TASKS)
    surrogate_dir: str = param("folder of rbfn.pt and rbfn_card.json; '' = results/surrogate")
    data_dir: str = param(
        "folder of the density data set a gp or thin_plate simulator is fitted on; "
        "'' = results/data"
    )


@dataclass
class TrainConfig:
    """The training app (pushpath.agents.app): output and progress display."""

    output_dir: str = param("folder of the training log; '' = Hydra's run or sweep job dir")
    progress: bool = param("show tqdm progress bars")


GROUP_SCHEMAS = [
    ("task", "rbfn_schema", RBFNTaskConfig),
    ("task", "lqr_schema", LQRTaskConfig),
    ("train", "schema", TrainConfig),
]
