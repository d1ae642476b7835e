"""The composed config: what composition does with groups, profiles and overrides, and bad
input rejected at load (tests/steps/test_parameters.py checks the defaults against study.py)."""

from __future__ import annotations

import dataclasses
import shutil
import typing

import numpy as np
import pandas as pd
import pytest

from pushpath.config import REPO_ROOT, ConfigError, load_config
from pushpath.config.schema import GROUP_SCHEMAS, PushPathConfig


def test_nac_uses_the_standard_update_by_default():
    assert load_config(["agent=nac"]).agent.update == "standard"


def test_the_two_reward_conditions_differ_only_in_the_haptic_weight():
    """The comparison of the conditions isolates the haptic term: everything else in the
    reward (end factor, desired rotation, visual unit, visual weight) is shared."""
    visual = dataclasses.asdict(load_config(["reward=visual"]).reward)
    haptic = dataclasses.asdict(load_config(["reward=visual_haptic"]).reward)
    differing = {key for key in visual if visual[key] != haptic[key]}
    assert differing == {"name", "k"}
    assert visual["k"][0] == haptic["k"][0]
    assert visual["k"][1] == 0.0 < haptic["k"][1]


def test_the_default_task_is_the_lobe_of_the_datas_largest_rotation():
    """The committed density grid (notebook 02) rotates the box most about -z: the default
    desired rotation points there, and the other lobe is far smaller."""
    frame = pd.read_csv(REPO_ROOT / "results" / "data" / "density_push.csv")
    desired = np.array(load_config().reward.desired_rotation)
    along = frame[["roll_deg", "pitch_deg", "yaw_deg"]].to_numpy() @ desired
    assert along.max() > 3.0 * (-along).max()  # main lobe ~6.2 deg, the other ~1.2 deg


def test_fine_grid_halves_the_step_and_is_notebook_07_s():
    from pushpath.density.grid import grid_pushes

    cfg = load_config(["grid=fine"])
    assert (cfg.grid.theta_step_deg, cfg.grid.alpha_step_deg) == (7.5, 7.5)
    assert cfg.grid.lengths_mm == load_config().grid.lengths_mm
    assert len(grid_pushes(cfg.grid)) == 17 * 17 * 5
    assert cfg.robustness.fine_step_deg == cfg.grid.theta_step_deg


def test_full_profile_is_the_default_and_smoke_shrinks():
    full, smoke = load_config(), load_config(["profile=smoke"])
    assert full.profile.name == "full" and full.n_seeds == 30
    assert smoke.profile.name == "smoke"
    assert smoke.n_seeds < full.n_seeds
    assert smoke.agent.max_episodes < full.agent.max_episodes
    assert len(smoke.grid.lengths_mm) < len(full.grid.lengths_mm)


def test_override_after_profile_wins():
    assert load_config(["profile=smoke", "n_seeds=5"]).n_seeds == 5


def test_composition_keeps_no_state_between_calls(monkeypatch):
    """Hydra's global state does not leak: a composition is unaffected by the ones before."""
    from pushpath.config import kept, loader

    monkeypatch.setattr(loader, "_composed", {})
    monkeypatch.setenv(kept.SWITCH, "0")  # nor from the disk

    def composed(overrides):  # by Hydra itself each time, not from the loader's memo
        loader._composed.clear()
        return load_config(overrides)

    first = composed(["agent=nac"])
    overridden = composed(["agent=nac", "agent.sigma=0.3", "profile=smoke"])
    assert overridden.agent.sigma == 0.3 and overridden.profile.name == "smoke"
    again = composed(["agent=nac"])
    assert again == first and again.agent.sigma == first.agent.sigma != 0.3
    assert again.profile.name == "full"


