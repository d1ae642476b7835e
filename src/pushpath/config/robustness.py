"""Schema of notebook 07's robustness study: group ``robustness`` (conf/robustness/default.yaml).

Each variant is the canonical config with scene overrides: the pusher's mount stiffness, the
support model, the object (:mod:`pushpath.robustness.variants`). Values in the YAML, each
with why.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..vocabulary import CONDITIONS, STUDY_AGENTS
from .fields import ConfigError, param
from .paths import CONF_DIR
from .scene import OBJECTS, SUPPORT_MODELS
from .surrogate import SURROGATE_KINDS


@dataclass
class RobustnessConfig:
    """What notebook 07 reruns and measures, and with how many learners."""

    pusher_stiffnesses_n_per_m: list[float] = param(
        "pusher mount stiffnesses (N/m): the first is the scene's, the others stiffer",
        gt=0.0,
        min_len=1,
    )
    support_models: list[str] = param(
        "support models compared at every stiffness", choices=SUPPORT_MODELS, min_len=1
    )
    objects: list[str] = param(
        "objects of the transfer matrix, each on object_support", choices=OBJECTS, min_len=1
    )
    object_support: str = param(
        "support model of the objects' grids and readings", choices=SUPPORT_MODELS
    )
    reading_arms: list[str] = param(
        "the arms every reading trains (conf/arm names): one NAC and one REINFORCE", min_len=2
    )
    n_seeds: int = param("learners per arm and condition in every robustness reading", ge=1)
    transfer_agent: str = param("agent whose learned paths are transferred", choices=STUDY_AGENTS)
    transfer_condition: str = param(
        "reward condition whose learned paths are transferred", choices=CONDITIONS
    )
    transfer_min_valid_share: float = param(
        "a transfer-matrix cell enters the own/other-object averages only when at least this "
        "share of its executions kept the grasp",
        ge=0.0,
        le=1.0,
    )
    surrogates: list[str] = param(
        "simulators compared (surrogate group names)", choices=SURROGATE_KINDS, min_len=1
    )
    offgrid_pushes: int = param("fresh off-grid physics pushes the simulators are scored on", ge=1)
    offgrid_seed: int = param("seed of the off-grid pushes' (theta, alpha, P_l)", ge=0)
    fine_step_deg: float = param("theta and alpha step of the finer grid (deg)", gt=0.0)
    n_workers: int = param("worker processes; 0 = one per core", ge=0)

    def check(self, prefix: str) -> None:
        unknown = [a for a in self.reading_arms if not (CONF_DIR / "arm" / f"{a}.yaml").is_file()]
        if unknown:
            arms = sorted(p.stem for p in (CONF_DIR / "arm").glob("*.yaml"))
            raise ConfigError(
                f"{prefix}reading_arms: {unknown} are not arms; choose from {arms} (conf/arm)"
            )
        if len(set(self.objects)) != len(self.objects):
            raise ConfigError(f"{prefix}objects={self.objects} repeats an object")
        if len(set(self.pusher_stiffnesses_n_per_m)) != len(self.pusher_stiffnesses_n_per_m):
            raise ConfigError(f"{prefix}pusher_stiffnesses_n_per_m repeats a stiffness")


GROUP_SCHEMAS = [("robustness", "schema", RobustnessConfig)]
