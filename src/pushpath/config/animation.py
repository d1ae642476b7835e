"""Schema of the push animation (``conf/animation``): a GIF of pushes seen by a camera.

The animation camera is not a sensor: it looks at the whole hand (pusher, supports,
object) from outside, so a reader sees the manipulation the numbers describe.
"""

from __future__ import annotations

from dataclasses import dataclass

from .fields import param


@dataclass
class AnimationConfig:
    """A side-by-side GIF of push paths rendered with pybullet's TinyRenderer."""

    width_px: int = param("width of each panel, px", ge=64, le=1280)
    height_px: int = param("height of each panel, px", ge=48, le=960)
    distance_mm: float = param("camera distance from the object's centre, mm", gt=0.0)
    yaw_deg: float = param("camera yaw about the world z axis, deg", ge=-180.0, le=180.0)
    pitch_deg: float = param("camera pitch (negative: looking down), deg", ge=-89.0, le=89.0)
    fov_deg: float = param("vertical field of view, deg", gt=1.0, lt=120.0)
    frames: int = param("frames over the push (evenly spaced in simulation steps)", ge=2, le=400)
    hold_frames: int = param("frames the last image is held before the GIF loops", ge=0, le=200)
    frame_ms: int = param("display time of one frame, ms", ge=10, le=2000)


GROUP_SCHEMAS = [("animation", "schema", AnimationConfig)]
