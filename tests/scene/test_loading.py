"""Every object and support model loads and steps 1 s without a pybullet warning or NaN."""

from __future__ import annotations

import numpy as np
import pytest

from pushpath.config import load_config
from pushpath.config.scene import OBJECTS, SUPPORT_MODELS
from pushpath.scene import PushScene
from pushpath.scene.diagnostics import capture_c_stdout


def test_warning_capture_sees_pybullet_output():
    import pybullet as p

    cid = p.connect(p.DIRECT)
    try:
        with capture_c_stdout() as out:
            with pytest.raises(p.error):
                p.loadURDF("no_such_model.urdf", physicsClientId=cid)
        assert out.warnings(), "the capture must see pybullet's C-level warnings"
    finally:
        p.disconnect(cid)


@pytest.mark.parametrize("support", SUPPORT_MODELS)
@pytest.mark.parametrize("obj", OBJECTS)
@pytest.mark.slow
def test_model_loads_and_steps_cleanly(obj, support):
    cfg = load_config([f"scene/object={obj}", f"scene/support={support}"])
    with capture_c_stdout() as out:
        scene = PushScene(cfg.scene, cfg.sensors)
        scene.reset()
        scene.step(int(round(1.0 / scene.dt)))
        pos, quat = scene.object_pose()
        lin, ang = scene.object_velocity()
        scene.close()
    text = scene.build_output + out.text
    assert not [line for line in text.splitlines() if line.strip()], f"pybullet printed: {text}"
    for v in (pos, quat, lin, ang):
        assert np.all(np.isfinite(v))
    assert float(np.linalg.norm(lin)) < 1e-2
