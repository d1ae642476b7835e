"""The Gymnasium envs of pushpath, registered on ``import pushpath``.

Registration names each env by an entry-point string, so it imports only
Gymnasium; ``gym.make`` imports the env's module (torch, pybullet) when it is
first made. With no arguments, ``gym.make(ID)`` gives the default task of the
default config (``conf/config.yaml``: the ``visual`` reward condition, the
agents' ``gamma`` and ``H``); both envs take ``overrides=[...]`` (config
override strings) or ``config=`` a composed config.
"""

from __future__ import annotations

import gymnasium as gym

SURROGATE_ENV_ID = "pushpath/SurrogatePush-v0"
"""The RBFN simulator fitted by step 03 (``results/surrogate/``)."""

BULLET_ENV_ID = "pushpath/BulletPush-v0"
"""The pybullet push scene."""

ENTRY_POINTS = {
    SURROGATE_ENV_ID: "pushpath.surrogate.env:SurrogatePushEnv",
    BULLET_ENV_ID: "pushpath.scene.env:BulletPushEnv",
}


def register_envs() -> None:
    """Register both envs with Gymnasium by entry point (idempotent)."""
    for env_id, entry_point in ENTRY_POINTS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=entry_point)
