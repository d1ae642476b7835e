"""``pushpath paths`` end to end at a tiny size: its files, its cache, its errors."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from pushpath.cli import main
from pushpath.config.paths import cache_dir
from pushpath.pathstudy.command import output_folder, run_path_study
from pushpath.runs import COMMITTED_RESULTS

TINY = [
    "settings.arms=[nac_standard,cmaes]",
    "settings.conditions=[visual]",
    "settings.n_seeds=1",
    "settings.search_episodes=4",
    "settings.search_random_starts=0",
    "settings.dependence_paths=4",
    "settings.timestep_pushes=1",
    "settings.timesteps_s=[0.004,0.002,0.001]",
    "settings.n_workers=1",
    "agent=nac",
    "agent.max_episodes=25",
    "blackbox.max_episodes=13",
    "metrics.outcome_horizon=25",
    "metrics.straight_sweep_step_deg=60",
    "metrics.straight_max_pushes=6",
]


def test_only_the_canonical_run_writes_the_record():
    assert output_folder([]) == COMMITTED_RESULTS / "paths"
    assert output_folder(["settings.n_seeds=2"]).parent.name == "paths"
    assert COMMITTED_RESULTS not in output_folder(["settings.n_seeds=2"]).parents


@pytest.mark.slow
def test_a_tiny_study_writes_every_table_and_reuses_its_jobs():
    folder = run_path_study(TINY)
    names = sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())
    assert names == [
        "data/paths_dependence.csv",
        "data/paths_evaluations.csv",
        "data/paths_search_log.csv.gz",
        "data/paths_timestep.csv",
        "data/paths_timestep_errors.csv",
        "metrics/paths.json",
        "metrics/paths_run.json",
        "tables/paths_dependence_map.csv",
        "tables/paths_dependence_summary.csv",
        "tables/paths_learners.csv",
        "tables/paths_learning.csv",
        "tables/paths_search_best.csv",
        "tables/paths_straight.csv",
        "tables/paths_timestep.csv",
    ]
    headline = json.loads((folder / "metrics" / "paths.json").read_text())  # valid JSON
    assert headline["search_episodes"] == 2 * 4
    learning = pd.read_csv(folder / "tables" / "paths_learning.csv")
    assert sorted(learning["arm"]) == ["cmaes", "nac_standard"]
    timestep = pd.read_csv(folder / "tables" / "paths_timestep.csv")
    assert timestep["ran"].tolist() == [False, True, True]  # 4 ms: the mount bound refuses it
    kept = sorted(p.name for p in (cache_dir() / "pathstudy").iterdir())
    before = (folder / "tables" / "paths_learners.csv").read_bytes()
    run_path_study(TINY)  # every job is kept: nothing recomputed, the same tables
    assert sorted(p.name for p in (cache_dir() / "pathstudy").iterdir()) == kept
    assert (folder / "tables" / "paths_learners.csv").read_bytes() == before


def test_a_bad_setting_stops_before_any_job(capsys):
    assert main(["paths", "settings.arms=[ppo]"]) == 2
    assert "settings.arms" in capsys.readouterr().err
    assert main(["paths", "agent.learning_rate=-1"]) == 2
