"""The study's model evolution, measured: support models, push-and-roll, objects, tag error.

Every support model (``conf/scene/support``) and every object
(``conf/scene/object``) is loaded as a config variant (:func:`variant_config`)
and given the same straight pushes (:func:`push_set`). One row per push
(:func:`run_push_set`) holds the :class:`~.result.PushResult` row and these
derived columns (units in the names):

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

from ..config import load_config
from ..config.evolution import EvolutionConfig
from ..config.scene import SceneConfig
from ..config.sensors import SensorsConfig
from .haptics import pdc
from .push import check_push_input, push
from .result import PushResult
from .vision import apriltag_errors
from .world import FINGERS, PushScene

Push = tuple[float, float, float]
"""A straight push ``(theta_deg, alpha_deg, length_mm)``."""

AXES = {"roll": "x", "pitch": "y", "yaw": "z"}
PK_NAMES = ("pk1", "pk2", "pk4")  # pusher, s1, s2 (FINGERS order)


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


def variant_config(
    overrides: Sequence[str] = (), support: str | None = None, obj: str | None = None
):
    """The composed config with the support model and/or object replaced.

    Any ``scene/support=`` or ``scene/object=`` choice in ``overrides`` is
    replaced by the requested one; every other override (e.g. a physics value)
    applies to every variant.
    """
    keep = list(overrides)
    for group, option in (("scene/support", support), ("scene/object", obj)):
        if option is not None:
            keep = [o for o in keep if not o.lstrip("+~").startswith(group + "=")]
            keep.append(f"{group}={option}")
    return load_config(keep)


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
    extra = {f"peak_{k}": float(v) for k, v in zip(PK_NAMES, peak, strict=True)}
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


def compare_supports(
    overrides: Sequence[str], supports: Sequence[str], pushes: Sequence[Push]
) -> pd.DataFrame:
    """The same pushes for every support model (object and the rest from ``overrides``)."""
    tables = []
    for support in supports:
        cfg = variant_config(overrides, support=support)
        tables.append(run_push_set(cfg.scene, cfg.sensors, pushes))
    return pd.concat(tables, ignore_index=True)


def compare_objects(
    overrides: Sequence[str],
    objects: Sequence[str],
    supports: Sequence[str],
    pushes: Sequence[Push],
) -> pd.DataFrame:
    """The same pushes for every (object, support model) pair, objects slowest."""
    tables = []
    for obj in objects:
        for support in supports:
            cfg = variant_config(overrides, support=support, obj=obj)
            tables.append(run_push_set(cfg.scene, cfg.sensors, pushes))
    return pd.concat(tables, ignore_index=True)


# --------------------------------------------------------------------------- summaries
def summarize(table: pd.DataFrame, by: Sequence[str] = ("support",)) -> pd.DataFrame:
    """Per group: pushes, grasp losses, rotation per mm, slip and peak pressures.

    Grasp losses count the invalid pushes (``valid`` False) with their reason
    codes; rotation, slip and pressures are over the valid pushes only
    (``mean_abs_yaw_per_mm`` = mean of |yaw / P_l| in deg/mm, ``max_yaw_per_mm``
    the most positive, ``min_yaw_per_mm`` the most negative). ``peak_pkN`` is
    the highest per-step PDC of any valid push; ``pkN_initial`` is ``pK'``.
    """
    rows = []
    for key, group in table.groupby(list(by), sort=False):
        key = key if isinstance(key, tuple) else (key,)
        ok = group[group.valid]
        reasons = sorted(
            itertools.chain.from_iterable(
                r.split(";") for r in group.loc[~group.valid, "reason"] if r
            )
        )
        row = dict(zip(by, key, strict=True))
        row.update(
            n_pushes=len(group),
            n_valid=len(ok),
            grasp_losses=int((~group.valid).sum()),
            loss_reasons=" ".join(f"{r}:{reasons.count(r)}" for r in sorted(set(reasons))),
            has_s2=bool(group.has_s2.iloc[0]),
        )
        for name in AXES:
            col = ok[f"{name}_per_mm"]
            row[f"mean_abs_{name}_per_mm"] = float(col.abs().mean())
            row[f"max_abs_{name}_per_mm"] = float(col.abs().max())
        row["max_yaw_per_mm"] = float(ok.yaw_per_mm.max())
        row["min_yaw_per_mm"] = float(ok.yaw_per_mm.min())
        row["mean_slip_mm"] = float(ok.slip_mm.mean())
        row["max_slip_mm"] = float(ok.slip_mm.max())
        row["mean_slip_per_mm"] = float((ok.slip_mm / ok.length_mm).mean())
        row["max_centre_shift_mm"] = float(ok.centre_shift_mm.max())
        for pk in PK_NAMES:
            row[f"peak_{pk}"] = float(ok[f"peak_{pk}"].max())
            row[f"{pk}_initial"] = float(group[f"{pk}_initial"].iloc[0])
        rows.append(row)
    return pd.DataFrame(rows)


def recommend(
    summary: pd.DataFrame, need_all_pressures: bool = True, by: str = "support"
) -> str | None:
    """The group with the largest ``mean_abs_yaw_per_mm`` among those without grasp losses.

    With ``need_all_pressures`` only models with the second support count
    (the density push experiment records ``pK = [pk1, pk2, pk4]``; without s2,
    ``pk4`` is a constant baseline). None when no group qualifies.
    """
    ok = summary[summary.grasp_losses == 0]
    if need_all_pressures:
        ok = ok[ok.has_s2]
    if ok.empty:
        return None
    return str(ok.loc[ok.mean_abs_yaw_per_mm.idxmax(), by])


def paired_difference(
    table: pd.DataFrame,
    model: str,
    reference: str,
    columns: Sequence[str] = (
        "yaw_deg",
        "pitch_deg",
        "roll_deg",
        "slip_mm",
        "peak_pk1",
        "peak_pk2",
        "peak_pk4",
    ),
    keys: Sequence[str] = ("object", "theta_deg", "alpha_deg", "length_mm"),
) -> pd.DataFrame:
    """Push by push, ``model`` beside ``reference``: ``<col>_<model>``, ``<col>_<reference>``,
    ``<col>_diff`` (model minus reference) and ``both_valid``."""
    keys = [k for k in keys if k in table]
    a = table[table.support == model].set_index(keys)
    b = table[table.support == reference].set_index(keys)
    if len(a) != len(b) or not a.index.equals(b.index):
        raise ValueError(f"{model!r} and {reference!r} were not given the same pushes")
    out = pd.DataFrame(index=a.index)
    for col in columns:
        out[f"{col}_{model}"] = a[col]
        out[f"{col}_{reference}"] = b[col]
        out[f"{col}_diff"] = a[col] - b[col]
    out["both_valid"] = a.valid & b.valid
    return out.reset_index()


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
            v = lin + np.cross(ang, s2.tip() - pos)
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
            for k, v in zip(PK_NAMES, pdc(s.contacts().tip_force_n, sensors), strict=True):
                row[k] = float(v)
        rows.append(row)

    with recording_steps(scene, record):
        result = push(scene, theta_deg, alpha_deg, length_mm)
    rows = [r for r in rows if r["t_s"] > 0]
    return pd.DataFrame(rows), result


def _yaw(quat0: np.ndarray, quat1: np.ndarray) -> float:
    rel = Rotation.from_quat(quat1) * Rotation.from_quat(quat0).inv()
    return float(np.degrees(rel.as_rotvec()[2]))


def trace_models(
    overrides: Sequence[str], supports: Sequence[str], push_: Sequence[float]
) -> pd.DataFrame:
    """:func:`trace_push` of one push for each support model, stacked with a ``support`` column."""
    theta, alpha, length = (float(v) for v in push_)
    tables = []
    for support in supports:
        cfg = variant_config(overrides, support=support)
        with PushScene(cfg.scene, cfg.sensors) as scene:
            check_push_input(cfg.scene, theta, alpha, length)
            trace, _ = trace_push(scene, theta, alpha, length)
        trace.insert(0, "support", support)
        tables.append(trace)
    return pd.concat(tables, ignore_index=True)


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


def tag_error_table(
    overrides: Sequence[str], objects: Sequence[str], poses_deg: np.ndarray
) -> pd.DataFrame:
    """AprilTag-vs-ground-truth rotation error (deg) per object and known pose.

    Uses :func:`~.vision.apriltag_errors` on each object's settled grasp.
    Columns: ``object``, ``pose``, ``true_{x,y,z}_deg``, ``tag_{x,y,z}_deg``,
    ``detected``, ``error_deg`` (NaN when the tag was missed).
    """
    rows = []
    for obj in objects:
        cfg = variant_config(overrides, obj=obj)
        with PushScene(cfg.scene, cfg.sensors) as scene:
            errors, estimates = apriltag_errors(scene, poses_deg)
        for i, (truth, est, err) in enumerate(zip(poses_deg, estimates, errors, strict=True)):
            row = {"object": obj, "pose": i}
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
    "FINGERS",
    "Push",
    "compare_objects",
    "compare_supports",
    "evolution_pushes",
    "measured_push",
    "paired_difference",
    "push_row",
    "push_set",
    "recommend",
    "recording_steps",
    "roll_pushes",
    "run_push_set",
    "scene_images",
    "summarize",
    "tag_error_table",
    "tag_poses",
    "trace_models",
    "trace_push",
    "variant_config",
]