def test_a_remembered_composition_is_a_copy_and_an_edited_conf_is_read_afresh(tmp_path):
    from pushpath.config import loader

    conf = tmp_path / "conf"
    shutil.copytree(loader.CONF_DIR, conf)
    first = loader.compose_config(["agent=nac"], conf_dir=conf)
    first.agent.sigma = 123.0  # a caller's change stays in its copy
    assert loader.compose_config(["agent=nac"], conf_dir=conf).agent.sigma != 123.0
    seeds = conf / "config.yaml"
    text = seeds.read_text()
    assert "n_seeds: 30" in text and loader.compose_config([], conf_dir=conf).n_seeds == 30
    seeds.write_text(text.replace("n_seeds: 30", "n_seeds: 31"))  # same size: the mtime tells
    assert loader.compose_config([], conf_dir=conf).n_seeds == 31


def test_a_schema_stored_anew_or_removed_composes_afresh():
    from hydra.core.config_store import ConfigStore

    from pushpath.config import ConfigError, NACConfig, loader

    nac = load_config(["agent=nac"]).agent  # a complete agent config, stored under a new name
    store = ConfigStore.instance()
    store.store(group="agent", name="memo_toy", node=NACConfig(**{**vars(nac), "sigma": 0.1}))
    try:
        assert loader.compose_config(["agent=memo_toy"]).agent.sigma == 0.1
        store.store(group="agent", name="memo_toy", node=NACConfig(**{**vars(nac), "sigma": 0.7}))
        assert loader.compose_config(["agent=memo_toy"]).agent.sigma == 0.7
    finally:
        store.repo["agent"].pop("memo_toy.yaml")
    with pytest.raises(ConfigError, match="memo_toy"):
        loader.compose_config(["agent=memo_toy"])


@pytest.mark.parametrize(
    ("override", "named"),
    [
        ("agent.sigma=-1", "agent.sigma"),
        ("agent.sigma=0", "(0, inf)"),
        ("agent.gamma=0", "agent.gamma"),
        ("agent.gamma=1.01", "(0, 1]"),
        ("agent.learning_rate=-0.1", "agent.learning_rate"),
        ("agent.max_episodes=0", "agent.max_episodes"),
        ("grid.theta_min_deg=-91", "[-90, 90]"),
        ("grid.alpha_max_deg=120", "grid.alpha_max_deg"),
        ("grid.lengths_mm=[-2,4]", "grid.lengths_mm"),
        ("grid.lengths_mm=[4,2]", "strictly increasing"),
        ("grid.theta_min_deg=70", "must not exceed"),
        ("reward.k=[1]", "reward.k"),
        ("reward.desired_rotation=[0,0,0]", "non-zero"),
        ("metrics.learned_threshold=1.5", "metrics.learned_threshold"),
        ("agent.sigma=abc", "agent.sigma"),
        ("agent.sigma=nan", "agent.sigma"),
        ("agent.horizon=2.5", "agent.horizon"),
        ("agent.nonsense=1", "nonsense"),
        ("+agent.nonsense=1", "unknown config key agent.nonsense"),
        ("+nonsense=1", "unknown config key nonsense"),
        ("agent=ppo", "Could not find 'agent/ppo'"),
        ("scene/object=cube", "Could not find 'scene/object/cube'"),
        ("reward=haptic", "Could not find 'reward/haptic'"),
    ],
)
def test_bad_input_fails_at_load_naming_the_key(override, named):
    with pytest.raises(ConfigError) as error:
        load_config([override])
    assert named in str(error.value)


def test_every_field_has_a_one_line_doc():
    classes = {PushPathConfig, *(node for _, _, node in GROUP_SCHEMAS)}
    for cls in classes:
        hints = typing.get_type_hints(cls)
        for field in dataclasses.fields(cls):
            is_group = hints[field.name] is typing.Any or dataclasses.is_dataclass(
                hints[field.name]
            )
            if is_group:
                continue  # a config group: documented by its own dataclass
            doc = field.metadata.get("doc")
            assert doc and "\n" not in doc, f"{cls.__name__}.{field.name} needs a one-line doc"
