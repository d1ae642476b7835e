from __future__ import annotations

import dataclasses
import functools

import pytest

from pushpath.agents import Learners
from pushpath.config import load_config
from pushpath.tasks.lqr import LinearQuadraticTask


@pytest.fixture(scope="session")
def task():
    return LinearQuadraticTask.default()


@pytest.fixture(scope="session")
def learners(rewards):
    """Two seeds under both conditions: four learners, condition-major."""
    return Learners.grid([3, 4], rewards)


@functools.cache
def _table(agent: str):
    return load_config([f"agent={agent}"]).agent


def agent_config(agent: str, **changes):
    """The agent's composed config (the study's table, composed once) with ``changes``."""
    return dataclasses.replace(_table(agent), **changes)
