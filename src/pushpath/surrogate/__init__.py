"""The learned simulator: approximators of the push outcome (the study's RBFN, or a GP or
thin-plate spline chosen by the ``surrogate`` config group), as batched task and env.

Its Gymnasium env ``pushpath/SurrogatePush-v0`` is registered by ``import pushpath``.
"""

from .backends import Regressor, RegressorSimulator, register_regressor, unregister_regressor
from .choice import (
    Simulator,
    configured_simulator,
    data_folder,
    fit_simulator,
    load_simulator,
    surrogate_folder,
)
from .env import ENV_ID, SurrogatePushEnv
from .model import APPROXIMATORS, HAPTIC, INPUTS, VISUAL, Surrogate, fit_surrogate
from .rbfn import RBFN, RBFNHyper, fit_rbfn
from .simulator import RBFNPushTask, push_params, unit_directions

__all__ = [
    "APPROXIMATORS",
    "ENV_ID",
    "HAPTIC",
    "INPUTS",
    "RBFN",
    "VISUAL",
    "RBFNHyper",
    "RBFNPushTask",
    "Regressor",
    "RegressorSimulator",
    "register_regressor",
    "unregister_regressor",
    "Simulator",
    "Surrogate",
    "SurrogatePushEnv",
    "unit_directions",
    "configured_simulator",
    "data_folder",
    "fit_simulator",
    "load_simulator",
    "fit_rbfn",
    "fit_surrogate",
    "push_params",
    "surrogate_folder",
]
