"""The scene variants of notebook 07: each once, the right ones with readings."""

from __future__ import annotations

import pytest

from pushpath.config import ConfigError, ConfigFamily
from pushpath.robustness.variants import checked_variants, variants


def test_default_variants_are_the_issue_s_grid():
    listed = variants(ConfigFamily())
    names = [v.name for v in listed]
    assert len(names) == len(set(names))
    assert names == [
        "fixed_spring_box_k300",
        "hybrid_box_k300",
        "fixed_spring_box_k1000",
        "hybrid_box_k1000",
        "fixed_spring_box_k4000",
        "hybrid_box_k4000",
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
        "fixed_spring_box_k4000",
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


def test_a_scene_left_out_of_the_variants_names_the_fix():
    family = ConfigFamily(["robustness.pusher_stiffnesses_n_per_m=[1000.0,4000.0]"])
    with pytest.raises(ConfigError, match="leave out the scene itself"):
        variants(family)


@pytest.mark.parametrize(
    "override, match",
    [
        ("robustness.reading_arms=[nac_standard,nac_scale_free]", "one NAC arm with one"),
        ("robustness.fine_step_deg=20.0", "must be finer"),
        ("robustness.fine_step_deg=7.0", "divide its range"),
        ("robustness.pusher_stiffnesses_n_per_m=[300.0,20000.0]", "sqrt\\(k/m\\)"),
    ],
)
def test_checked_variants_refuse_bad_settings_before_any_work(override, match):
    with pytest.raises(ConfigError, match=match):
        checked_variants(ConfigFamily([override]))


def test_unknown_arms_and_simulators_fail_at_load():
    with pytest.raises(ConfigError, match="not arms"):
        ConfigFamily(["robustness.reading_arms=[nac_standard,bogus]"])
    with pytest.raises(ConfigError, match="surrogates"):
        ConfigFamily(["robustness.surrogates=[rbfn,gpx]"])
