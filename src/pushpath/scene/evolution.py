"""The study's model evolution, measured on one scene: pushes, traces, tag error, images.

The step :mod:`pushpath.steps.evolution` gives every support model
(``conf/scene/support``) and every object (``conf/scene/object``) the same
straight pushes (:func:`push_set`). One row per push (:func:`run_push_set`)
holds the :class:`~.result.PushResult` row and these derived columns (units in
the names):

* ``yaw_per_mm``, ``pitch_per_mm``, ``roll_per_mm``: the visual ``V_r``
  components (configured source; deg) divided by the push length ``P_l`` (mm);
* ``slip_s1_mm``, ``slip_s2_mm``: tangential sliding of the object over each
  support fingertip at its contact (the object's material point that touched
  the fingertip, minus the fingertip's own displacement, with the component
  along the finger's approach removed), ``slip_mm`` the larger of the two;
* ``centre_shift_mm``: the object centre's displacement in the palm plane;
* ``peak_pk1/pk2/pk4``: the highest noise-free PDC of each fingertip at any
  simulation step of the push (``pk1..pk4`` are the readings after the settle);
* ``grasp_lost``: ``not valid`` (the reason codes are in ``reason``).

The pushes themselves run through the scene's own :func:`~.push.push`
(a per-step recorder only reads contacts), so every row is bit-identical to
``scene.push`` and to the density push experiment's pushes.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterable, Sequence
from contextlib import contextmanager

import numpy as np
import pandas as pd
import pybullet as p
from scipy.spatial.transform import Rotation

from ..config.evolution import EvolutionConfig
from ..config.scene import SceneConfig
from ..config.sensors import SensorsConfig
from ..study import HAPTIC
from .geometry import point_velocity
from .haptics import pdc
from .push import PushScene, check_push_input, push
from .result import PushResult
from .vision import apriltag_errors

Push = tuple[float, float, float]
"""A straight push ``(theta_deg, alpha_deg, length_mm)``."""

AXES = {"roll": "x", "pitch": "y", "yaw": "z"}


# --------------------------------------------------------------------------- configs and pushes
def push_set(
    thetas_deg: Iterable[float], alphas_deg: Iterable[float], lengths_mm: Iterable[float]
) -> list[Push]:
    """Every ``(theta, alpha, P_l)`` of the product (deg, deg, mm), theta slowest."""
    return [
        (float(t), float(a), float(length))
        for t, a, length in itertools.product(thetas_deg, alphas_deg, lengths_mm)
    ]


def evolution_pushes(ev: EvolutionConfig) -> list[Push]:
    """The push set every support model and object gets."""
    return push_set(ev.thetas_deg, ev.alphas_deg, ev.lengths_mm)


def roll_pushes(ev: EvolutionConfig) -> list[Push]:
    """The push-and-roll alpha sweep: ``roll_theta_deg`` x ``roll_alphas_deg`` x lengths."""
    return push_set([ev.roll_theta_deg], ev.roll_alphas_deg, ev.lengths_mm)


# --------------------------------------------------------------------------- one push, measured
@contextmanager
def recording_steps(scene: PushScene, record: Callable[[PushScene, int], None]):
    """Within the block, ``scene.step(n)`` runs n single steps and calls ``record(scene, i)``.

    ``i`` counts the steps since the block began (1 after the first). Single
    steps give the same physics as ``step(n)`` (the loop is the same; only
    joint reads are added), so a push run inside is bit-identical.
    """
    original = scene.step
    count = 0

    def step(n: int = 1) -> None:
        nonlocal count
        for _ in range(n):
            original(1)
            count += 1
            record(scene, count)

    scene.step = step
    try:
        yield
    finally:
        del scene.step  # back to the class's method


def _contact_slip_mm(scene: PushScene, name: str) -> float:
    """Tangential slide of the object over support ``name`` since the grasp was saved, mm."""
    if name not in scene.mounts:
        return math.nan
    mount = scene.mounts[name]
    c0 = scene.tip0[name]
    pos, quat = scene.object_pose()
    rel = Rotation.from_quat(quat) * Rotation.from_quat(scene.quat0).inv()
    material = pos + rel.apply(c0 - scene.pos0)  # where the touched point of the object is now
    slide = (material - c0) - (mount.tip() - c0)
    a = mount.finger.approach
    slide = slide - a * float(np.dot(slide, a))
    return float(np.linalg.norm(slide) * 1e3)


def measured_push(
    scene: PushScene, theta_deg: float, alpha_deg: float, length_mm: float
) -> tuple[PushResult, dict[str, float]]:
    """``scene.push`` (identical result) plus peak pressures and contact slips.

    Returns the :class:`PushResult` and a dict with ``peak_pk1/pk2/pk4``
    (highest noise-free PDC during the push and settle, counts; a missing
    finger reads the baseline), ``slip_s1_mm``, ``slip_s2_mm`` (NaN without
    s2) and ``slip_mm`` (their maximum).
    """
    sensors = scene.sensors
    if sensors is None:
        raise ValueError("measured_push needs a scene built with a SensorsConfig (pressures)")
    check_push_input(scene.cfg, theta_deg, alpha_deg, length_mm)
    peak = np.full(3, -np.inf)

    def record(s: PushScene, _: int) -> None:
        nonlocal peak
        peak = np.maximum(peak, pdc(s.contacts().tip_force_n, sensors))

    with recording_steps(scene, record):
        result = push(scene, theta_deg, alpha_deg, length_mm)
    if not np.all(np.isfinite(peak)):  # a zero-length push still settles; guard anyway
        peak = pdc(scene.contacts().tip_force_n, sensors)
    slips = {f"slip_{n}_mm": _contact_slip_mm(scene, n) for n in ("s1", "s2")}
    extra = {f"peak_{k}": float(v) for k, v in zip(HAPTIC, peak, strict=True)}
    extra.update(slips)
    extra["slip_mm"] = float(np.nanmax(list(slips.values())))
    return result, extra


def push_row(result: PushResult, extra: dict[str, float]) -> dict:
    """One table row: the result's row, the derived columns of the module doc, ``extra``."""
    row = result.as_row()
    length = result.length_mm
    for name, axis in AXES.items():
        value = row[f"visual_rotvec_{axis}_deg"]
        row[f"{name}_deg"] = value
        row[f"{name}_per_mm"] = value / length if length > 0 else math.nan
    row["centre_shift_mm"] = float(math.hypot(row["displacement_x_mm"], row["displacement_y_mm"]))
    row["grasp_lost"] = not result.valid
    row.update(extra)
    return row


