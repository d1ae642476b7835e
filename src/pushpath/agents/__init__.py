"""Learners of push paths: Williams' episodic REINFORCE and Peters' episodic NAC.

One module per algorithm (:mod:`.reinforce`, :mod:`.enac`), read top to
bottom; the Gaussian policies in :mod:`.policies`; batched episodes with a
generator per learner in :mod:`.rollout`; the learner batch, its tidy log and
divergence checks in :mod:`.learners`; the Hydra training app in :mod:`.app`; the agent
registry (name -> config schema, policy, trainer) in :mod:`.registry`.
"""

from .enac import NaturalGradient, SingularFisherError, enac_natural_gradient, train_enac
from .evaluation import EVALUATION_COLUMNS, evaluation_frame
from .learners import (
    LOG_COLUMNS,
    DivergenceError,
    Learners,
    TrainingResult,
    save_log,
)
from .policies import (
    GaussianPolicy,
    LinearGaussianPolicy,
    MLPGaussianPolicy,
    RBFGaussianPolicy,
    rbf_centres,
)
from .reinforce import reinforce_gradient, train_reinforce
from .rollout import EpisodeNoise, Episodes, evaluate, mean_path, rollout

__all__ = [
    "EVALUATION_COLUMNS",
    "LOG_COLUMNS",
    "DivergenceError",
    "EpisodeNoise",
    "Episodes",
    "GaussianPolicy",
    "Learners",
    "LinearGaussianPolicy",
    "MLPGaussianPolicy",
    "NaturalGradient",
    "RBFGaussianPolicy",
    "SingularFisherError",
    "TrainingResult",
    "enac_natural_gradient",
    "evaluate",
    "evaluation_frame",
    "mean_path",
    "rbf_centres",
    "reinforce_gradient",
    "rollout",
    "save_log",
    "train_enac",
    "train_reinforce",
]
