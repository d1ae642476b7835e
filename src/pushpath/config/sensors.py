"""Sensor schema: visual source (ground truth or AprilTag camera) and BioTac-like haptics.

Values live in ``conf/sensors/*.yaml``. The camera is a pinhole with known
intrinsics (OpenCV convention: pixel centres at integer coordinates, ``x``
right, ``y`` down), placed above the object's top face and tilted about the
palm's ``y`` axis; it renders with pybullet's TinyRenderer.
"""

from __future__ import annotations

from dataclasses import dataclass

from .fields import ConfigError, param

VISUAL_SOURCES = ("ground_truth", "apriltag")


@dataclass
class SensorsConfig:
    """Visual and haptic sensing."""

    visual_source: str = param("where V_r comes from", choices=VISUAL_SOURCES)
    image_width_px: int = param("camera image width, px", ge=16, le=4096)
    image_height_px: int = param("camera image height, px", ge=16, le=4096)
    fx_px: float = param("focal length along image x, px", gt=0.0)
    fy_px: float = param("focal length along image y, px", gt=0.0)
    cx_px: float = param("principal point x (OpenCV: pixel centres at integers), px")
    cy_px: float = param("principal point y, px")
    camera_distance_mm: float = param(
        "distance from the camera to the centre of the object's top face, mm", gt=0.0
    )
    camera_tilt_deg: float = param(
        "camera tilt from straight down, about the palm y axis (+ = camera on the -x side), deg",
        ge=-80.0,
        le=80.0,
    )
    supersample: int = param(
        "render at this many times the resolution, then area-average down (anti-aliasing)",
        ge=1,
        le=4,
    )
    near_mm: float = param("renderer near clipping plane, mm", gt=0.0)
    far_mm: float = param("renderer far clipping plane, mm", gt=0.0)
    tag_id: int = param("AprilTag 36h11 id printed on the object", ge=0, le=586)
    tag_texture_px: int = param("pixels per side of the generated tag texture", ge=40, le=4096)
    haptic_baseline_counts: float = param(
        "BioTac-like PDC reading with no contact force, counts", ge=0.0
    )
    haptic_gain_counts_per_n: float = param(
        "PDC counts per newton of summed normal contact force on a fingertip", gt=0.0
    )
    haptic_noise_counts: float = param(
        "standard deviation of the seeded Gaussian PDC noise, counts (0 = off)", ge=0.0
    )
    haptic_saturation_counts: float = param("PDC saturation (12-bit ADC: 4095), counts", gt=0.0)
    noise_seed: int = param("seed of the sensor noise (mixed with the push parameters)", ge=0)

    def check(self, prefix: str) -> None:
        if self.near_mm >= self.far_mm:
            raise ConfigError(f"{prefix}near_mm={self.near_mm} must be below far_mm={self.far_mm}")
        if self.haptic_baseline_counts >= self.haptic_saturation_counts:
            raise ConfigError(
                f"{prefix}haptic_baseline_counts={self.haptic_baseline_counts} must be below "
                f"haptic_saturation_counts={self.haptic_saturation_counts}"
            )
        if not (0 <= self.cx_px < self.image_width_px and 0 <= self.cy_px < self.image_height_px):
            raise ConfigError(
                f"{prefix}principal point ({self.cx_px}, {self.cy_px}) must lie inside the "
                f"{self.image_width_px}x{self.image_height_px} image"
            )


GROUP_SCHEMAS = [("sensors", "schema", SensorsConfig)]