def run_push_set(
    scene_cfg: SceneConfig, sensors_cfg: SensorsConfig, pushes: Sequence[Push]
) -> pd.DataFrame:
    """One row per push (in order) on one scene; columns as in the module doc.

    Every push is range-checked before the first one runs (a bad push set
    fails at once, naming the allowed range). Adds ``support``, ``object``
    and ``has_s2`` (whether the model has the second support, i.e. ``pk4``).
    """
    pushes = [tuple(float(v) for v in push_) for push_ in pushes]
    for theta, alpha, length in pushes:
        check_push_input(scene_cfg, theta, alpha, length)
    rows = []
    with PushScene(scene_cfg, sensors_cfg) as scene:
        for theta, alpha, length in pushes:
            rows.append(push_row(*measured_push(scene, theta, alpha, length)))
    table = pd.DataFrame(rows)
    table.insert(0, "object", scene_cfg.object.name)
    table.insert(0, "support", scene_cfg.support.name)
    table["has_s2"] = scene_cfg.support.s2_kind != "none"
    return table


# --------------------------------------------------------------------------- one push, traced
def trace_push(
    scene: PushScene, theta_deg: float, alpha_deg: float, length_mm: float
) -> tuple[pd.DataFrame, PushResult]:
    """A push recorded step by step (the result is identical to ``scene.push``).

    Columns: ``t_s``, ``phase`` (push / settle), ``yaw_deg`` (ground truth),
    ``pusher_setpoint_x_mm``, the s2 set-point's and fingertip's displacement
    since the grasp (``s2_setpoint_{x,y,z}_mm``, ``s2_tip_{x,y,z}_mm``; NaN
    without s2), ``s2_contact_speed_mm_s`` (the object's tangential velocity
    at s2's fingertip, the velocity the hybrid model opposes), and the
    noise-free pressures ``pk1, pk2, pk4``.
    """
    rows: list[dict] = []
    speed = scene.cfg.physics.push_speed_mm_s
    n_push = int(math.ceil(length_mm / (speed * scene.dt) - 1e-9)) if length_mm > 0 else 0
    sensors = scene.sensors

    def record(s: PushScene, i: int) -> None:
        pos, quat = s.object_pose()
        row = {
            "t_s": i * s.dt,
            "phase": "push" if i <= n_push else "settle",
            "yaw_deg": _yaw(s.quat0, quat),
            "pusher_setpoint_x_mm": float(
                (s.mounts["pusher"].setpoint[0] - s.preload_setpoint["pusher"][0]) * 1e3
            ),
        }
        s2 = s.mounts.get("s2")
        if s2 is not None:
            set_d = (s2.setpoint - s.preload_setpoint["s2"]) * 1e3
            tip_d = (s2.tip() - s.tip0["s2"]) * 1e3
            lin, ang = s.object_velocity()
            v = point_velocity(lin, ang, s2.tip() - pos)
            a = s2.finger.approach
            v_t = v - a * float(np.dot(v, a))
            contact_speed = float(np.linalg.norm(v_t) * 1e3)
        else:
            set_d = tip_d = np.full(3, np.nan)
            contact_speed = math.nan
        for j, axis in enumerate("xyz"):
            row[f"s2_setpoint_{axis}_mm"] = float(set_d[j])
            row[f"s2_tip_{axis}_mm"] = float(tip_d[j])
        row["s2_contact_speed_mm_s"] = contact_speed
        if sensors is not None:
            for k, v in zip(HAPTIC, pdc(s.contacts().tip_force_n, sensors), strict=True):
                row[k] = float(v)
        rows.append(row)

    with recording_steps(scene, record):
        result = push(scene, theta_deg, alpha_deg, length_mm)
    rows = [r for r in rows if r["t_s"] > 0]
    return pd.DataFrame(rows), result


