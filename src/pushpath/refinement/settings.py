"""The refinement loop's settings (``conf/refinement.yaml``'s ``settings``), validated."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from hydra.core.config_store import ConfigStore

from ..app_settings import compose_settings
from ..config import ConfigError
from ..config.store import register
from ..pathstudy.settings import split_overrides
from ..readings import ARMS
from ..vocabulary import CONDITIONS

APP_CONFIG = "refinement"
"""``conf/refinement.yaml``."""
BLIND_LENGTHS = ("p_max", "uniform")
"""Where the blind pushes' P_l lies: at the grid's longest length, or uniform over its range."""

__all__ = ["Settings", "load_settings", "split_overrides"]


@dataclass
class Settings:
    """What the refinement loop learns, where it pushes, when it stops."""

    arms: list[str] = field(default_factory=lambda: ["nac_standard", "reinforce_tuned"])
    """arms learning on the simulator every round (conf/arm names)"""
    condition: str = "visual"
    """reward condition every arm learns under"""
    n_seeds: int = 5
    """learners per arm, seeds seed .. seed + n_seeds - 1, the same every round"""
    max_rounds: int = 4
    """refits after round 0 (the grid's simulator): the round budget"""
    min_improvement_deg: float = 0.05
    """the loop stops after a round in which no arm's median physics outcome beats that arm's
    best earlier one by this much (deg)"""
    neighbourhood_deg: float = 2.5
    """half-width (deg) of the 3 x 3 pushes at P_max around the simulator's optimum"""
    target_gap_deg: float = 0.1
    """the target: median physics outcome within this of the best straight push (deg)"""
    blind_lengths: str = "p_max"
    """the blind pushes' P_l: p_max (the grid's longest) or uniform (over the grid's range)"""
    blind_seed: int = 22
    """seed of the blind pushes"""
    landscape_theta_deg: list[float] = field(default_factory=lambda: [25.0, 60.0])
    """theta range (deg) of the reward landscape figure"""
    landscape_alpha_deg: list[float] = field(default_factory=lambda: [-25.0, 15.0])
    """alpha range (deg) of the reward landscape figure"""
    landscape_step_deg: float = 1.0
    """step (deg) of the reward landscape's grid"""
    n_workers: int = 0
    """worker processes of the blind rounds; 0 = one per core"""

    def check(self) -> None:
        """A ConfigError naming the first bad setting."""
        unknown = [a for a in self.arms if a not in ARMS]
        if unknown or not self.arms:
            raise ConfigError(f"settings.arms={self.arms}: use some of {list(ARMS)}")
        if self.condition not in CONDITIONS:
            raise ConfigError(f"settings.condition={self.condition}: one of {list(CONDITIONS)}")
        for name in ("n_seeds", "max_rounds"):
            if getattr(self, name) < 1:
                raise ConfigError(f"settings.{name}={getattr(self, name)} must be at least 1")
        for name in ("min_improvement_deg", "n_workers"):
            if getattr(self, name) < 0:
                raise ConfigError(f"settings.{name}={getattr(self, name)} must be >= 0")
        for name in ("neighbourhood_deg", "target_gap_deg", "landscape_step_deg"):
            if not getattr(self, name) > 0:
                raise ConfigError(f"settings.{name}={getattr(self, name)} must be > 0 deg")
        if self.blind_lengths not in BLIND_LENGTHS:
            raise ConfigError(
                f"settings.blind_lengths={self.blind_lengths}: one of {list(BLIND_LENGTHS)}"
            )
        for name in ("landscape_theta_deg", "landscape_alpha_deg"):
            span = getattr(self, name)
            if len(span) != 2 or not span[0] < span[1]:
                raise ConfigError(f"settings.{name}={span}: [low, high] deg with low < high")


@dataclass
class RefinementApp:
    """``conf/refinement.yaml``."""

    settings: Settings = field(default_factory=Settings)
    """what the loop does"""


def load_settings(overrides: Sequence[str] = ()) -> Settings:
    """``conf/refinement.yaml``'s settings with ``settings.*`` overrides, validated."""
    register()
    ConfigStore.instance().store(name=f"{APP_CONFIG}_schema", node=RefinementApp)
    return compose_settings(APP_CONFIG, overrides, "refinement")
