"""Push paths as an animation: frames from an outside camera, written as a GIF.

A push runs exactly as :meth:`PushScene.push_path` runs it (the scene's ``step(n)`` is
taken one step at a time, :func:`~pushpath.scene.evolution.recording_steps`, which gives
the same physics); every few steps the
scene is rendered with pybullet's TinyRenderer from the :class:`AnimationConfig`
camera. Panels of several pushes are laid side by side with a caption each, and
written as a looping GIF with Pillow (no timestamps: the same pushes give the same
bytes).
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
import pybullet as p

from ..config.animation import AnimationConfig
from ..files import write_bytes_atomic
from .evolution import recording_steps
from .push import PushScene


@dataclass(frozen=True)
class Clip:
    """The frames of one push and its caption."""

    caption: str
    frames: list[np.ndarray]
    """RGB images, each ``(height_px, width_px, 3)`` uint8."""
    yaw_deg: float
    """The object's ground-truth yaw after the push, deg."""


class AnimationCamera:
    """An outside view of the hand, aimed at the object's initial centre."""

    def __init__(self, scene: PushScene, cfg: AnimationConfig) -> None:
        self.scene, self.cfg = scene, cfg
        self.view = p.computeViewMatrixFromYawPitchRoll(
            cameraTargetPosition=np.asarray(scene.pos0, float).tolist(),
            distance=cfg.distance_mm * 1e-3,
            yaw=cfg.yaw_deg,
            pitch=cfg.pitch_deg,
            roll=0.0,
            upAxisIndex=2,
        )
        self.projection = p.computeProjectionMatrixFOV(
            cfg.fov_deg, cfg.width_px / cfg.height_px, 0.01, 2.0
        )

    def render(self) -> np.ndarray:
        """RGB ``(height_px, width_px, 3)`` uint8."""
        w, h = self.cfg.width_px, self.cfg.height_px
        _, _, rgba, _, _ = p.getCameraImage(
            w,
            h,
            self.view,
            self.projection,
            renderer=p.ER_TINY_RENDERER,
            flags=p.ER_NO_SEGMENTATION_MASK,
            physicsClientId=self.scene.cid,
        )
        return np.ascontiguousarray(np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)[:, :, :3])


def _steps_of_path(scene: PushScene, directions_deg: Sequence[tuple[float, float]], step_mm):
    """Simulation steps a path takes (the moves at the push speed, then the settling)."""
    physics = scene.cfg.physics
    per_move = math.ceil(step_mm / (physics.push_speed_mm_s * scene.dt) - 1e-9) if step_mm else 0
    return len(directions_deg) * per_move + int(round(physics.push_settle_s / scene.dt))


def record_path(
    scene: PushScene,
    directions_deg: Sequence[tuple[float, float]],
    step_mm: float,
    cfg: AnimationConfig,
    caption: str,
) -> Clip:
    """Execute a push path (``(theta, alpha)`` deg per segment of ``step_mm`` mm) in
    ``scene`` and record ``cfg.frames`` frames of it, the first before the push."""
    camera = AnimationCamera(scene, cfg)
    scene.reset()
    frames = [camera.render()]
    every = max(1, _steps_of_path(scene, directions_deg, step_mm) // (cfg.frames - 1))

    def record(_, step: int) -> None:
        if step % every == 0:
            frames.append(camera.render())

    with recording_steps(scene, record):  # single steps: the same physics as push_path's
        result = scene.push_path(directions_deg, step_mm)
    frames = frames[: cfg.frames]
    return Clip(caption, frames, float(result.true_rotvec_deg[2]))


def _captioned(frame: np.ndarray, lines: Sequence[str]) -> np.ndarray:
    out = frame.copy()
    for i, line in enumerate(lines):
        origin = (6, 16 + 15 * i)
        cv2.putText(out, line, origin, cv2.FONT_HERSHEY_SIMPLEX, 0.42, (0, 0, 0), 2, cv2.LINE_AA)
        cv2.putText(out, line, origin, cv2.FONT_HERSHEY_SIMPLEX, 0.42, (255, 255, 255), 1)
    return out


def side_by_side(clips: Sequence[Clip], cfg: AnimationConfig) -> list[np.ndarray]:
    """One frame per time step: the clips' panels left to right, captioned (a clip that
    ended shows its last frame and its yaw)."""
    length = max(len(c.frames) for c in clips)
    frames = []
    for t in range(length):
        panels = []
        for clip in clips:
            frame = clip.frames[min(t, len(clip.frames) - 1)]
            done = t >= len(clip.frames) - 1
            yaw = f"yaw {clip.yaw_deg:+.2f} deg" if done else ""
            panels.append(_captioned(frame, [clip.caption, yaw]))
        frames.append(np.concatenate(panels, axis=1))
    return frames


def write_gif(frames: Sequence[np.ndarray], path: Path, cfg: AnimationConfig) -> Path:
    """A looping GIF of RGB frames, ``cfg.frame_ms`` each, the last held ``cfg.hold_frames``
    frames longer (write, then rename)."""
    from PIL import Image

    images = [Image.fromarray(f) for f in frames]
    buffer = io.BytesIO()
    images[0].save(
        buffer,
        format="GIF",
        save_all=True,
        append_images=images[1:],
        duration=[cfg.frame_ms] * (len(images) - 1) + [cfg.frame_ms * (1 + cfg.hold_frames)],
        loop=0,
        optimize=False,
    )
    return write_bytes_atomic(Path(path), buffer.getvalue())
