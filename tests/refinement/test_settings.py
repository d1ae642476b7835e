"""The refinement's settings: the defaults load, a bad one is refused by name."""

from __future__ import annotations

import pytest

from pushpath.config import ConfigError
from pushpath.refinement.settings import load_settings, split_overrides


def test_the_defaults_are_the_primary_comparisons_arms_under_the_visual_reward():
    settings = load_settings()
    assert settings.arms == ["nac_standard", "reinforce_tuned"]
    assert settings.condition == "visual"
    assert settings.blind_lengths == "p_max"


@pytest.mark.parametrize(
    ("override", "field"),
    [
        ("settings.arms=[ppo]", "settings.arms"),
        ("settings.condition=haptic", "settings.condition"),
        ("settings.n_seeds=0", "settings.n_seeds"),
        ("settings.max_rounds=0", "settings.max_rounds"),
        ("settings.neighbourhood_deg=0", "settings.neighbourhood_deg"),
        ("settings.blind_lengths=shortest", "settings.blind_lengths"),
        ("settings.landscape_theta_deg=[60,25]", "settings.landscape_theta_deg"),
        ("settings.no_such_field=1", "settings.no_such_field"),
    ],
)
def test_a_bad_setting_is_refused_by_name(override, field):
    with pytest.raises(ConfigError, match=field):
        load_settings([override])


def test_settings_overrides_are_told_from_config_overrides():
    assert split_overrides(["settings.n_seeds=2", "surrogate=gp"]) == (
        ["settings.n_seeds=2"],
        ["surrogate=gp"],
    )
