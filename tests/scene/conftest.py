"""Shared fixtures of the physics tests: scenes are built once per module and config."""

from __future__ import annotations

import pytest

from pushpath.config import load_config
from pushpath.scene import PushScene


@pytest.fixture(scope="module")
def make_scene():
    """Factory ``make_scene(*overrides) -> PushScene`` caching one scene per override set."""
    cache: dict[tuple[str, ...], PushScene] = {}

    def make(*overrides: str) -> PushScene:
        key = tuple(overrides)
        if key not in cache:
            cfg = load_config(list(overrides))
            cache[key] = PushScene(cfg.scene, cfg.sensors)
        return cache[key]

    yield make
    for scene in cache.values():
        scene.close()
