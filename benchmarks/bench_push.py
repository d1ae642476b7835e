"""Benchmark of the pybullet push scene: pushes per second and AprilTag cost per frame.

Runs the study's density grid (P_l = 2..10 mm, theta, alpha = -60..60 deg by
15 deg: 405 pushes) with ground-truth vision in one process, then times the
AprilTag pipeline (TinyRenderer render + cv2.aruco detection + IPPE_SQUARE
pose) per frame. The last line printed is one JSON object with the keys
``pushes_per_s`` and ``apriltag_ms_per_frame`` (goal: >= 40 pushes/s).

Run from the repo root: ``.venv/bin/python benchmarks/bench_push.py``.
"""

from __future__ import annotations

import json
import time

import numpy as np

from pushpath.config import load_config
from pushpath.scene import PushScene


def main() -> None:
    cfg = load_config([])
    t0 = time.perf_counter()
    scene = PushScene(cfg.scene, cfg.sensors)
    build_s = time.perf_counter() - t0
    angles = np.arange(-60.0, 60.0 + 1e-9, 15.0)
    lengths = (2.0, 4.0, 6.0, 8.0, 10.0)
    results = []
    t0 = time.perf_counter()
    for length in lengths:
        for theta in angles:
            for alpha in angles:
                results.append(scene.push(float(theta), float(alpha), length))
    push_s = time.perf_counter() - t0
    yaw = np.array([r.yaw_deg for r in results])
    steps = np.array([r.steps for r in results])
    scene.close()

    tag_cfg = load_config(["sensors.visual_source=apriltag"])
    scene = PushScene(tag_cfg.scene, tag_cfg.sensors)
    camera = scene.camera()
    scene.reset()
    frames = 20
    detected = 0
    t0 = time.perf_counter()
    for _ in range(frames):
        detected += camera.tag_rotation_world() is not None
    tag_ms = (time.perf_counter() - t0) / frames * 1e3
    scene.close()

    print(f"{len(results)} pushes in {push_s:.2f} s, {steps.mean():.0f} steps each on average")
    print(
        json.dumps(
            {
                "pushes_per_s": round(len(results) / push_s, 1),
                "apriltag_ms_per_frame": round(tag_ms, 1),
                "n_pushes": len(results),
                "n_valid": int(sum(r.valid for r in results)),
                "yaw_min_deg": round(float(yaw.min()), 2),
                "yaw_max_deg": round(float(yaw.max()), 2),
                "mean_steps_per_push": round(float(steps.mean()), 1),
                "timestep_s": cfg.scene.physics.timestep_s,
                "build_s": round(build_s, 3),
                "tag_detected": f"{detected}/{frames}",
            }
        )
    )


if __name__ == "__main__":
    main()
