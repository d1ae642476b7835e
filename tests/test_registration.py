"""``import pushpath`` registers both envs cheaply; made without arguments, the default task."""

from __future__ import annotations

import subprocess
import sys
import warnings

import gymnasium as gym
import pytest
import torch
from gymnasium.utils.env_checker import check_env

import pushpath
from pushpath.config import load_config
from pushpath.registration import BULLET_ENV_ID, ENTRY_POINTS, SURROGATE_ENV_ID
from pushpath.tasks import StudyReturn


def test_import_registers_both_envs_by_entry_point_string():
    for env_id in (SURROGATE_ENV_ID, BULLET_ENV_ID):
        assert gym.registry[env_id].entry_point == ENTRY_POINTS[env_id]
    pushpath.register_envs()  # idempotent


def test_import_pushpath_loads_neither_torch_nor_pybullet():
    code = "import sys, pushpath; print(sorted({'torch', 'pybullet', 'hydra'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_surrogate_env_with_no_arguments_is_the_default_task_and_passes_the_checker():
    env = gym.make(SURROGATE_ENV_ID)
    default = StudyReturn.from_config(load_config([]))
    made = env.unwrapped.study_return
    assert torch.equal(made.k, default.k) and made.k.tolist() == [1.0, 0.0]  # visual, deg
    assert (made.gamma, made.end_factor) == (default.gamma, default.end_factor)
    assert env.unwrapped.task.horizon == 12
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, skip_render_check=True)


def test_surrogate_env_takes_overrides_and_names_the_step_that_fits_a_missing_surrogate(tmp_path):
    env = gym.make(SURROGATE_ENV_ID, overrides=["reward=visual_haptic"])
    assert env.unwrapped.study_return.k.tolist() == [1.0, 0.01]
    with pytest.raises(FileNotFoundError, match=r"pushpath reproduce --only 03"):
        gym.make(SURROGATE_ENV_ID, overrides=[f"task.surrogate_dir={tmp_path}"])