def _yaw(quat0: np.ndarray, quat1: np.ndarray) -> float:
    rel = Rotation.from_quat(quat1) * Rotation.from_quat(quat0).inv()
    return float(np.degrees(rel.as_rotvec()[2]))


# --------------------------------------------------------------------------- vision
def tag_poses(ev: EvolutionConfig) -> np.ndarray:
    """Known object rotations (n x 3 rotation vectors, deg) for the AprilTag check.

    Each angle of ``tag_angles_deg`` about roll, pitch and yaw singly, then
    ``tag_random_poses`` rotations uniform in ``+-tag_random_max_deg`` per
    component (seeded by ``tag_seed``).
    """
    single = [np.eye(3)[i] * angle for angle in ev.tag_angles_deg for i in range(3)]
    rng = np.random.default_rng(ev.tag_seed)
    random = rng.uniform(
        -ev.tag_random_max_deg, ev.tag_random_max_deg, size=(ev.tag_random_poses, 3)
    )
    return np.vstack([np.array(single).reshape(-1, 3), random])


def tag_error_table(scene: PushScene, poses_deg: np.ndarray) -> pd.DataFrame:
    """AprilTag-vs-ground-truth rotation error (deg) of the scene's object at known poses.

    Uses :func:`~.vision.apriltag_errors` on the settled grasp. Columns: ``pose``,
    ``true_{x,y,z}_deg``, ``tag_{x,y,z}_deg``, ``detected``, ``error_deg`` (NaN when the tag
    was missed).
    """
    errors, estimates = apriltag_errors(scene, poses_deg)
    rows = []
    for i, (truth, est, err) in enumerate(zip(poses_deg, estimates, errors, strict=True)):
        row = {"pose": i}
        for j, axis in enumerate("xyz"):
            row[f"true_{axis}_deg"] = float(truth[j])
        for j, axis in enumerate("xyz"):
            row[f"tag_{axis}_deg"] = float(est[j])
        row["detected"] = bool(np.isfinite(err))
        row["error_deg"] = float(err)
        rows.append(row)
    return pd.DataFrame(rows)


def scene_images(
    scene: PushScene,
    overview_px: tuple[int, int] = (640, 480),
) -> dict[str, np.ndarray | None]:
    """Images of the settled grasp: the tag camera's view and an oblique overview.

    ``tag_camera``: the configured camera's RGB image (what the AprilTag
    pipeline sees); ``tag_corners``: the detected tag corners (4 x 2 px) or
    None; ``overview``: TinyRenderer image from above the hand, showing the
    pusher (blue), the fixed support s1 (red) and s2 (green).
    """
    scene.reset()
    camera = scene.camera()
    rgb = camera.render()
    corners = camera.detect(rgb)
    w, h = overview_px
    target = scene.pos0.tolist()
    view = p.computeViewMatrixFromYawPitchRoll(
        target, 0.22, yaw=-130.0, pitch=-45.0, roll=0.0, upAxisIndex=2, physicsClientId=scene.cid
    )
    proj = p.computeProjectionMatrixFOV(45.0, w / h, 0.01, 2.0, physicsClientId=scene.cid)
    _, _, rgba, _, _ = p.getCameraImage(
        w,
        h,
        view,
        proj,
        renderer=p.ER_TINY_RENDERER,
        flags=p.ER_NO_SEGMENTATION_MASK,
        physicsClientId=scene.cid,
    )
    overview = np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)[:, :, :3].copy()
    return {"tag_camera": rgb, "tag_corners": corners, "overview": overview}


__all__ = [
    "AXES",
    "Push",
    "evolution_pushes",
    "measured_push",
    "push_row",
    "push_set",
    "recording_steps",
    "roll_pushes",
    "run_push_set",
    "scene_images",
    "tag_error_table",
    "tag_poses",
    "trace_push",
]
