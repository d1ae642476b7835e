"""Compositions kept on disk: the same config as Hydra's, read by other processes, and never
stale (an edited conf file or schema is another entry)."""

from __future__ import annotations

import dataclasses
import os
import shutil
import subprocess
import sys

import pytest
from hydra.core.config_store import ConfigStore
from omegaconf import OmegaConf

from pushpath.config import NACConfig, kept, load_config, loader

OVERRIDES = ["agent=nac", "profile=smoke", "agent.sigma=0.3"]
GROUPS = ["agent=nac", "profile=smoke"]  # what Hydra composes: the value applies to that


@pytest.fixture
def compositions(hydra_compositions, tmp_path, monkeypatch):
    """Hydra's compositions counted; the disk cache in ``tmp_path``, the memo empty."""
    monkeypatch.setenv("PUSHPATH_CACHE", str(tmp_path))
    monkeypatch.setenv(kept.SWITCH, "1")
    return hydra_compositions


def test_a_kept_composition_is_hydras_own(compositions):
    first = loader.compose_config(OVERRIDES)
    assert compositions == [GROUPS] and len(list(kept.folder().glob("*.pkl"))) == 1
    loader._composed.clear()  # as in a new process: only the disk has it
    again = loader.compose_config(OVERRIDES)
    assert compositions == [GROUPS]  # read, not composed
    fresh = loader._compose(OVERRIDES, loader.CONF_DIR)  # Hydra's, of the whole list
    assert compositions == [GROUPS, OVERRIDES]
    for cfg in (first, again):
        assert OmegaConf.to_yaml(cfg) == OmegaConf.to_yaml(fresh)
        assert OmegaConf.get_type(cfg.agent) is OmegaConf.get_type(fresh.agent) is NACConfig
    assert loader.to_validated(again) == loader.to_validated(fresh) == load_config(OVERRIDES)


@pytest.mark.slow  # a Python subprocess
def test_another_process_reads_what_one_kept(compositions):
    code = "import sys, pushpath.config as c; c.compose_config(sys.argv[1:])"
    subprocess.run([sys.executable, "-c", code, *OVERRIDES], check=True, capture_output=True)
    assert len(list(kept.folder().glob("*.pkl"))) == 1
    assert loader.compose_config(OVERRIDES).agent.sigma == 0.3
    assert compositions == []


def test_an_edited_conf_file_is_another_entry(compositions, tmp_path):
    conf = tmp_path / "conf"
    shutil.copytree(loader.CONF_DIR, conf)
    assert loader.compose_config([], conf_dir=conf).n_seeds == 30
    seeds = conf / "config.yaml"
    seeds.write_text(seeds.read_text().replace("n_seeds: 30", "n_seeds: 31"))
    loader._composed.clear()
    assert loader.compose_config([], conf_dir=conf).n_seeds == 31
    assert len(compositions) == 2 and len(list(kept.folder().glob("*.pkl"))) == 2


def test_a_schema_stored_anew_is_another_entry(compositions):
    nac = load_config(["agent=nac"]).agent
    store = ConfigStore.instance()
    try:
        for sigma in (0.1, 0.7, 0.1):
            store.store(
                group="agent", name="kept_toy", node=NACConfig(**{**vars(nac), "sigma": sigma})
            )
            loader._composed.clear()
            assert loader.compose_config(["agent=kept_toy"]).agent.sigma == sigma
    finally:
        store.repo["agent"].pop("kept_toy.yaml")
    toy = [c for c in compositions if c == ["agent=kept_toy"]]
    assert len(toy) == 2  # 0.1, 0.7, then 0.1 again from the disk


def test_a_schema_made_at_run_time_is_never_kept(compositions):
    nac = load_config(["agent=nac"]).agent
    made = dataclasses.make_dataclass("MadeNAC", [], bases=(NACConfig,))
    store = ConfigStore.instance()
    store.store(group="agent", name="made_toy", node=made(**vars(nac)))
    before = set(kept.folder().glob("*.pkl"))  # agent=nac's
    try:
        loader._composed.clear()
        assert loader.compose_config(["agent=made_toy"]).agent.sigma == nac.sigma
        assert set(kept.folder().glob("*.pkl")) == before  # nothing kept while it is stored
    finally:
        store.repo["agent"].pop("made_toy.yaml")


@pytest.mark.slow  # a Python subprocess
def test_a_schema_of_a_script_without_a_file_is_composed_but_not_kept(tmp_path):
    code = (
        "import dataclasses, sys; from hydra.core.config_store import ConfigStore\n"
        "from pushpath.config import NACConfig, compose_config, load_config\n"
        "@dataclasses.dataclass\nclass ScriptNAC(NACConfig): pass\n"
        "ConfigStore.instance().store(group='agent', name='script_toy',"
        " node=ScriptNAC(**vars(load_config(['agent=nac']).agent)))\n"
        "print(compose_config(['agent=script_toy']).agent.sigma)\n"
    )
    env = {**os.environ, "PUSHPATH_CACHE": str(tmp_path), kept.SWITCH: "1"}
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    assert float(done.stdout.split()[-1]) == load_config(["agent=nac"]).agent.sigma
    assert len(list((tmp_path / "compose").glob("*.pkl"))) == 1  # agent=nac's only


def test_an_unreadable_entry_is_composed_again(compositions):
    loader.compose_config(OVERRIDES)
    (entry,) = kept.folder().glob("*.pkl")
    entry.write_bytes(entry.read_bytes()[:100])  # cut short
    loader._composed.clear()
    assert loader.compose_config(OVERRIDES).agent.sigma == 0.3
    assert len(compositions) == 2 and kept.load(entry.stem) is not None  # written again


def test_switched_off_nothing_is_kept(compositions, monkeypatch):
    monkeypatch.setenv(kept.SWITCH, "0")
    loader.compose_config(OVERRIDES)
    assert not kept.folder().exists()
