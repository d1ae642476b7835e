"""Is a push valid? Flags (never raises) with reason codes.

Codes, in the order they are checked:

* ``blow_up``: a non-finite pose/velocity, or an object speed above
  ``physics.max_speed_m_s`` after the settle;
* ``lost_contact_s1`` / ``lost_contact_s2``: a support's summed normal force
  on the object is below ``physics.min_support_force_n`` (the object left the
  grasp);
* ``displacement``: the object centre moved more than ``physics.max_displacement_mm``;
* ``rotation``: the object turned more than ``physics.max_rotation_deg``;
* ``penetration``: a fingertip is deeper than ``object.max_penetration_mm`` in
  the object.
"""

from __future__ import annotations

import numpy as np

from ..config.scene import SceneConfig

CODES = ("blow_up", "lost_contact_s1", "lost_contact_s2", "displacement", "rotation", "penetration")


def check(
    cfg: SceneConfig,
    *,
    has_s2: bool,
    object_force_n: np.ndarray,
    penetration_mm: np.ndarray,
    displacement_mm: np.ndarray,
    rotvec_deg: np.ndarray,
    speed_m_s: float,
    finite: bool,
) -> tuple[bool, str]:
    """(valid, reason) of a push's end state; reason joins the failed codes with ``;``."""
    ph = cfg.physics
    reasons: list[str] = []
    if not finite or not np.isfinite(speed_m_s) or speed_m_s > ph.max_speed_m_s:
        reasons.append("blow_up")
        return False, ";".join(reasons)
    if object_force_n[1] < ph.min_support_force_n:
        reasons.append("lost_contact_s1")
    if has_s2 and object_force_n[2] < ph.min_support_force_n:
        reasons.append("lost_contact_s2")
    if float(np.linalg.norm(displacement_mm)) > ph.max_displacement_mm:
        reasons.append("displacement")
    if float(np.linalg.norm(rotvec_deg)) > ph.max_rotation_deg:
        reasons.append("rotation")
    if float(np.max(penetration_mm)) > cfg.object.max_penetration_mm:
        reasons.append("penetration")
    return not reasons, ";".join(reasons)
