"""Push directions and push parameters: d(theta, alpha) and its inverse.

Convention (palm frame = world frame, see :mod:`pushpath.config.scene`): the
pusher sits on the object's ``-x`` face and its nominal push is ``+x``.

    d(theta, alpha) = [cos(alpha) cos(theta), cos(alpha) sin(theta), -sin(alpha)]

``theta`` (deg) turns the direction in the palm plane, positive towards
``+y``; ``alpha`` (deg) tilts it, positive *down* into the palm (the study's
down-vs-forward trade-off), negative up, away from the palm.
"""

from __future__ import annotations

import math

import numpy as np


def direction(theta_deg: float, alpha_deg: float) -> np.ndarray:
    """Unit push direction d(theta, alpha) in the palm frame (angles in deg)."""
    t, a = math.radians(theta_deg), math.radians(alpha_deg)
    return np.array([math.cos(a) * math.cos(t), math.cos(a) * math.sin(t), -math.sin(a)])


def point_velocity(linear, angular, offset) -> np.ndarray:
    """Velocity ``v + w x r`` (3,) of a rigid body's point at ``offset`` ``r`` (3,) from its
    centre, for the body's linear ``v`` and angular ``w`` velocity (3 each).

    The cross product is np.cross's arithmetic (the same bits) written out: on 3-vectors
    np.cross costs about 25 us in overhead, and the hybrid support asks every step."""
    (wx, wy, wz), (rx, ry, rz) = angular, offset
    return np.asarray(linear, float) + np.array(
        [wy * rz - wz * ry, wz * rx - wx * rz, wx * ry - wy * rx]
    )


def directions(theta_deg: np.ndarray, alpha_deg: np.ndarray) -> np.ndarray:
    """:func:`direction` of each (theta, alpha) pair (deg, shape (n,)): shape (n, 3)."""
    pairs = zip(np.asarray(theta_deg, float), np.asarray(alpha_deg, float), strict=True)
    return np.array([direction(t, a) for t, a in pairs]).reshape(-1, 3)


def push_params(displacement_mm: np.ndarray) -> tuple[float, float, float]:
    """Push parameters (theta_deg, alpha_deg, length_mm) of a cumulative displacement (mm).

    The inverse of ``length * direction(theta, alpha)``; a zero displacement
    gives (0, 0, 0).
    """
    x, y, z = (float(v) for v in displacement_mm)
    length = math.sqrt(x * x + y * y + z * z)
    if length == 0.0:
        return 0.0, 0.0, 0.0
    theta = math.degrees(math.atan2(y, x))
    alpha = math.degrees(math.asin(max(-1.0, min(1.0, -z / length))))
    return theta, alpha, length


def quat_from_z_to(axis: np.ndarray) -> tuple[float, float, float, float]:
    """Quaternion (x, y, z, w) rotating the local z axis onto the unit vector ``axis``."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    z = np.array([0.0, 0.0, 1.0])
    c = float(np.dot(z, a))
    if c > 1.0 - 1e-12:
        return (0.0, 0.0, 0.0, 1.0)
    if c < -1.0 + 1e-12:
        return (1.0, 0.0, 0.0, 0.0)
    v = np.cross(z, a)
    s = math.sqrt((1.0 + c) * 2.0)
    return (float(v[0] / s), float(v[1] / s), float(v[2] / s), s / 2.0)
