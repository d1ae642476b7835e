"""The typed result of one push (or one multi-segment push path)."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from ..study import FINGERS, HAPTIC


@dataclass(frozen=True)
class PushResult:
    """What one push did. Angles in deg, lengths in mm, forces in N, pressures in PDC counts.

    Vectors are in the palm (world) frame; finger vectors are ordered
    ``[pusher, s1, s2]`` (the BioTac indices 1, 2, 4 of ``pK``).

    Attributes:
        theta_deg, alpha_deg, length_mm: the push parameters; for a path, the
            cumulative set-point displacement converted back to push parameters.
        path_deg: the directions ``(theta, alpha)`` of the path's segments (one for a push).
        step_mm: the segment length of the path (``length_mm`` for a straight push).
        visual_rotvec_deg: ``V_r`` from the configured visual source, rotation vector
            of the object since the push start (x, y, z = roll, pitch, yaw); NaN if
            the tag was not detected.
        visual_detected: False when the AprilTag pipeline missed the tag.
        visual_source: ``ground_truth`` or ``apriltag``.
        true_rotvec_deg: ground-truth rotation vector since the push start.
        segment_rotvec_deg: ground-truth rotation vector at the end of each segment
            (before the final settle), shape (n_segments, 3).
        displacement_mm: object centre displacement since the push start.
        haptic_pdc: ``pK = [pk1, pk2, pk4]`` after the push, PDC counts.
        haptic_pdc_initial: ``pK'`` of the initial settled grasp.
        object_force_n: summed normal force of each fingertip on the object.
        mount_force_n: spring force ``k (q_set - q)`` of each mount, shape (3, 3).
        pusher_tip_mm: the pusher fingertip's actual displacement (its set-point
            moved by ``length_mm``; the mount's compliance makes up the difference).
        max_penetration_mm: deepest fingertip-object penetration.
        palm_sink_mm: deepest object-palm penetration (the elastic palm's give).
        valid: False when the grasp was lost or the simulation blew up.
        reason: why it is invalid (``;``-joined codes, see :mod:`.validity`), "" if valid.
        steps: simulation steps run.
    """

    theta_deg: float
    alpha_deg: float
    length_mm: float
    path_deg: tuple[tuple[float, float], ...]
    step_mm: float
    visual_rotvec_deg: np.ndarray
    visual_detected: bool
    visual_source: str
    true_rotvec_deg: np.ndarray
    segment_rotvec_deg: np.ndarray
    displacement_mm: np.ndarray
    haptic_pdc: np.ndarray
    haptic_pdc_initial: np.ndarray
    object_force_n: np.ndarray
    mount_force_n: np.ndarray
    pusher_tip_mm: np.ndarray
    max_penetration_mm: float
    palm_sink_mm: float
    valid: bool
    reason: str
    steps: int

    @property
    def yaw_deg(self) -> float:
        """z component (yaw, about the palm normal) of ``V_r``, deg."""
        return float(self.visual_rotvec_deg[2])

    @property
    def rotation_deg(self) -> float:
        """Rotation angle |V_r| (ground truth), deg."""
        return float(np.linalg.norm(self.true_rotvec_deg))

    def as_row(self) -> dict[str, float | int | str | bool]:
        """Flat dict (one CSV row): vectors split into ``name_x/y/z`` or per finger."""
        row: dict[str, float | int | str | bool] = {}
        axes = ("x", "y", "z")
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name in ("path_deg", "segment_rotvec_deg"):
                continue
            if f.name == "mount_force_n":
                for i, finger in enumerate(FINGERS):
                    for j, axis in enumerate(axes):
                        row[f"mount_force_{finger}_{axis}_n"] = float(value[i, j])
            elif f.name in ("haptic_pdc", "haptic_pdc_initial"):
                suffix = "" if f.name == "haptic_pdc" else "_initial"
                for i, name in enumerate(HAPTIC):
                    row[f"{name}{suffix}"] = float(value[i])
            elif f.name == "object_force_n":
                for i, finger in enumerate(FINGERS):
                    row[f"force_{finger}_n"] = float(value[i])
            elif isinstance(value, np.ndarray):
                base = f.name.replace("_deg", "").replace("_mm", "")
                unit = "_deg" if f.name.endswith("_deg") else "_mm"
                for j, axis in enumerate(axes):
                    row[f"{base}_{axis}{unit}"] = float(value[j])
            else:
                row[f.name] = value
        row["n_segments"] = len(self.path_deg)
        return row

    def identical(self, other: PushResult) -> bool:
        """Bit-identical comparison of every field (NaN equals NaN)."""
        for f in fields(self):
            a, b = getattr(self, f.name), getattr(other, f.name)
            if isinstance(a, np.ndarray):
                if a.shape != b.shape or a.tobytes() != b.tobytes():
                    return False
            elif isinstance(a, float) and math.isnan(a):
                if not (isinstance(b, float) and math.isnan(b)):
                    return False
            elif a != b:
                return False
        return True
