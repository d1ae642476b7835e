"""The AprilTag pipeline against ground truth, and a missed detection."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pushpath.config import load_config
from pushpath.scene import PushScene, apriltag_errors

KNOWN_POSES_DEG = np.vstack(
    [
        np.diag([5.0, 5.0, 5.0]),
        np.diag([-5.0, -5.0, -5.0]),
        np.random.default_rng(0).uniform(-10.0, 10.0, size=(14, 3)),
    ]
)


def _summary(errors: np.ndarray) -> str:
    ok = errors[np.isfinite(errors)]
    return (
        f"tag rotation error over {len(errors)} poses: mean {ok.mean():.3f}, "
        f"median {np.median(ok):.3f}, p95 {np.percentile(ok, 95):.3f}, max {ok.max():.3f} "
        f"deg; missed {int(np.isnan(errors).sum())}"
    )


@pytest.mark.parametrize("obj", ["box", "bottle"])
@pytest.mark.slow
def test_apriltag_rotation_error_below_one_degree(obj):
    cfg = load_config([f"scene/object={obj}", "sensors.visual_source=apriltag"])
    with PushScene(cfg.scene, cfg.sensors) as scene:
        errors, estimates = apriltag_errors(scene, KNOWN_POSES_DEG)
    message = _summary(errors)
    print(message)
    assert not np.isnan(errors).any(), message
    assert errors.max() < 1.0, message
    # same convention as the ground truth: yaw-only poses come back as yaw
    assert estimates[2] == pytest.approx([0.0, 0.0, 5.0], abs=0.5)


def test_apriltag_push_matches_ground_truth():
    cfg = load_config(["sensors.visual_source=apriltag"])
    with PushScene(cfg.scene, cfg.sensors) as scene:
        r = scene.push(30.0, 0.0, 10.0)
    assert r.visual_source == "apriltag" and r.visual_detected
    assert np.linalg.norm(r.visual_rotvec_deg - r.true_rotvec_deg) < 1.0
    assert r.yaw_deg < -3.0


def test_missed_detection_is_nan_not_zero():
    cfg = load_config(["sensors.visual_source=apriltag"])
    wrong_id = dataclasses.replace(cfg.sensors, tag_id=7)  # the object carries tag 0's texture
    with PushScene(cfg.scene, cfg.sensors) as scene:
        scene.sensors = wrong_id
        scene.camera().cfg = wrong_id
        r = scene.push(30.0, 0.0, 4.0)
    assert not r.visual_detected
    assert np.isnan(r.visual_rotvec_deg).all()
    assert np.isfinite(r.true_rotvec_deg).all() and r.rotation_deg > 0.1
