"""Schema of the simulator choice: which regressor of the density data the learners train on.

Group ``surrogate`` (values in ``conf/surrogate/{rbfn,gp,thin_plate}.yaml``): ``rbfn`` is
the study's simulator (fitted and saved by notebook 03, its settings in the ``rbfn``
group); ``gp`` (scikit-learn's GaussianProcessRegressor) and ``thin_plate`` (scipy's
RBFInterpolator) are refitted from the validated density data set wherever they are used
(:func:`pushpath.surrogate.choice.load_simulator`).
"""

from __future__ import annotations

from dataclasses import dataclass

from .fields import SchemaTable, param

SURROGATE_KINDS = ("rbfn", "gp", "thin_plate")
"""The built-in simulators (notebook 07 compares these)."""


@dataclass
class SurrogateConfig:
    """What every simulator's config holds: its kind (``surrogate=<kind>``)."""

    kind: str = param("regressor the simulator is made of")


@dataclass
class RBFNSurrogateConfig(SurrogateConfig):
    """The study's RBFN simulator (hyper-parameter candidates in the ``rbfn`` group)."""

    kind: str = param("regressor the simulator is made of", choices=("rbfn",))


@dataclass
class GPSurrogateConfig(SurrogateConfig):
    """scikit-learn GP per approximator: constant x anisotropic RBF + white noise kernel."""

    kind: str = param("regressor the simulator is made of", choices=("gp",))
    constant_value: float = param(
        "initial value of the ConstantKernel (signal variance, normalised outputs)", gt=0.0
    )
    length_scales: list[float] = param(
        "initial RBF length scales per input (theta, alpha, P_l), inputs normalised to [-1, 1]",
        gt=0.0,
        length=3,
    )
    noise_level: float = param("initial WhiteKernel noise variance (normalised outputs)", gt=0.0)
    normalize_y: bool = param("standardise each output before the fit (normalize_y)")
    restarts: int = param(
        "extra likelihood optimisations from random kernel parameters (n_restarts_optimizer)",
        ge=0,
    )
    seed: int = param("random_state of the restarts' initial kernel parameters", ge=0)


@dataclass
class ThinPlateSurrogateConfig(SurrogateConfig):
    """scipy RBFInterpolator (thin-plate spline) per approximator, on normalised inputs."""

    kind: str = param("regressor the simulator is made of", choices=("thin_plate",))
    smoothings: list[float] = param(
        "candidate smoothings; each approximator takes the one with the least held-out RMSE "
        "on the rbfn group's grouped folds (one value: that value)",
        ge=0.0,
        min_len=1,
    )


SURROGATE_SCHEMAS = SchemaTable(
    "simulator",
    SurrogateConfig,
    {"rbfn": RBFNSurrogateConfig, "gp": GPSurrogateConfig, "thin_plate": ThinPlateSurrogateConfig},
)
"""Simulator kind -> its config schema (Hydra's ``surrogate/<kind>_schema``)."""

register_surrogate_schema = SURROGATE_SCHEMAS.register
"""Make a schema the config schema of a simulator kind (:meth:`SchemaTable.register`)."""
unregister_surrogate_schema = SURROGATE_SCHEMAS.unregister
"""Forget a simulator kind's schema; the built-in kinds stay (:meth:`SchemaTable.unregister`)."""
