"""Compliant Cartesian fingertip mounts: explicit spring-dampers applied as joint forces.

Each fingertip rides on three prismatic joints along the world axes. Every
simulation step the mount computes, per axis,

    F = k (q_set - q) - c dq/dt  (+ m_tip g on the z axis: gravity compensation)

and sends it with ``TORQUE_CONTROL`` (pybullet clears joint forces after each
step, so they are re-sent every step). The default velocity motors are
disabled: a ``POSITION_CONTROL`` servo would be a force-capped spring whose
contact forces are set by the motor cap, not by physics. The damping ``c`` is
``2 zeta sqrt(k m)`` with the moving mass of each axis. The mount holds the
fingertip's orientation (a Cartesian stage): no rotational compliance.
"""

from __future__ import annotations

import numpy as np
import pybullet as p

from .bodies import FingerBody

JOINTS = [0, 1, 2]


class CartesianMount:
    """Spring-damper mount of one fingertip. Set-points and positions are metres, per axis."""

    def __init__(
        self, cid: int, finger: FingerBody, stiffness: float, damping_ratio: float, gravity: float
    ) -> None:
        self.cid = cid
        self.finger = finger
        self.k = float(stiffness)
        self.c = 2.0 * damping_ratio * np.sqrt(self.k * finger.axis_masses_kg)
        self.gravity_comp = np.array([0.0, 0.0, finger.tip_mass_kg * gravity])
        self.setpoint = np.zeros(3)
        self.q = np.zeros(3)
        self.dq = np.zeros(3)

    def disable_motors(self) -> None:
        """Switch off pybullet's default joint velocity motors (re-send after restoreState)."""
        p.setJointMotorControlArray(
            self.finger.body,
            JOINTS,
            p.VELOCITY_CONTROL,
            forces=[0.0, 0.0, 0.0],
            physicsClientId=self.cid,
        )

    def read(self) -> None:
        """Read joint positions (m) and velocities (m/s)."""
        states = p.getJointStates(self.finger.body, JOINTS, physicsClientId=self.cid)
        self.q = np.array([s[0] for s in states])
        self.dq = np.array([s[1] for s in states])

    def spring_force(self) -> np.ndarray:
        """Spring part k (q_set - q) of the mount force, N (world axes), at the last read."""
        return self.k * (self.setpoint - self.q)

    def apply(self) -> np.ndarray:
        """Read the joints, send this step's spring-damper force; returns it (N)."""
        self.read()
        force = self.k * (self.setpoint - self.q) - self.c * self.dq + self.gravity_comp
        p.setJointMotorControlArray(
            self.finger.body,
            JOINTS,
            p.TORQUE_CONTROL,
            forces=force.tolist(),
            physicsClientId=self.cid,
        )
        return force

    def centre(self) -> np.ndarray:
        """Fingertip capsule centre in the world, m (at the last read)."""
        return self.finger.base_m + self.q

    def tip(self) -> np.ndarray:
        """The fingertip's contact point (end of the capsule along the approach), m."""
        return self.centre() + self.finger.approach * self.finger.tip_reach_m
