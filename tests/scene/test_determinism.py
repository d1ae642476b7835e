"""Determinism: the same config gives bit-identical results in any process."""

from __future__ import annotations

import hashlib
import subprocess
import sys

import numpy as np
import pytest

from pushpath.config import load_config
from pushpath.scene import PushScene

SNIPPET = """
import hashlib, numpy as np
from pushpath.config import load_config
from pushpath.scene import PushScene
cfg = load_config({overrides!r})
scene = PushScene(cfg.scene, cfg.sensors)
{warmup}
r = scene.push(30.0, -15.0, 8.0)
h = hashlib.sha256()
for v in (r.true_rotvec_deg, r.displacement_mm, r.haptic_pdc, r.object_force_n, r.mount_force_n):
    h.update(np.ascontiguousarray(v).tobytes())
print("DIGEST", h.hexdigest())
"""


def _digest_in_subprocess(overrides: list[str], warmup: str = "") -> str:
    code = SNIPPET.format(overrides=overrides, warmup=warmup)
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    ).stdout
    return next(line.split()[1] for line in out.splitlines() if line.startswith("DIGEST"))


def _digest(result) -> str:
    h = hashlib.sha256()
    for v in (
        result.true_rotvec_deg,
        result.displacement_mm,
        result.haptic_pdc,
        result.object_force_n,
        result.mount_force_n,
    ):
        h.update(np.ascontiguousarray(v).tobytes())
    return h.hexdigest()


@pytest.mark.slow
def test_same_push_in_two_processes_is_bit_identical():
    overrides = ["scene/support=hybrid", "sensors.haptic_noise_counts=3.0"]
    first = _digest_in_subprocess(overrides)
    # the second process runs other pushes first: restoreState must leave no trace
    second = _digest_in_subprocess(overrides, warmup="scene.push(-60.0, 60.0, 20.0)")
    cfg = load_config(overrides)
    with PushScene(cfg.scene, cfg.sensors) as scene:
        here = _digest(scene.push(30.0, -15.0, 8.0))
    assert first == second == here


def test_two_scenes_with_the_same_config_have_identical_state():
    cfg = load_config(["scene/object=remote"])
    with PushScene(cfg.scene, cfg.sensors) as a, PushScene(cfg.scene, cfg.sensors) as b:
        for scene in (a, b):
            scene.reset()
            scene.step(50)
        pa, qa = a.object_pose()
        pb, qb = b.object_pose()
        assert pa.tobytes() == pb.tobytes() and qa.tobytes() == qb.tobytes()
        for name in a.mounts:
            assert a.mounts[name].q.tobytes() == b.mounts[name].q.tobytes()
        assert a.push(15.0, 15.0, 6.0).identical(b.push(15.0, 15.0, 6.0))
