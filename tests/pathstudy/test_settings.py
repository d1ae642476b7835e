"""conf/pathstudy.yaml's settings: the defaults compose, a bad setting names itself."""

from __future__ import annotations

import pytest

from pushpath.config import ConfigError
from pushpath.pathstudy.settings import PHYSICS_ARMS, load_settings, split_overrides


def test_the_defaults_are_the_issues_minimum_and_every_arm():
    settings = load_settings()
    assert settings.n_seeds >= 10 and settings.arms == list(PHYSICS_ARMS)
    assert settings.timesteps_s == sorted(settings.timesteps_s, reverse=True)


@pytest.mark.parametrize(
    ("override", "named"),
    [
        ("settings.arms=[ppo]", "settings.arms"),
        ("settings.conditions=[haptic]", "settings.conditions"),
        ("settings.n_seeds=0", "settings.n_seeds"),
        ("settings.search_sigma0=2.0", "settings.search_sigma0"),
        ("settings.timesteps_s=[0.0]", "settings.timesteps_s"),
        ("settings.nseeds=3", "settings.nseeds"),
    ],
)
def test_a_bad_setting_is_refused_by_name(override, named):
    with pytest.raises(ConfigError, match=named.replace(".", r"\.")):
        load_settings([override])


def test_settings_and_config_overrides_are_told_apart():
    assert split_overrides(["settings.n_seeds=2", "scene/object=bottle"]) == (
        ["settings.n_seeds=2"],
        ["scene/object=bottle"],
    )
