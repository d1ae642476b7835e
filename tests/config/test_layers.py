"""A composition as Hydra's composition of the group overrides with the value overrides
applied: the same config as Hydra's composition of the whole list, Hydra's own errors, and
one Hydra composition for lists that differ only in values."""

from __future__ import annotations

import pytest
from omegaconf import DictConfig, ListConfig, OmegaConf

from pushpath.config import ConfigError, kept, loader
from pushpath.config.overrides import composition_layers

GROUPS = {"agent", "reward", "profile", "scene", "scene/support", "arm"}


def test_group_choices_are_sorted_appends_kept_in_order_and_values_parsed_in_order():
    groups, values = composition_layers(
        ["reward=visual_haptic", "seed=3", "+arm=b", "agent=nac", "+arm=a", "x.y=[1,2]"], GROUPS
    )
    assert groups == ["agent=nac", "reward=visual_haptic", "+arm=b", "+arm=a"]
    assert [(v.key_or_group, v.value()) for v in values] == [("seed", 3), ("x.y", [1, 2])]


@pytest.mark.parametrize(
    "overrides",
    [
        ["~reward"],  # a deletion
        ["agent@other=nac"],  # a package
        ["seed=1,2"],  # a sweep
        ["reward={a: 1}"],  # a dict value: Hydra merges it as a config override
        ["agent=nac", "agent=reinforce"],  # a group chosen twice
        ["hydra.verbose=true"],  # Hydra's own
        ["+agent.foo=1"],  # a value append: Hydra checks it against the composition
        ["seed=[1,"],  # a line Hydra's parser rejects
    ],
)
def test_a_list_that_is_not_plain_is_left_whole(overrides):
    assert composition_layers(overrides, GROUPS) is None


@pytest.fixture
def hydra_calls(hydra_compositions, monkeypatch):
    """The override lists Hydra composes (no memo, no disk)."""
    monkeypatch.setenv(kept.SWITCH, "0")
    return hydra_compositions


def _node_types(node, path="") -> dict[str, str]:
    """Every node's path and class (a value set as Hydra sets it keeps its node's type)."""
    found = {path: type(node).__name__}
    if isinstance(node, DictConfig):
        found[f"{path}<type>"] = str(OmegaConf.get_type(node))
        for key in node.keys():
            found.update(_node_types(node._get_node(key), f"{path}.{key}"))
    elif isinstance(node, ListConfig):
        for index in range(len(node)):
            found.update(_node_types(node._get_node(index), f"{path}[{index}]"))
    return found


@pytest.mark.parametrize(
    "overrides",
    [
        ["seed=3", "agent.sigma=0.25"],
        ["agent=nac", "profile=smoke", "agent.sigma=0.3", "n_seeds=5"],
        ["n_seeds=5", "profile=smoke"],  # a value before a group: still applied after it
        ["profile=smoke", "scene/support=hybrid", "agent=nac", "+arm=nac_standard", "seed=2"],
        ["robustness.objects=[box,foam]", "grid.lengths_mm=[10.0,20.0]"],
        ["reward.end_factor=5", "reward=visual_haptic"],
        ["metrics.window=null"],  # not optional: Hydra's error, or its composition, either way
        ["metrics.sensitivity_windows=[5]", "metrics.test_alpha=0.1"],
        ["scene.physics.timestep_s=0.001", "agent.name='reinforce'"],
    ],
)
def test_the_layered_composition_is_hydras_composition_of_the_whole_list(overrides):
    try:
        whole = loader._compose(overrides, loader.CONF_DIR)
    except ConfigError as error:
        with pytest.raises(ConfigError) as raised:
            loader.compose_config(overrides)
        assert str(raised.value) == str(error)
        return
    layered = loader.compose_config(overrides)
    assert OmegaConf.to_yaml(layered) == OmegaConf.to_yaml(whole)
    assert _node_types(layered) == _node_types(whole)
    assert OmegaConf.is_struct(layered) and OmegaConf.is_struct(whole)
    try:
        validated = loader.to_validated(whole)
    except ConfigError as error:  # a value out of range: the same error either way
        with pytest.raises(ConfigError, match=str(error)[:40]):
            loader.to_validated(layered)
    else:
        assert loader.to_validated(layered) == validated


def test_lists_that_differ_only_in_values_share_one_hydra_composition(hydra_calls):
    for seed in range(4):
        cfg = loader.compose_config(["agent=nac", f"seed={seed}", "profile=smoke"])
        assert cfg.seed == seed and cfg.agent.name == "nac"
    assert loader.compose_config(["profile=smoke", "agent=nac"]).seed == 0
    assert hydra_calls == [["agent=nac", "profile=smoke"]]  # the groups, sorted, once


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (["agent.nope=1"], "Could not override 'agent.nope'"),
        (["seed=abc"], "Error merging override seed=abc"),
        (["agent=nope", "seed=1"], "options for agent= are nac, reinforce"),
    ],
)
def test_a_wrong_value_or_group_gets_hydras_error_for_the_whole_list(overrides, message):
    with pytest.raises(ConfigError, match=message) as raised:
        loader.compose_config(overrides)
    assert f"overrides given: {' '.join(overrides)};" in str(raised.value)
