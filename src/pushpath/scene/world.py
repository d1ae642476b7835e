"""The in-hand push scene: build the grasp, settle it, save it, and step it.

:class:`GraspWorld` owns one pybullet ``DIRECT`` client (several scenes can
live in one process). It builds, from a :class:`~pushpath.config.scene.SceneConfig`:

* the elastic palm (soft contact), top surface at ``z = 0``;
* the object, standing centred on the palm;
* the pusher fingertip on the object's ``-x`` face, the fixed support ``s1``
  and (unless the support model has none) the second support ``s2``, each a
  capsule fingertip with mass on a :class:`~.mounts.CartesianMount`;

then lets the grasp settle for ``physics.settle_s`` and saves the state.
Every push starts from that state (:meth:`GraspWorld.reset`: ``restoreState``
then every mount command re-sent). Units: SI inside; the push API is in mm/deg.
The pushes themselves are :mod:`.push`'s (its :class:`~.push.PushScene` is this world with
push methods): this module does not know them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Self

import numpy as np
import pybullet as p

from ..config.scene import OBJECTS, SUPPORT_MODELS, SceneConfig
from ..config.sensors import SensorsConfig
from ..study import FINGERS
from . import bodies
from .diagnostics import capture_c_stdout
from .geometry import point_velocity
from .mounts import CartesianMount
from .vision import TagCamera

COLOURS = {"pusher": (0.2, 0.4, 0.9, 1.0), "s1": (0.9, 0.3, 0.2, 1.0), "s2": (0.2, 0.7, 0.3, 1.0)}


@dataclass(frozen=True)
class Contacts:
    """Contact readings at one instant. Forces in N, lengths in mm; order pusher, s1, s2.

    ``object_force_n``: summed normal force between each fingertip and the
    object; ``tip_force_n``: summed normal force on each fingertip from
    anything it touches (what a BioTac feels); ``penetration_mm``: deepest
    penetration of each fingertip into the object (0 without contact);
    ``palm_force_n`` / ``palm_sink_mm``: the object on the elastic palm. A
    missing finger (support model without s2) reads 0.
    """

    object_force_n: np.ndarray
    tip_force_n: np.ndarray
    penetration_mm: np.ndarray
    palm_force_n: float
    palm_sink_mm: float


def _check_names(scene: SceneConfig) -> None:
    if scene.object.name not in OBJECTS:
        raise ValueError(f"unknown object {scene.object.name!r}: allowed {', '.join(OBJECTS)}")
    if scene.support.name not in SUPPORT_MODELS:
        raise ValueError(
            f"unknown support model {scene.support.name!r}: allowed {', '.join(SUPPORT_MODELS)}"
        )


class GraspWorld:
    """A built, settled grasp ready for pushes (:class:`~.push.PushScene` adds them)."""

    def __init__(self, scene: SceneConfig, sensors: SensorsConfig | None = None) -> None:
        _check_names(scene)
        self.cfg = scene
        self.sensors = sensors
        self.dt = float(scene.physics.timestep_s)
        self.build_output = ""
        with capture_c_stdout() as captured:
            self.cid = p.connect(p.DIRECT)
            try:
                self._build()
                self._settle()
            except Exception:
                p.disconnect(self.cid)
                raise
        self.build_output = captured.text
        self._camera = None
        self._initial_tag = None

    # ---------------------------------------------------------------- building
    def _build(self) -> None:
        cid, ph, ob, su = self.cid, self.cfg.physics, self.cfg.object, self.cfg.support
        p.resetSimulation(physicsClientId=cid)
        p.setPhysicsEngineParameter(
            fixedTimeStep=self.dt,
            numSolverIterations=ph.solver_iterations,
            numSubSteps=0,
            deterministicOverlappingPairs=1,
            physicsClientId=cid,
        )
        p.setGravity(0.0, 0.0, -ph.gravity_m_s2, physicsClientId=cid)
        self.palm = bodies.create_palm(
            cid,
            tuple(v * 1e-3 for v in ph.palm_size_mm),
            ph.palm_friction,
            ph.palm_contact_stiffness_n_per_m,
            ph.palm_contact_damping_n_s_per_m,
        )
        self.size_m = np.array(ob.size_mm) * 1e-3
        self.object = bodies.create_object(
            cid,
            ob.shape,
            self.size_m,
            ob.mass_g * 1e-3,
            ob.lateral_friction,
            ob.spinning_friction,
            ob.rolling_friction,
            ob.contact_stiffness_n_per_m,
            ob.contact_damping_n_s_per_m,
            tag_id=self.sensors.tag_id if self.sensors else 0,
            tag_m=ob.tag_size_mm * 1e-3,
            texture_px=self.sensors.tag_texture_px if self.sensors else 400,
            z_centre=float(self.size_m[2] / 2),
        )
        height = ob.grasp_height_mm * 1e-3
        specs = [
            (
                "pusher",
                "-x",
                ph.pusher_offset_mm,
                ph.pusher_stiffness_n_per_m,
                ph.pusher_damping_ratio,
                ph.pusher_preload_mm,
            ),
            (
                "s1",
                su.s1_face,
                su.s1_offset_mm,
                su.s1_stiffness_n_per_m,
                su.damping_ratio,
                su.s1_preload_mm,
            ),
        ]
        if su.s2_kind != "none":
            k2 = su.s1_stiffness_n_per_m if su.s2_kind == "fixed" else su.spring_stiffness_n_per_m
            specs.append(
                ("s2", su.s2_face, su.s2_offset_mm, k2, su.damping_ratio, su.s2_preload_mm)
            )
        radius, length = ph.finger_radius_mm * 1e-3, ph.finger_length_mm * 1e-3
        self.mounts: dict[str, CartesianMount] = {}
        self.preload_setpoint: dict[str, np.ndarray] = {}
        for name, face, offset, k, zeta, preload in specs:
            point, normal = bodies.face_contact(ob.shape, self.size_m, face, offset * 1e-3, height)
            approach = -normal
            centre = point + normal * (radius + length / 2)
            finger = bodies.create_finger(
                cid,
                centre,
                approach,
                radius,
                length,
                ph.finger_mass_g * 1e-3,
                ph.slider_mass_g * 1e-3,
                ph.finger_friction,
                COLOURS[name],
            )
            self.mounts[name] = CartesianMount(cid, finger, k, zeta, ph.gravity_m_s2)
            self.preload_setpoint[name] = approach * preload * 1e-3
        self.hybrid = su.s2_kind == "hybrid"
        self.hybrid_gain = float(su.hybrid_gain)
        self.send_commands()

    def send_commands(self) -> None:
        """(Re-)send every command: motors off, set-points at the preload, no sleeping."""
        for name, mount in self.mounts.items():
            mount.disable_motors()
            mount.setpoint = self.preload_setpoint[name].copy()
            for link in (-1, 0, 1, 2):
                p.changeDynamics(
                    mount.finger.body,
                    link,
                    activationState=p.ACTIVATION_STATE_DISABLE_SLEEPING,
                    physicsClientId=self.cid,
                )
        p.changeDynamics(
            self.object,
            -1,
            activationState=p.ACTIVATION_STATE_DISABLE_SLEEPING,
            physicsClientId=self.cid,
        )

    def _settle(self) -> None:
        self.step(int(round(self.cfg.physics.settle_s / self.dt)))
        self.state_id = p.saveState(physicsClientId=self.cid)
        self.pos0, self.quat0 = self.object_pose()
        self.contacts0 = self.contacts()
        self.tip0 = {name: m.tip() for name, m in self.mounts.items()}

    # ---------------------------------------------------------------- stepping
    def reset(self) -> None:
        """Back to the saved initial grasp: restoreState, then re-send all commands."""
        p.restoreState(self.state_id, physicsClientId=self.cid)
        self.send_commands()
        for mount in self.mounts.values():
            mount.read()

    def step(self, n: int = 1) -> None:
        """Advance ``n`` fixed time steps, applying the mount forces before each."""
        mounts = list(self.mounts.values())
        s2 = self.mounts.get("s2") if self.hybrid else None
        for _ in range(n):
            for mount in mounts:
                mount.apply()
            if s2 is not None:
                self._hybrid_update(s2)
            p.stepSimulation(physicsClientId=self.cid)
        for mount in mounts:
            mount.read()

    def _hybrid_update(self, s2: CartesianMount) -> None:
        """P2 = -S_O2: move s2's set-point with minus the object's tangential velocity there."""
        pos, orn = p.getBasePositionAndOrientation(self.object, physicsClientId=self.cid)
        lin, ang = p.getBaseVelocity(self.object, physicsClientId=self.cid)
        v = point_velocity(lin, ang, s2.tip() - np.array(pos))
        a = s2.finger.approach
        v_t = v - a * float(np.dot(v, a))
        s2.setpoint = s2.setpoint - self.hybrid_gain * v_t * self.dt

    # ---------------------------------------------------------------- reading
    def object_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Object centre position (m) and orientation quaternion (x, y, z, w)."""
        pos, orn = p.getBasePositionAndOrientation(self.object, physicsClientId=self.cid)
        return np.array(pos), np.array(orn)

    def object_velocity(self) -> tuple[np.ndarray, np.ndarray]:
        """Object linear (m/s) and angular (rad/s) velocity."""
        lin, ang = p.getBaseVelocity(self.object, physicsClientId=self.cid)
        return np.array(lin), np.array(ang)

    def contacts(self) -> Contacts:
        """Contact forces and penetrations now (see :class:`Contacts`)."""
        cid = self.cid
        obj_f, tip_f, pen = np.zeros(3), np.zeros(3), np.zeros(3)
        for i, name in enumerate(FINGERS):
            mount = self.mounts.get(name)
            if mount is None:
                continue
            body = mount.finger.body
            for c in p.getContactPoints(bodyA=body, linkIndexA=2, physicsClientId=cid):
                tip_f[i] += c[9]
                if c[2] == self.object:
                    obj_f[i] += c[9]
                    pen[i] = max(pen[i], -c[8] * 1e3)
        palm = p.getContactPoints(bodyA=self.object, bodyB=self.palm, physicsClientId=cid)
        palm_f = float(sum(c[9] for c in palm))
        sink = max([0.0] + [-c[8] * 1e3 for c in palm])
        return Contacts(obj_f, tip_f, pen, palm_f, sink)

    def render(self) -> np.ndarray:
        """RGB image (H x W x 3, uint8) of the configured camera (needs sensors config)."""
        return self.camera().render()

    def camera(self):
        """The tag camera of this scene (built on first use)."""
        if self._camera is None:
            if self.sensors is None:
                raise ValueError("this scene was built without a SensorsConfig: no camera")
            top = self.pos0 + np.array(p.getMatrixFromQuaternion(self.quat0)).reshape(
                3, 3
            ) @ np.array([0.0, 0.0, self.size_m[2] / 2])
            self._camera = TagCamera(
                self.cid, self.sensors, top, self.cfg.object.tag_size_mm * 1e-3
            )
        return self._camera

    def close(self) -> None:
        """Disconnect the pybullet client."""
        if getattr(self, "cid", None) is not None and p.isConnected(self.cid):
            p.disconnect(self.cid)
        self.cid = None

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:  # pragma: no cover - best effort
        try:
            self.close()
        except Exception:
            pass
