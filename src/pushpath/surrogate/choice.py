"""The simulator a config chooses (group ``surrogate``): fit it, or load it for learning.

``rbfn`` is the study's saved RBFN (:class:`~pushpath.surrogate.model.Surrogate`);
``gp`` and ``thin_plate`` are :class:`~pushpath.surrogate.backends.RegressorSimulator`
objects refitted from the validated density data set each time they are loaded.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from ..config import REPO_ROOT
from .backends import RegressorSimulator, fit_regressor_simulator
from .model import Surrogate, fit_surrogate

Simulator = Surrogate | RegressorSimulator
"""What :class:`~pushpath.surrogate.simulator.RBFNPushTask` runs on."""


def fit_simulator(cfg, frame: pd.DataFrame, pk_ref: np.ndarray, data_hash: str = "") -> Simulator:
    """The ``cfg.surrogate.kind`` simulator fitted on the valid pushes of ``frame``."""
    kind = cfg.surrogate.kind
    if kind == "rbfn":
        return fit_surrogate(frame, pk_ref, cfg.rbfn, data_hash)[0]
    return fit_regressor_simulator(kind, frame, pk_ref, cfg.surrogate, cfg.rbfn, data_hash)


def surrogate_folder(cfg) -> Path:
    """A config's saved-RBFN folder: ``cfg.task.surrogate_dir`` ('' = results/surrogate)."""
    return Path(cfg.task.surrogate_dir or REPO_ROOT / "results" / "surrogate")


def data_folder(cfg) -> Path:
    """A config's density data folder: ``cfg.task.data_dir`` ('' = results/data)."""
    return Path(cfg.task.data_dir or REPO_ROOT / "results" / "data")


def configured_simulator(cfg) -> Simulator:
    """:func:`load_simulator` from the config's own folders (:func:`surrogate_folder`,
    :func:`data_folder`)."""
    return load_simulator(cfg, surrogate_folder(cfg), data_folder(cfg))


def load_simulator(cfg, surrogate_dir: Path, data_dir: Path) -> Simulator:
    """The simulator learners train on: the saved RBFN in ``surrogate_dir`` (``rbfn``), or
    the ``gp``/``thin_plate`` fit on the data set in ``data_dir``, which is refused
    (:class:`~pushpath.density.DatasetError`) unless it is intact and of ``cfg``'s scene,
    sensors and grid."""
    if cfg.surrogate.kind == "rbfn":
        return Surrogate.load(surrogate_dir)
    from ..density.dataset import load_dataset

    frame, meta = load_dataset(data_dir, cfg)
    return fit_simulator(cfg, frame, np.array(meta["pk_ref"]), meta["content_sha256"])
