"""The one rule for variant configs."""

from __future__ import annotations

import pytest

from pushpath.config import ConfigError, ConfigFamily, variant_overrides


def test_a_choice_replaces_the_users_and_keeps_the_rest():
    given = ["reward=visual", "reward.end_factor=5", "scene/support=hybrid"]
    assert variant_overrides(given, {"reward": "visual_haptic"}) == [
        "reward.end_factor=5",
        "scene/support=hybrid",
        "reward=visual_haptic",
    ]
    assert variant_overrides(given, {"support": "fixed"})[-1] == "scene/support=fixed"


def test_agent_fields_follow_the_agent_the_user_selected():
    given = ["agent=nac", "agent.sigma=0.3", "seed=4"]
    assert variant_overrides(given, {"agent": "reinforce"}, selected_agent="nac") == [
        "seed=4",
        "agent=reinforce",
    ]
    assert variant_overrides(given, {"agent": "nac"}, selected_agent="nac") == [
        "agent.sigma=0.3",
        "seed=4",
        "agent=nac",
    ]


def test_values_replace_the_users_value():
    assert variant_overrides(["agent.sigma=0.3"], values={"agent.sigma": 0.1}) == [
        "agent.sigma=0.1"
    ]


def test_family_composes_each_variant_once_and_reuses_its_own_config():
    family = ConfigFamily(["agent=nac", "agent.sigma=0.3"])
    assert family.variant(agent="nac") is family.cfg
    assert family.variant(reward="visual") is family.cfg  # the default reward
    other = family.variant(agent="reinforce")
    assert other.agent.name == "reinforce" and other.agent.sigma == 0.4  # the study's table
    assert family.variant(agent="reinforce") is other  # cached
    swept = family.variant(values={"agent.sigma": 0.25})
    assert swept.agent.name == "nac" and swept.agent.sigma == 0.25
    with pytest.raises(ConfigError, match="agent.sigma"):
        family.variant(values={"agent.sigma": -1})  # variants are validated too
