"""The scene variants of notebook 07: one density grid each, some with a simulator and a reading.

A variant is the user's config with the support model, the object, the pusher's mount
stiffness and (for the finer grid) the grid step replaced (:meth:`Variant.overrides`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

from ..config import ConfigError, ConfigFamily


@dataclass(frozen=True)
class Variant:
    """One scene variant and what notebook 07 measures on it."""

    support: str
    object: str
    stiffness_n_per_m: float
    grid_step_deg: float | None = None
    """theta and alpha step of its grid; None: the config's grid."""
    reading: bool = False
    """Fit a simulator and train the reading's arms (``robustness.reading_arms``) on it."""
    fit: bool = False
    """Fit a simulator without a reading (the finer grid: scored off the grid)."""
    canonical: bool = False
    """The user's own scene and grid: reuses steps 02 and 03 (data set and simulator)."""

    @property
    def simulator(self) -> bool:
        """Whether a simulator is fitted on its grid."""
        return self.reading or self.fit

    @property
    def name(self) -> str:
        step = "" if self.grid_step_deg is None else f"_step{self.grid_step_deg:g}"
        return f"{self.support}_{self.object}_k{self.stiffness_n_per_m:g}{step}"

    def overrides(self, family: ConfigFamily) -> list[str]:
        """The override strings of this variant's config (the user's, with the scene replaced)."""
        values: dict[str, object] = {
            "scene.physics.pusher_stiffness_n_per_m": self.stiffness_n_per_m
        }
        if self.grid_step_deg is not None:
            values.update(
                {
                    "grid.theta_step_deg": self.grid_step_deg,
                    "grid.alpha_step_deg": self.grid_step_deg,
                }
            )
        return family.variant_overrides({"support": self.support, "obj": self.object}, values)


def variants(family: ConfigFamily) -> list[Variant]:
    """Every variant of ``robustness``, each once, in a fixed order: the stiffness series of
    every support model, the objects on ``object_support`` at the scene's stiffness, the
    finer grid of the user's scene. Readings: the user's support model at every stiffness
    and every object."""
    cfg, rb = family.cfg, family.cfg.robustness
    scene_support, scene_object = cfg.scene.support.name, cfg.scene.object.name
    scene_k = float(cfg.scene.physics.pusher_stiffness_n_per_m)
    found: dict[tuple, Variant] = {}

    def add(variant: Variant) -> None:
        key = (variant.support, variant.object, variant.stiffness_n_per_m, variant.grid_step_deg)
        if key in found:
            variant = replace(found[key], reading=found[key].reading or variant.reading)
        found[key] = variant

    for k in rb.pusher_stiffnesses_n_per_m:
        for support in rb.support_models:
            add(Variant(support, scene_object, float(k), reading=support == scene_support))
    for obj in rb.objects:
        add(Variant(rb.object_support, obj, scene_k, reading=True))
    add(Variant(scene_support, scene_object, scene_k, grid_step_deg=rb.fine_step_deg, fit=True))
    canonical = (scene_support, scene_object, scene_k, None)
    if canonical not in found:
        raise ConfigError(
            f"robustness.pusher_stiffnesses_n_per_m={list(rb.pusher_stiffnesses_n_per_m)} and "
            f"support_models={list(rb.support_models)} leave out the scene itself "
            f"({scene_support} at {scene_k:g} N/m), whose data and simulator steps 02-03 made: "
            "include them"
        )
    found[canonical] = replace(found[canonical], canonical=True)
    return list(found.values())


def checked_variants(family: ConfigFamily) -> list[Variant]:
    """:func:`variants`, each composed and validated before any work, with the reading's arms
    (one NAC arm and one REINFORCE arm) and the finer grid's step checked."""
    from ..readings import ARMS, READING_ARMS

    cfg, rb = family.cfg, family.cfg.robustness
    agents = sorted(ARMS[arm][0] for arm in rb.reading_arms)
    if agents != sorted(READING_ARMS.values()):
        raise ConfigError(
            f"robustness.reading_arms={list(rb.reading_arms)}: the reading compares one "
            "NAC arm with one REINFORCE arm"
        )
    grid = cfg.grid
    for low, high, step in (
        (grid.theta_min_deg, grid.theta_max_deg, grid.theta_step_deg),
        (grid.alpha_min_deg, grid.alpha_max_deg, grid.alpha_step_deg),
    ):
        nodes = (high - low) / rb.fine_step_deg
        if rb.fine_step_deg >= step or abs(nodes - round(nodes)) > 1e-9:
            raise ConfigError(
                f"robustness.fine_step_deg={rb.fine_step_deg:g} must be finer than the grid's "
                f"{step:g} deg step and divide its range [{low:g}, {high:g}]"
            )
    listed = variants(family)
    for variant in listed:
        ConfigFamily(variant.overrides(family))  # raises ConfigError naming the bad value
    return listed


def by_name(variants_: Sequence[Variant]) -> dict[str, Variant]:
    return {v.name: v for v in variants_}
