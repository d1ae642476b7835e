"""Visual feature V_r: the object's rotation since the push start, as a rotation vector (deg).

Convention: ``R_rel = R(t) R(0)^T`` in the palm (world) frame, and
``V_r = degrees(axis * angle)`` of ``R_rel``. Its components are about the palm
axes: ``V_r = [roll (about x, the push axis), pitch (about y), yaw (about z,
the palm normal)]``, right-handed (positive yaw turns +x towards +y, i.e.
counter-clockwise seen from above the palm).

Two sources: :func:`rotvec_deg` on the simulator's ground-truth quaternions,
and :class:`TagCamera`, the AprilTag pipeline: the object's top face carries a
36h11 tag (a textured mesh quad, see :mod:`.bodies`), rendered by pybullet's
TinyRenderer through a pinhole camera with known intrinsics and extrinsics,
detected with ``cv2.aruco``'s AprilTag 36h11 dictionary and posed with
``cv2.solvePnP(SOLVEPNP_IPPE_SQUARE)``. With ``R_ct`` the tag in the camera
frame and ``R_wc`` the camera in the world, ``R_rel = R_wc R_ct(t) R_ct(0)^T
R_wc^T``, the same convention. A missed detection gives NaN and
``detected=False``, never a zero rotation.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
import pybullet as p
from scipy.spatial.transform import Rotation

from ..config.sensors import SensorsConfig
from .bodies import TAG_DICTIONARY

NAN3 = np.full(3, np.nan)


def rotvec_deg(quat0: np.ndarray, quat1: np.ndarray) -> np.ndarray:
    """Rotation vector (deg, world frame) taking orientation ``quat0`` to ``quat1`` (x,y,z,w)."""
    rel = Rotation.from_quat(quat1) * Rotation.from_quat(quat0).inv()
    return np.degrees(rel.as_rotvec())


def relative_rotvec_deg(r_world_0: np.ndarray, r_world_1: np.ndarray) -> np.ndarray:
    """Rotation vector (deg) of ``R1 R0^T`` for two 3x3 world rotation matrices."""
    return np.degrees(Rotation.from_matrix(r_world_1 @ r_world_0.T).as_rotvec())


class TagCamera:
    """Pinhole camera over the object's top face that renders, detects and poses the tag.

    ``target_m`` is the top-face centre at the initial pose (world, m); the
    camera sits ``camera_distance_mm`` from it, tilted ``camera_tilt_deg``
    from straight down about the palm y axis, with the palm's +x up in the image.
    """

    def __init__(
        self, cid: int, sensors: SensorsConfig, target_m: np.ndarray, tag_size_m: float
    ) -> None:
        self.cid = cid
        self.cfg = sensors
        self.w, self.h = int(sensors.image_width_px), int(sensors.image_height_px)
        self.supersample = int(sensors.supersample)
        tilt = math.radians(sensors.camera_tilt_deg)
        dist = sensors.camera_distance_mm * 1e-3
        self.target = np.asarray(target_m, float)
        self.eye = self.target + dist * np.array([-math.sin(tilt), 0.0, math.cos(tilt)])
        up = np.array([math.cos(tilt), 0.0, math.sin(tilt)])  # image up = palm +x, tilted
        self.view = p.computeViewMatrix(self.eye.tolist(), self.target.tolist(), up.tolist())
        self.K = np.array(
            [
                [sensors.fx_px, 0.0, sensors.cx_px],
                [0.0, sensors.fy_px, sensors.cy_px],
                [0.0, 0.0, 1.0],
            ]
        )
        self.projection = self._projection()
        v = np.array(self.view).reshape(4, 4).T  # world -> OpenGL camera
        r_gl_w = v[:3, :3]
        r_cv_w = np.diag([1.0, -1.0, -1.0]) @ r_gl_w  # OpenCV camera: x right, y down, z ahead
        self.r_wc = r_cv_w.T  # camera (OpenCV) axes in the world
        s = tag_size_m / 2
        # aruco corner order: top-left, top-right, bottom-right, bottom-left of the marker image
        self.object_points = np.array([[-s, s, 0.0], [s, s, 0.0], [s, -s, 0.0], [-s, -s, 0.0]])
        dictionary = cv2.aruco.getPredefinedDictionary(TAG_DICTIONARY)
        params = cv2.aruco.DetectorParameters()
        params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_APRILTAG
        self.detector = cv2.aruco.ArucoDetector(dictionary, params)

    def _projection(self) -> list[float]:
        """OpenGL projection (column-major) reproducing fx, fy, cx, cy (OpenCV convention)."""
        c, n, f = self.cfg, self.cfg.near_mm * 1e-3, self.cfg.far_mm * 1e-3
        m = np.zeros((4, 4))
        # NDC is resolution-free: the same matrix serves the supersampled render
        m[0, 0] = 2.0 * c.fx_px / self.w
        m[0, 2] = 1.0 - 2.0 * (c.cx_px + 0.5) / self.w
        m[1, 1] = 2.0 * c.fy_px / self.h
        m[1, 2] = 2.0 * (c.cy_px + 0.5) / self.h - 1.0
        m[2, 2] = -(f + n) / (f - n)
        m[2, 3] = -2.0 * f * n / (f - n)
        m[3, 2] = -1.0
        return m.T.reshape(-1).tolist()

    def render(self) -> np.ndarray:
        """RGB image (H x W x 3, uint8) from TinyRenderer.

        With ``supersample = s > 1`` the scene is rendered at ``s`` times the
        resolution (intrinsics scaled to match) and area-averaged down, which
        anti-aliases the tag's edges; the result has the configured intrinsics.
        """
        s = self.supersample
        w, h = self.w * s, self.h * s
        _, _, rgba, _, _ = p.getCameraImage(
            w,
            h,
            self.view,
            self.projection,
            renderer=p.ER_TINY_RENDERER,
            flags=p.ER_NO_SEGMENTATION_MASK,
            physicsClientId=self.cid,
        )
        rgb = np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)[:, :, :3]
        if s > 1:
            rgb = cv2.resize(rgb, (self.w, self.h), interpolation=cv2.INTER_AREA)
        return np.ascontiguousarray(rgb)

    def detect(self, rgb: np.ndarray) -> np.ndarray | None:
        """The configured tag's 4 corners (4 x 2 px), or None when it is not found."""
        gray = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
        corners, ids, _ = self.detector.detectMarkers(gray)
        if ids is None:
            return None
        for c, i in zip(corners, ids.reshape(-1), strict=True):
            if int(i) == self.cfg.tag_id:
                return c.reshape(4, 2).astype(np.float64)
        return None

    def tag_pose(self, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """Tag pose in the camera frame (R_ct 3x3, t_ct in m) by IPPE_SQUARE, or None."""
        corners = self.detect(rgb)
        if corners is None:
            return None
        ok, rvec, tvec = cv2.solvePnP(
            self.object_points, corners, self.K, None, flags=cv2.SOLVEPNP_IPPE_SQUARE
        )
        if not ok:
            return None
        return cv2.Rodrigues(rvec)[0], tvec.reshape(3)

    def tag_rotation_world(self, rgb: np.ndarray | None = None) -> np.ndarray | None:
        """The tag's orientation in the world, ``R_wc R_ct`` (3x3), or None when missed."""
        pose = self.tag_pose(self.render() if rgb is None else rgb)
        if pose is None:
            return None
        return self.r_wc @ pose[0]


def apriltag_errors(scene, rotations_deg: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Tracking error of the tag pipeline over known object rotations.

    For each rotation vector (deg, world frame, about the object's centre) the
    object is posed at ``R * R0`` (same centre), rendered, and its V_r from the
    tag is compared with the truth. Returns ``(errors_deg, estimates_deg)``:
    the angle of ``R_est^T R_true`` per pose (NaN when missed) and the tag V_r
    (n x 3, NaN rows when missed). The scene is reset afterwards.
    """
    camera = scene.camera()
    scene.reset()
    r0 = camera.tag_rotation_world()
    if r0 is None:
        raise RuntimeError("the tag is not visible in the initial grasp")
    errors, estimates = [], []
    q0 = Rotation.from_quat(scene.quat0)
    for rv in np.asarray(rotations_deg, float).reshape(-1, 3):
        truth = Rotation.from_rotvec(np.radians(rv))
        p.resetBasePositionAndOrientation(
            scene.object,
            scene.pos0.tolist(),
            (truth * q0).as_quat().tolist(),
            physicsClientId=scene.cid,
        )
        r1 = camera.tag_rotation_world()
        if r1 is None:
            errors.append(np.nan)
            estimates.append(NAN3.copy())
            continue
        est = Rotation.from_matrix(r1 @ r0.T)
        estimates.append(np.degrees(est.as_rotvec()))
        errors.append(np.degrees((est.inv() * truth).magnitude()))
    scene.reset()
    return np.array(errors), np.array(estimates)
