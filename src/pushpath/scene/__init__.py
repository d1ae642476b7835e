"""The in-hand push scene in pybullet: fingertip-level hand, objects, pushes, sensors, env.

Public API (units: mm, deg at the API; see each module)::

    from pushpath.config import load_config
    from pushpath.scene import PushScene

    cfg = load_config(["scene/object=bottle"])
    with PushScene(cfg.scene, cfg.sensors) as scene:
        result = scene.push(theta_deg=30, alpha_deg=0, length_mm=8)   # PushResult
        path = scene.push_path([(0, 0), (30, 15)], step_mm=2)

Its Gymnasium env ``pushpath/BulletPush-v0`` is registered by ``import pushpath``.
"""

from .env import ENV_ID, BulletPushEnv
from .geometry import direction, push_params
from .haptics import haptic_reward, pdc
from .push import PushExecution, PushScene, check_push_input, push, push_path
from .result import PushResult
from .vision import TagCamera, apriltag_errors, relative_rotvec_deg, rotvec_deg
from .world import FINGERS, Contacts, GraspWorld

__all__ = [
    "ENV_ID",
    "FINGERS",
    "BulletPushEnv",
    "Contacts",
    "GraspWorld",
    "PushExecution",
    "PushResult",
    "PushScene",
    "TagCamera",
    "apriltag_errors",
    "check_push_input",
    "direction",
    "haptic_reward",
    "pdc",
    "push",
    "push_params",
    "push_path",
    "relative_rotvec_deg",
    "rotvec_deg",
]
