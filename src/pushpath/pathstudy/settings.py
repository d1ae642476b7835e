"""``pushpath paths``'s settings (``conf/pathstudy.yaml``'s ``settings``), validated."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from hydra.core.config_store import ConfigStore

from ..app_settings import compose_settings
from ..config import ConfigError
from ..config.store import register
from ..vocabulary import CONDITIONS

APP_CONFIG = "pathstudy"
"""``conf/pathstudy.yaml``."""
PHYSICS_ARMS = ("nac_standard", "reinforce_tuned", "cmaes")
"""The arms that can learn in physics: the tuned comparison's two and the CMA-ES baseline."""
ARM_LABELS = {
    "nac_standard": "eNAC (table's step)",
    "reinforce_tuned": "REINFORCE (tuned step)",
    "cmaes": "CMA-ES (24-D sequence)",
}
"""Each arm as figures and text name it."""
ARM_SHORT = {"nac_standard": "eNAC", "reinforce_tuned": "REINFORCE", "cmaes": "CMA-ES"}
"""Each arm on a crowded axis."""


@dataclass
class Settings:
    """What ``pushpath paths`` measures, and with how many physics episodes."""

    arms: list[str] = field(default_factory=lambda: list(PHYSICS_ARMS))
    """arms learning in physics (conf/arm names, or cmaes)"""
    conditions: list[str] = field(default_factory=lambda: list(CONDITIONS))
    """reward conditions every arm learns under"""
    n_seeds: int = 10
    """learners per arm and condition, seeds seed .. seed + n_seeds - 1"""
    reference_episodes: int = 26
    """CMA-ES's Monte Carlo R_init episodes in physics (two generations)"""
    search_episodes: int = 300
    """physics episodes of one CMA-ES path search run"""
    search_random_starts: int = 2
    """random starts per path family, besides the best straight push"""
    search_sigma0: float = 0.15
    """CMA-ES's initial step in the normalised box (0.15: +-9 deg on +-60 deg)"""
    search_seed: int = 0
    """seed of the random starts and of the first run's sampler"""
    dependence_paths: int = 500
    """random paths of the path-dependence map"""
    dependence_spread_deg: float = 30.0
    """half-width of a random path's deviations from its end direction"""
    dependence_seed: int = 0
    """seed of the random paths"""
    timesteps_s: list[float] = field(default_factory=lambda: [0.004, 0.002, 0.001, 0.0005])
    """time steps of the convergence study, coarsest first"""
    timestep_pushes: int = 30
    """grid pushes of the convergence study (plus the best straight push)"""
    timestep_seed: int = 0
    """seed of the convergence study's push subset"""
    n_workers: int = 0
    """worker processes; 0 = one per core"""

    def check(self) -> None:
        """A ConfigError naming the first bad setting."""
        unknown = [a for a in self.arms if a not in PHYSICS_ARMS]
        if unknown or not self.arms:
            raise ConfigError(f"settings.arms={self.arms}: use some of {list(PHYSICS_ARMS)}")
        bad = [c for c in self.conditions if c not in CONDITIONS]
        if bad or not self.conditions:
            raise ConfigError(
                f"settings.conditions={self.conditions}: use some of {list(CONDITIONS)}"
            )
        for name in ("n_seeds", "search_episodes", "dependence_paths", "timestep_pushes"):
            if getattr(self, name) < 1:
                raise ConfigError(f"settings.{name}={getattr(self, name)} must be at least 1")
        for name in ("reference_episodes", "search_random_starts", "n_workers"):
            if getattr(self, name) < 0:
                raise ConfigError(f"settings.{name}={getattr(self, name)} must be >= 0")
        if not 0 < self.search_sigma0 <= 1:
            raise ConfigError(f"settings.search_sigma0={self.search_sigma0}: in (0, 1]")
        if not 0 <= self.dependence_spread_deg <= 90:
            raise ConfigError(
                f"settings.dependence_spread_deg={self.dependence_spread_deg}: in [0, 90] deg"
            )
        if not self.timesteps_s or any(dt <= 0 for dt in self.timesteps_s):
            raise ConfigError(f"settings.timesteps_s={self.timesteps_s}: positive seconds")


@dataclass
class PathStudyApp:
    """``conf/pathstudy.yaml``."""

    settings: Settings = field(default_factory=Settings)
    """what the study measures"""


def split_overrides(overrides: Sequence[str]) -> tuple[list[str], list[str]]:
    """``(settings, config)``: ``settings.<field>=...`` and every pushpath config override."""
    settings = [o for o in overrides if o.lstrip("+~").startswith("settings.")]
    return settings, [o for o in overrides if o not in settings]


def load_settings(overrides: Sequence[str] = ()) -> Settings:
    """``conf/pathstudy.yaml``'s settings with ``settings.*`` overrides, validated."""
    register()
    ConfigStore.instance().store(name=f"{APP_CONFIG}_schema", node=PathStudyApp)
    return compose_settings(APP_CONFIG, overrides, "paths")
