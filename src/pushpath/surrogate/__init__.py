"""The learned simulator: RBFN approximators of the push outcome, as batched task and env.

Importing this package registers the Gymnasium env ``pushpath/SurrogatePush-v0``.
"""

from .env import ENV_ID, SurrogatePushEnv, register
from .model import APPROXIMATORS, HAPTIC, INPUTS, VISUAL, Surrogate, fit_surrogate
from .rbfn import RBFN, RBFNHyper, fit_rbfn
from .simulator import RBFNPushTask, push_params, unit_directions

register()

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
    "register",
]
