"""The sweep: a 2x2 corner of the Hydra multirun equals the cells computed in-process."""

from __future__ import annotations

import subprocess
import sys

import pandas as pd
import pytest

from pushpath.config import ConfigError, load_config
from pushpath.readings import ARMS, PRIMARY, grid_overrides, sweep_grid
from pushpath.readings.cell import LEARNED_COLUMNS, arm_of
from pushpath.readings.report import (
    IncompleteSweepError,
    cells_of,
    cells_table,
    collect,
    job_grid,
    launcher_override,
    plot_verdicts,
    readings,
    run_in_process,
)

CORNER = {"+arm": ["nac_standard", "nac_scale_free"], "reward.visual_unit": ["rad", "deg"]}
BASE = ["profile=smoke", "lobe=main"]


@pytest.fixture(scope="module")
def multirun(tmp_path_factory):
    folder = tmp_path_factory.mktemp("sweep")
    command = [sys.executable, "-m", "pushpath.readings.app", "-m", *BASE]
    command += [*grid_overrides(CORNER), f"hydra.sweep.dir={folder}"]
    subprocess.run(command, check=True, timeout=900, capture_output=True)
    return folder


@pytest.mark.slow
def test_a_corner_of_the_multirun_equals_the_in_process_run(multirun):
    there = collect(multirun).drop(columns=["job", "seconds"])
    here = run_in_process(CORNER, BASE)
    key = ["arm", "visual_unit", "criterion", "condition", "seed"]
    there, here = (f.sort_values(key, ignore_index=True) for f in (there, here))
    assert list(here.columns) == LEARNED_COLUMNS and len(here) == 2 * 2 * 2 * 2 * 2
    pd.testing.assert_frame_equal(there[LEARNED_COLUMNS], here, check_dtype=False)
    assert set(here.arm) == set(CORNER["+arm"]) and set(here.visual_unit) == {"rad", "deg"}


def test_an_unfinished_job_is_named(tmp_path):
    (tmp_path / "0").mkdir()
    with pytest.raises(IncompleteSweepError, match="job.s. 0 did not finish"):
        collect(tmp_path)
    with pytest.raises(FileNotFoundError, match="pushpath sweep"):
        collect(tmp_path / "missing")


def test_every_arm_composes_to_its_agent_setting():
    for name, (agent, field, value) in ARMS.items():
        cfg = load_config([f"+arm={name}"])
        assert (cfg.agent.name, getattr(cfg.agent, field)) == (agent, value)
        assert arm_of(cfg) == name
    with pytest.raises(ConfigError, match=r"\+arm=<name>"):
        arm_of(load_config(["agent=nac", "agent.update=literal"]))


def test_readings_join_one_nac_and_one_reinforce_arm():
    rows = [
        {
            "arm": arm,
            "agent": ARMS[arm][0],
            "visual_unit": "rad",
            "lobe": "main",
            "criterion": "return",
            "seed": 0,
        }
        for arm in ARMS
    ]
    found = list(readings(pd.DataFrame(rows)))
    assert len(found) == 4
    reading, part = found[0]
    assert set(reading) == {"visual_unit", "lobe", "nac_update", "reinforce_lr", "criterion"}
    assert sorted(part.agent) == ["nac", "reinforce"]


def test_the_grid_is_conf_readings_and_covers_every_arm():
    grid = sweep_grid()
    assert grid == {
        "+arm": list(ARMS),
        "reward.visual_unit": ["rad", "deg"],
        "lobe": ["main", "minor"],
    }
    assert len(list(cells_of(grid))) == 16


def test_only_launcher_overrides_keep_the_sweep_canonical():
    assert launcher_override("hydra/launcher=slurm")
    assert launcher_override("hydra.launcher.n_jobs=2")
    assert not launcher_override("profile=smoke") and not launcher_override("hydra.job.chdir=1")


def test_the_verdict_figure_puts_the_primary_reading_first():
    rows = []
    for unit in ("deg", "rad"):
        for verdict in ("supported", "contradicted"):
            rows.append(
                {
                    **PRIMARY,
                    "visual_unit": unit,
                    "claim": "NAC faster than REINFORCE",
                    "stratum": f"condition={'visual' if verdict == 'supported' else 'x'}",
                    "verdict": verdict,
                    "median_a": 200.0,
                    "median_b": 1000.0,
                    "learned_a": 0.9,
                    "learned_b": 0.1,
                }
            )
    fig = plot_verdicts(pd.DataFrame(rows))
    labels = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    assert labels[0].startswith("* rad, main lobe") and not labels[1].startswith("*")


@pytest.mark.slow
def test_a_launchers_own_folder_is_not_a_job(multirun, tmp_path):
    import shutil

    jobs = tmp_path / "jobs"
    shutil.copytree(multirun, jobs)
    (jobs / ".submitit" / "123").mkdir(parents=True)  # what the SLURM launcher leaves
    assert len(collect(jobs, expected=4).job.unique()) == 4
    with pytest.raises(IncompleteSweepError, match="4 job folders for a grid of 16 cells"):
        collect(jobs, expected=16)


@pytest.mark.slow
def test_the_sweep_command_checks_its_grid_before_any_job():
    assert job_grid(["lobe=main", "+arm=nac_standard,reinforce_lr_5e-3"])["lobe"] == ["main"]
    with pytest.raises(ConfigError, match="a NAC arm and a REINFORCE arm"):
        job_grid(["+arm=nac_standard,nac_scale_free"])
    with pytest.raises(ConfigError, match="agent.sigma"):
        job_grid(["agent.sigma=-1"])


@pytest.mark.slow
def test_the_cells_table_has_one_row_per_job(multirun):
    cells = cells_table(multirun)
    assert cells.job.tolist() == [0, 1, 2, 3] and set(cells.arm) == set(CORNER["+arm"])
    assert (cells.visual_optimum_deg > 0).all() and (cells.n_seeds == 2).all()
