"""The scene variants of notebook 07: each once, the right ones with readings."""

from __future__ import annotations

import pytest

from pushpath.config import ConfigError, ConfigFamily
from pushpath.robustness.variants import variants


def test_default_variants_are_the_issue_s_grid():
    listed = variants(ConfigFamily())
    names = [v.name for v in listed]
    assert len(names) == len(set(names))
    assert names == [
        "fixed_spring_box_k300",
        "hybrid_box_k300",
        "fixed_spring_box_k1000",
        "hybrid_box_k1000",
        "fixed_spring_box_k3000",
        "hybrid_box_k3000",
        "hybrid_bottle_k300",
        "hybrid_coffee_pack_k300",
        "hybrid_foam_k300",
        "hybrid_remote_k300",
        "fixed_spring_box_k300_step7.5",
    ]
    readings = {v.name for v in listed if v.reading}
    # the user's support model at every stiffness, and every object on the hybrid model
    assert readings == {
        "fixed_spring_box_k300",
        "fixed_spring_box_k1000",
        "fixed_spring_box_k3000",
        "hybrid_box_k300",
        "hybrid_bottle_k300",
        "hybrid_coffee_pack_k300",
        "hybrid_foam_k300",
        "hybrid_remote_k300",
    }
    assert [v.name for v in listed if v.canonical] == ["fixed_spring_box_k300"]
    fine = listed[-1]
    assert fine.simulator and not fine.reading and fine.grid_step_deg == 7.5


def test_variant_overrides_replace_the_user_s_scene_and_keep_the_rest():
    family = ConfigFamily(["scene/object=foam", "reward.end_factor=5"])
    variant = next(v for v in variants(family) if v.object == "remote")
    cfg = ConfigFamily(variant.overrides(family)).cfg
    assert cfg.scene.object.name == "remote"
    assert cfg.scene.support.name == "hybrid"
    assert cfg.reward.end_factor == 5
    assert next(v for v in variants(family) if v.canonical).object == "foam"


def test_bad_robustness_overrides_name_the_fix():
    with pytest.raises(ConfigError, match="objects"):
        ConfigFamily(["robustness.objects=[box,box]"])
    with pytest.raises(ConfigError, match="support"):
        ConfigFamily(["robustness.support_models=[springy]"])
