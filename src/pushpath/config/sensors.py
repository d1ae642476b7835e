"""Sensor schema (placeholder until the push scene lands)."""

from __future__ import annotations

from dataclasses import dataclass

from .fields import param


@dataclass
class SensorsConfig:
    """Visual and haptic sensing."""

    visual_source: str = param("where V_r comes from", choices=("ground_truth", "apriltag"))


GROUP_SCHEMAS = [("sensors", "schema", SensorsConfig)]
