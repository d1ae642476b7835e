"""Model-evolution schema: the push set of notebook 01 (support models, push-and-roll, objects).

Values live in ``conf/evolution/default.yaml``; this dataclass is the schema.
Every support model of ``supports`` gets the same straight pushes, the full
product ``thetas_deg x alphas_deg x lengths_mm`` (deg, deg, mm; the push
convention of :mod:`pushpath.scene.geometry`). The push-and-roll model
(``roll_support``) is swept over ``roll_alphas_deg`` at ``roll_theta_deg``.
The models of ``object_supports`` are then run on every object of ``objects``
with the same push set. The angles must also lie in the scene's
``physics.theta_range_deg`` / ``alpha_range_deg`` (checked before any push).
"""

from __future__ import annotations

from dataclasses import dataclass

from .fields import ConfigError, param
from .scene import OBJECTS, SUPPORT_MODELS

ANGLE_LIMIT_DEG = 90.0


@dataclass
class EvolutionConfig:
    """The push set of the model-evolution study (notebook 01)."""

    supports: list[str] = param(
        "support models compared on the same push set", choices=SUPPORT_MODELS, min_len=1
    )
    thetas_deg: list[float] = param(
        "push directions theta of the push set, deg",
        ge=-ANGLE_LIMIT_DEG,
        le=ANGLE_LIMIT_DEG,
        min_len=1,
    )
    alphas_deg: list[float] = param(
        "push tilts alpha of the push set (+ = down into the palm), deg",
        ge=-ANGLE_LIMIT_DEG,
        le=ANGLE_LIMIT_DEG,
        min_len=1,
    )
    lengths_mm: list[float] = param(
        "push lengths P_l of the push set, mm", gt=0.0, le=50.0, min_len=1
    )
    roll_support: str = param(
        "the push-and-roll support model swept over alpha", choices=SUPPORT_MODELS
    )
    roll_theta_deg: float = param(
        "theta of the push-and-roll alpha sweep, deg", ge=-ANGLE_LIMIT_DEG, le=ANGLE_LIMIT_DEG
    )
    roll_alphas_deg: list[float] = param(
        "alphas of the push-and-roll sweep (pushed at every length of lengths_mm), deg",
        ge=-ANGLE_LIMIT_DEG,
        le=ANGLE_LIMIT_DEG,
        min_len=1,
    )
    hybrid_reference: str = param(
        "support model the enhanced hybrid model is compared against", choices=SUPPORT_MODELS
    )
    trace_push: list[float] = param(
        "[theta deg, alpha deg, P_l mm] of the push traced step by step (hybrid figure)",
        ge=-ANGLE_LIMIT_DEG,
        le=ANGLE_LIMIT_DEG,
        length=3,
    )
    objects: list[str] = param("objects of the across-objects run", choices=OBJECTS, min_len=1)
    object_supports: list[str] = param(
        "support models run on every object (the enhanced model and its reference)",
        choices=SUPPORT_MODELS,
        min_len=1,
    )
    tag_angles_deg: list[float] = param(
        "AprilTag check: single-axis rotations (about roll, pitch, yaw) of these angles, deg",
        ge=-45.0,
        le=45.0,
    )
    tag_random_poses: int = param(
        "AprilTag check: number of extra random poses per object", ge=0, le=1000
    )
    tag_random_max_deg: float = param(
        "AprilTag check: random poses uniform in [-max, max] deg per axis", ge=0.0, le=45.0
    )
    tag_seed: int = param("seed of the random AprilTag poses", ge=0)
    n_workers: int = param(
        "worker processes for the push sets (one per support model and object); 0 = one per core",
        ge=0,
    )

    def check(self, prefix: str) -> None:
        for key in (
            "supports",
            "thetas_deg",
            "alphas_deg",
            "lengths_mm",
            "roll_alphas_deg",
            "objects",
            "object_supports",
        ):
            values = getattr(self, key)
            if len(set(values)) != len(values):
                raise ConfigError(f"{prefix}{key}={values} has repeated values")
        if self.trace_push[2] < 0.0:
            raise ConfigError(f"{prefix}trace_push={self.trace_push}: P_l must be >= 0 mm")
        if self.hybrid_reference == "hybrid":
            raise ConfigError(f"{prefix}hybrid_reference must be another model than hybrid")
        if not self.tag_angles_deg and self.tag_random_poses == 0:
            raise ConfigError(f"{prefix}the AprilTag check needs tag_angles_deg or random poses")


GROUP_SCHEMAS = [("evolution", "schema", EvolutionConfig)]
