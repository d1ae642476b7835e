"""A composition as Hydra's composition of the group overrides with the value overrides
applied: the same config as Hydra's composition of the whole list, Hydra's own errors, and
one Hydra composition for lists that differ only in values."""

from __future__ import annotations

import shutil

import pytest
from hydra import initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from omegaconf import DictConfig, ListConfig, OmegaConf

from pushpath.config import ConfigError, kept, loader
from pushpath.config.overrides import composition_layers
from pushpath.config.store import register, store_state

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
def test_the_layered_composition_is_hydras_composition_of_the_whole_list(
    overrides, hydra_compositions
):
    try:
        whole = loader._compose(overrides, loader.CONF_DIR)
    except ConfigError as error:
        with pytest.raises(ConfigError) as raised:
            loader.compose_config(overrides)
        assert str(raised.value) == str(error)
        return
    hydra_compositions.clear()
    layered = loader.compose_config(overrides)
    assert overrides not in hydra_compositions  # layered (the groups from Hydra or the disk)
    assert OmegaConf.to_yaml(layered) == OmegaConf.to_yaml(whole)
    assert _node_types(layered) == _node_types(whole)
    assert OmegaConf.is_struct(layered) and OmegaConf.is_struct(whole)
    assert loader.to_validated(layered) == loader.to_validated(whole)


def test_the_groups_are_hydras_own(tmp_path):
    """Every group Hydra lists for the config tree (its own hydra/* apart) and no other, an
    empty folder and a linked one included."""
    conf = tmp_path / "conf"
    shutil.copytree(loader.CONF_DIR, conf)
    (conf / "empty_group").mkdir()
    (tmp_path / "elsewhere").mkdir()
    (tmp_path / "elsewhere" / "a.yaml").write_text("x: 1\n")
    (conf / "linked_group").symlink_to(tmp_path / "elsewhere", target_is_directory=True)
    register()
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(conf), version_base="1.3"):
        listing = GlobalHydra.instance().config_loader()

        def listed(parent: str) -> set[str]:
            names = {f"{parent}/{g}" if parent else g for g in listing.list_groups(parent)}
            return names.union(*(listed(name) for name in names))

        hydras = {g for g in listed("") if not g.startswith("hydra")}
    GlobalHydra.instance().clear()
    ours = loader._group_names(conf, loader._tree_state(conf), store_state())
    assert {g for g in ours if not g.startswith("hydra")} == hydras
    assert {"empty_group", "linked_group", "scene/support", "agent"} <= ours


def test_a_group_composition_is_never_taken_for_a_list_of_the_same_strings():
    loader.compose_config(["agent=nac", "seed=1"])  # remembers agent=nac's composition
    with pytest.raises(ConfigError):
        loader.compose_config(["groups", "agent=nac"])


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
