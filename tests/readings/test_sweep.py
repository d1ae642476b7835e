"""The sweep: a 2x2 corner of the Hydra multirun equals the cells computed in-process."""

from __future__ import annotations

import subprocess
import sys
import warnings

import pandas as pd
import pytest

from pushpath.config import ConfigError, load_config
from pushpath.metrics import holm
from pushpath.readings import ARMS, PRIMARY, grid_overrides, sweep_grid
from pushpath.readings.cell import LEARNED_COLUMNS, arm_of
from pushpath.readings.report import (
    READING_COLUMNS,
    IncompleteSweepError,
    cells_of,
    cells_table,
    collect,
    job_grid,
    launcher_override,
    plot_verdicts,
    run_in_process,
    verdict_table,
)

CORNER = {"+arm": ["nac_standard", "reinforce_tuned"], "lobe": ["main", "minor"]}
BASE = ["profile=smoke"]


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
    key = ["arm", "lobe", "criterion", "condition", "seed"]
    there, here = (f.sort_values(key, ignore_index=True) for f in (there, here))
    assert list(here.columns) == LEARNED_COLUMNS and len(here) == 2 * 2 * 2 * 2 * 2
    pd.testing.assert_frame_equal(there[LEARNED_COLUMNS], here, check_dtype=False)
    assert set(here.arm) == set(CORNER["+arm"]) and set(here.lobe) == {"main", "minor"}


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


def learners(arm, lobe, criterion, episodes, condition):
    """One learner row per seed of an arm; an episode count of 1000 is 'never learned'."""
    return pd.DataFrame(
        {
            "arm": arm,
            "agent": ARMS[arm][0],
            "lobe": lobe,
            "criterion": criterion,
            "condition": condition,
            "seed": range(len(episodes)),
            "episodes_before_learned": episodes,
            "learned": [e < 1000 for e in episodes],
            "budget": 1000,
        }
    )


def test_each_distinct_comparison_is_tested_once_and_holm_spans_the_sweep():
    fast, slow = [50 + 5 * i for i in range(12)], [300 + 5 * i for i in range(12)]
    frames = [
        learners(arm, lobe, criterion, fast if ARMS[arm][0] == "nac" else slow, condition)
        for arm in ARMS
        for lobe in ("main", "minor")
        for criterion in ("task_outcome", "return")
        for condition in ("visual", "visual_haptic")
    ]
    table = verdict_table(pd.concat(frames, ignore_index=True), n_resamples=99)
    nac = [a for a in ARMS if ARMS[a][0] == "nac"]
    per_reading = len(nac) * (len(ARMS) - len(nac)) * 2 + len(ARMS)  # claim 1 x 2 strata; claim 2
    assert len(table) == 2 * 2 * per_reading
    keys = [*READING_COLUMNS, "claim", "stratum"]
    assert not table[keys].astype(str).duplicated().any()  # no comparison counted twice
    haptic = table[table.claim.str.startswith("visual-haptic")]
    assert len(haptic) == 2 * 2 * len(ARMS)
    # a claim-2 row names its one arm: the other agent's column is blank
    assert (haptic.nac_update.isna() != haptic.reinforce_lr.isna()).all()
    assert list(table.p_holm) == pytest.approx(list(holm(table.p)))  # one family: the sweep
    assert set(table.verdict) == {"supported", "inconclusive"}  # identical conditions tie


def test_the_grid_is_conf_readings_and_covers_every_arm():
    grid = sweep_grid()
    assert grid == {"+arm": list(ARMS), "lobe": ["main", "minor"]}
    assert len(list(cells_of(grid))) == 2 * len(ARMS)


def test_only_launcher_overrides_keep_the_sweep_canonical():
    assert launcher_override("hydra/launcher=slurm")
    assert launcher_override("hydra.launcher.n_jobs=2")
    assert not launcher_override("profile=smoke") and not launcher_override("hydra.job.chdir=1")


def test_the_verdict_figure_puts_the_primary_reading_first():
    rows = []
    for lobe in ("minor", "main"):
        for verdict in ("supported", "not reproduced", "not testable"):
            rows.append(
                {
                    **PRIMARY,
                    "lobe": lobe,
                    "claim": "NAC faster than REINFORCE",
                    "stratum": f"condition={verdict}",
                    "verdict": verdict,
                    "median_a": 200.0,
                    "median_b": 1000.0,
                    "learned_a": 0.9,
                    "learned_b": 0.1,
                }
            )
    fig = plot_verdicts(pd.DataFrame(rows))
    labels = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    assert labels[0].startswith("* main lobe") and not labels[1].startswith("*")


@pytest.mark.parametrize("lobes", [("main",), ("minor", "main")])
def test_the_verdict_figure_of_one_or_two_readings_keeps_its_plot(lobes):
    """Few readings (a narrowed sweep) leave the heatmap room beside its title and key."""
    rows = [
        {**PRIMARY, "lobe": lobe, "claim": "NAC faster than REINFORCE", "stratum": "all"}
        | {"verdict": "supported", "median_a": 200.0, "median_b": 1000.0}
        | {"learned_a": 0.9, "learned_b": 0.1}
        for lobe in lobes
    ]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # matplotlib warns when the layout collapses an axes
        fig = plot_verdicts(pd.DataFrame(rows))
        fig.canvas.draw()
    assert fig.axes[0].get_window_extent().height > 100 * len(lobes)  # pixels


@pytest.mark.slow
def test_a_launchers_own_folder_is_not_a_job(multirun, tmp_path):
    import shutil

    jobs = tmp_path / "jobs"
    shutil.copytree(multirun, jobs)
    (jobs / ".submitit" / "123").mkdir(parents=True)  # what the SLURM launcher leaves
    assert len(collect(jobs, expected=4).job.unique()) == 4
    with pytest.raises(IncompleteSweepError, match="4 job folders for a grid of 16 cells"):
        collect(jobs, expected=16)


def test_sweeping_a_key_that_is_not_an_axis_is_refused_before_any_job():
    with pytest.raises(ConfigError, match=r"reward.visual_unit is not an axis of the sweep"):
        job_grid(["reward.visual_unit=rad,deg"])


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
