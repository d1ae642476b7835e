"""The learned simulator: RBFN approximators of the push outcome, as batched task and env.

Its Gymnasium env ``pushpath/SurrogatePush-v0`` is registered by ``import pushpath``.
"""

from .env import ENV_ID, SurrogatePushEnv, surrogate_folder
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
    "Surrogate",
    "SurrogatePushEnv",
    "unit_directions",
    "fit_rbfn",
    "fit_surrogate",
    "push_params",
    "surrogate_folder",
]
