"""The sweep's vocabulary is read from conf/: arms from conf/arm, axes from conf/readings.yaml;
parallel jobs are named."""

from __future__ import annotations

import operator

import pytest
from joblib import delayed

from pushpath.config import ConfigError, load_config
from pushpath.readings import axis_key, axis_values, read_arms, sweep_axes
from pushpath.steps.robustness import parallel


def _arm(folder, name: str, text: str) -> None:
    (folder / "arm").mkdir(exist_ok=True)
    (folder / "arm" / f"{name}.yaml").write_text(text)


def test_an_arm_file_is_read_as_its_agent_and_one_setting(tmp_path):
    _arm(tmp_path, "b_arm", "defaults:\n  - override /agent: nac\nagent:\n  update: literal\n")
    _arm(tmp_path, "a_arm", "defaults:\n  - override /agent: reinforce\nagent:\n  sigma: 0.3\n")
    assert read_arms(tmp_path, order=["b_arm"]) == {
        "b_arm": ("nac", "update", "literal"),
        "a_arm": ("reinforce", "sigma", 0.3),
    }


def test_an_arm_file_with_two_settings_is_refused_by_name(tmp_path):
    _arm(tmp_path, "two", "defaults:\n  - override /agent: nac\nagent:\n  update: x\n  sigma: 1\n")
    with pytest.raises(ConfigError, match=r"two\.yaml: an arm is one agent"):
        read_arms(tmp_path)


def test_a_group_axis_reads_the_field_its_package_sets(tmp_path):
    (tmp_path / "surface").mkdir()
    (tmp_path / "surface" / "rough.yaml").write_text("# @package scene\nsurface: rough\n")
    assert axis_key("surface", tmp_path) == "scene.surface"
    assert axis_key("reward.visual_unit", tmp_path) == "reward.visual_unit"


def test_every_axis_of_the_sweep_is_read_from_a_composed_config():
    cfg = load_config(["lobe=minor"])
    values = axis_values(cfg)
    assert list(values) == list(sweep_axes()) == ["lobe"]
    assert values["lobe"] == "minor"


def test_parallel_jobs_come_back_under_their_names():
    calls = {("neg", 2): delayed(operator.neg)(2), "abs": delayed(abs)(-3), 7: delayed(str)(7)}
    assert parallel(calls, workers=2, desc="", progress=False) == {("neg", 2): -2, "abs": 3, 7: "7"}
