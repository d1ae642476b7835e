"""Push execution: straight pushes and multi-segment push paths from the saved grasp.

A push ``P = [theta, alpha, P_l]`` moves the pusher's mount set-point by
``P_l`` (mm) along ``d(theta, alpha)`` (see :mod:`.geometry`) at
``physics.push_speed_mm_s``, starting from the saved initial grasp (restore,
re-send all commands); after ``physics.push_settle_s`` with the set-point
held, the result is measured. ``P_l`` is the commanded set-point travel, as
for a position-commanded robot finger; the fingertip itself moves less by the
mount's compliance (reported as ``pusher_tip_mm``).

A push path is a list of directions ``(theta, alpha)`` (deg) each followed for
``step_mm``; the set-point moves piecewise linearly through the waypoints.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..config.scene import SceneConfig
from ..study import FINGERS
from . import validity
from .geometry import direction, push_params
from .haptics import noise_rng, pdc
from .result import PushResult
from .vision import NAN3, relative_rotvec_deg, rotvec_deg
from .world import GraspWorld


def check_push_input(
    cfg: SceneConfig, theta_deg: float, alpha_deg: float, length_mm: float
) -> None:
    """Raise ValueError naming the allowed range for an out-of-range push."""
    ph = cfg.physics
    for name, value, (low, high) in (
        ("theta_deg", theta_deg, ph.theta_range_deg),
        ("alpha_deg", alpha_deg, ph.alpha_range_deg),
    ):
        if not (isinstance(value, (int, float)) and math.isfinite(value)):
            raise ValueError(f"{name}={value!r} must be a finite number in [{low}, {high}] deg")
        if not low <= value <= high:
            raise ValueError(f"{name}={value} is outside the configured range [{low}, {high}] deg")
    if not (isinstance(length_mm, (int, float)) and math.isfinite(length_mm)):
        raise ValueError(f"length_mm={length_mm!r} must be a finite number of mm")
    if not 0.0 <= length_mm <= ph.max_length_mm:
        raise ValueError(
            f"length_mm={length_mm} is outside the allowed range [0, {ph.max_length_mm}] mm"
        )


class PushExecution:
    """Drives the pusher's set-point through a sequence of moves, continuing the simulation.

    ``start()`` restores the initial grasp; ``move(delta_mm)`` moves the
    set-point by a displacement (mm, palm frame) at the push speed;
    ``settle()`` holds it; ``measure()`` reads the result. The environment
    uses this directly; :func:`push` and :func:`push_path` wrap it.
    """

    def __init__(self, scene: GraspWorld) -> None:
        self.scene = scene
        self.steps = 0
        self.displacement_mm = np.zeros(3)
        self.segment_rotvecs: list[np.ndarray] = []
        self.directions: list[tuple[float, float]] = []

    def start(self) -> PushExecution:
        self.scene.reset()
        self.steps = 0
        self.displacement_mm = np.zeros(3)
        self.segment_rotvecs = []
        self.directions = []
        return self

    def move(self, delta_mm: np.ndarray, direction_deg: tuple[float, float] | None = None) -> None:
        """Move the pusher set-point by ``delta_mm`` (palm frame) at the configured speed."""
        scene = self.scene
        delta = np.asarray(delta_mm, dtype=float)
        length = float(np.linalg.norm(delta))
        speed = scene.cfg.physics.push_speed_mm_s
        n = int(math.ceil(length / (speed * scene.dt) - 1e-9)) if length > 0 else 0
        pusher = scene.mounts["pusher"]
        start = scene.preload_setpoint["pusher"] + self.displacement_mm * 1e-3
        for k in range(1, n + 1):
            pusher.setpoint = start + delta * 1e-3 * (k / n)
            scene.step(1)
        pusher.setpoint = start + delta * 1e-3
        self.steps += n
        self.displacement_mm = self.displacement_mm + delta
        self.directions.append(
            direction_deg if direction_deg is not None else push_params(delta)[:2]
        )
        pos, quat = scene.object_pose()
        self.segment_rotvecs.append(rotvec_deg(scene.quat0, quat))

    def settle(self) -> None:
        n = int(round(self.scene.cfg.physics.push_settle_s / self.scene.dt))
        self.scene.step(n)
        self.steps += n

    def measure(self, step_mm: float, noise_key: Sequence[float] = ()) -> PushResult:
        """Read the scene now into a :class:`PushResult` (no stepping)."""
        scene = self.scene
        pos, quat = scene.object_pose()
        lin, ang = scene.object_velocity()
        finite = bool(
            np.all(np.isfinite(pos))
            and np.all(np.isfinite(quat))
            and np.all(np.isfinite(lin))
            and np.all(np.isfinite(ang))
        )
        true_rv = rotvec_deg(scene.quat0, quat) if finite else NAN3.copy()
        disp = (pos - scene.pos0) * 1e3
        contacts = scene.contacts()
        theta, alpha, length = push_params(self.displacement_mm)
        sensors = scene.sensors
        visual, detected, source = true_rv, finite, "ground_truth"
        if sensors is not None and sensors.visual_source == "apriltag":
            source = "apriltag"
            visual, detected = self._tag_rotvec()
        if sensors is not None:
            key = (theta, alpha, length, float(len(self.directions)), *noise_key)
            pk = pdc(contacts.tip_force_n, sensors, noise_rng(sensors, key))
            pk0 = pdc(scene.contacts0.tip_force_n, sensors)
        else:
            pk, pk0 = NAN3.copy(), NAN3.copy()
        mount_f = np.zeros((3, 3))
        for i, name in enumerate(FINGERS):
            if name in scene.mounts:
                mount_f[i] = scene.mounts[name].spring_force()
        tip = (scene.mounts["pusher"].tip() - scene.tip0["pusher"]) * 1e3
        valid, reason = validity.check(
            scene.cfg,
            has_s2="s2" in scene.mounts,
            object_force_n=contacts.object_force_n,
            penetration_mm=contacts.penetration_mm,
            displacement_mm=disp,
            rotvec_deg=true_rv,
            speed_m_s=float(np.linalg.norm(lin)),
            finite=finite,
        )
        return PushResult(
            theta_deg=theta,
            alpha_deg=alpha,
            length_mm=length,
            path_deg=tuple((float(t), float(a)) for t, a in self.directions),
            step_mm=float(step_mm),
            visual_rotvec_deg=np.asarray(visual, float),
            visual_detected=bool(detected),
            visual_source=source,
            true_rotvec_deg=true_rv,
            segment_rotvec_deg=np.array(self.segment_rotvecs).reshape(-1, 3),
            displacement_mm=disp,
            haptic_pdc=pk,
            haptic_pdc_initial=pk0,
            object_force_n=contacts.object_force_n,
            mount_force_n=mount_f,
            pusher_tip_mm=tip,
            max_penetration_mm=float(np.max(contacts.penetration_mm)),
            palm_sink_mm=contacts.palm_sink_mm,
            valid=valid,
            reason=reason,
            steps=self.steps,
        )

    def _tag_rotvec(self) -> tuple[np.ndarray, bool]:
        scene = self.scene
        camera = scene.camera()
        if scene._initial_tag is None:
            # the initial tag pose, from the saved grasp (rendered once per scene)
            with _SavedState(scene):
                scene.reset()
                r0 = camera.tag_rotation_world()
            scene._initial_tag = (r0,)
        (r0,) = scene._initial_tag
        r1 = camera.tag_rotation_world()
        if r0 is None or r1 is None:
            return NAN3.copy(), False
        return relative_rotvec_deg(r0, r1), True


class _SavedState:
    """Keep the current simulation state across a block (saveState/restoreState)."""

    def __init__(self, scene: GraspWorld) -> None:
        self.scene = scene

    def __enter__(self) -> None:
        import pybullet as p

        self.state = p.saveState(physicsClientId=self.scene.cid)

    def __exit__(self, *exc) -> None:
        import pybullet as p

        p.restoreState(self.state, physicsClientId=self.scene.cid)
        p.removeState(self.state, physicsClientId=self.scene.cid)


def push(
    scene: GraspWorld, theta_deg: float, alpha_deg: float, length_mm: float, repeat: int = 0
) -> PushResult:
    """One straight push ``P = [theta, alpha, P_l]`` from the saved grasp.

    Args:
        theta_deg: direction in the palm plane, deg (+ towards +y), within
            ``physics.theta_range_deg``.
        alpha_deg: tilt, deg (+ down into the palm), within ``physics.alpha_range_deg``.
        length_mm: set-point travel P_l, mm, in ``[0, physics.max_length_mm]``.
        repeat: index of a repeated push; the physics is the same, the seeded
            sensor noise differs (the noise key includes it when > 0).

    Raises ValueError for out-of-range input; a push that breaks the grasp is
    returned with ``valid=False`` and a reason.
    """
    check_push_input(scene.cfg, theta_deg, alpha_deg, length_mm)
    run = PushExecution(scene).start()
    run.move(
        direction(theta_deg, alpha_deg) * float(length_mm),
        direction_deg=(float(theta_deg), float(alpha_deg)),
    )
    run.settle()
    result = run.measure(step_mm=float(length_mm), noise_key=(float(repeat),) if repeat else ())
    # report the commanded parameters exactly (a zero-length push keeps its direction)
    return _with_params(result, float(theta_deg), float(alpha_deg), float(length_mm))


def push_path(
    scene: GraspWorld, directions_deg: Sequence[tuple[float, float]], step_mm: float
) -> PushResult:
    """A multi-segment push: each ``(theta_deg, alpha_deg)`` followed for ``step_mm`` mm.

    Every direction must be within the configured angle ranges; the total
    travel ``len(directions) * step_mm`` within ``physics.max_length_mm``.
    ``segment_rotvec_deg`` holds the ground-truth V_r at each segment's end.
    """
    directions_deg = [tuple(d) for d in directions_deg]
    if not directions_deg:
        raise ValueError("push_path needs at least one direction (theta_deg, alpha_deg)")
    for theta, alpha in directions_deg:
        check_push_input(scene.cfg, theta, alpha, 0.0)
    if not (math.isfinite(step_mm) and step_mm >= 0):
        raise ValueError(f"step_mm={step_mm!r} must be a finite length >= 0 mm")
    total = step_mm * len(directions_deg)
    if total > scene.cfg.physics.max_length_mm:
        raise ValueError(
            f"path length {total} mm exceeds physics.max_length_mm="
            f"{scene.cfg.physics.max_length_mm} mm"
        )
    run = PushExecution(scene).start()
    for theta, alpha in directions_deg:
        run.move(direction(theta, alpha) * step_mm, direction_deg=(float(theta), float(alpha)))
    run.settle()
    return run.measure(step_mm=step_mm)


def _with_params(result: PushResult, theta: float, alpha: float, length: float) -> PushResult:
    from dataclasses import replace

    return replace(result, theta_deg=theta, alpha_deg=alpha, length_mm=length)


class PushScene(GraspWorld):
    """A built, settled grasp with its pushes: :class:`~.world.GraspWorld` plus
    :func:`push` and :func:`push_path` as methods (units: mm, deg)."""

    def push(
        self, theta_deg: float, alpha_deg: float, length_mm: float, repeat: int = 0
    ) -> PushResult:
        """One straight push from the saved grasp (deg, deg, mm): see :func:`push`."""
        return push(self, theta_deg, alpha_deg, length_mm, repeat)

    def push_path(
        self, directions_deg: Sequence[tuple[float, float]], step_mm: float
    ) -> PushResult:
        """A multi-segment push (list of (theta, alpha) deg, step mm): see :func:`push_path`."""
        return push_path(self, directions_deg, step_mm)
