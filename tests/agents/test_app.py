"""The Hydra training app: in process, and a real joblib multirun in a subprocess."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pandas as pd
import pytest

from pushpath.agents.app import LOG_NAME, PARAMS_NAME, SUMMARY_NAME, make_task, run
from pushpath.config import ConfigError, compose_config
from pushpath.tasks.lqr import LinearQuadraticTask

SMOKE = ["profile=smoke", "agent=nac", "reward=visual_haptic", "task=lqr"]


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("train")
    path = run(compose_config(SMOKE), output_dir=folder)
    return folder, pd.read_csv(path)


def test_app_writes_the_tidy_log_params_and_summary(smoke_run):
    folder, log = smoke_run
    assert len(log) == 2 * 20  # smoke: 2 seeds x 20 episodes
    assert sorted(log.seed.unique()) == [0, 1]
    assert set(log.condition) == {"visual_haptic"} and set(log.agent) == {"nac"}
    params = pd.read_csv(folder / PARAMS_NAME)
    assert len(params) == 2 * 2 * 10  # learners x (A x features)
    summary = json.loads((folder / SUMMARY_NAME).read_text())
    assert summary["agent"] == "nac" and summary["reward"] == "visual_haptic"
    assert summary["seeds"] == [0, 1] and summary["task"] == "LinearQuadraticTask"


def test_make_task_builds_the_configured_task(tmp_path):
    from pushpath.config import load_config
    from pushpath.surrogate import RBFNPushTask, fit_surrogate
    from pushpath.surrogate.synthetic import PK_REF, synthetic_frame

    assert isinstance(make_task(load_config(["task=lqr"])), LinearQuadraticTask)
    cfg = load_config(["profile=smoke", f"task.surrogate_dir={tmp_path}"])
    with pytest.raises(FileNotFoundError, match="pushpath reproduce --only 03"):
        make_task(cfg)
    fit_surrogate(synthetic_frame(), PK_REF, cfg.rbfn)[0].save(tmp_path)
    assert isinstance(make_task(cfg), RBFNPushTask)
    cfg.task = SimpleNamespace(name="mujoco")
    with pytest.raises(ConfigError, match="known tasks"):
        make_task(cfg)


def test_make_task_fits_the_configured_simulator_on_the_data_dir(tmp_path):
    from pushpath.config import load_config
    from pushpath.density import DatasetError, save_dataset
    from pushpath.surrogate import RegressorSimulator
    from pushpath.surrogate.synthetic import as_dataset, synthetic_frame

    cfg = load_config(["profile=smoke", "surrogate=thin_plate", f"task.data_dir={tmp_path}"])
    with pytest.raises(DatasetError, match="is missing"):
        make_task(cfg)
    save_dataset(as_dataset(synthetic_frame()), tmp_path, cfg)
    task = make_task(cfg)
    assert isinstance(task.surrogate, RegressorSimulator) and task.surrogate.kind == "thin_plate"


def test_invalid_config_is_rejected_before_training(tmp_path):
    with pytest.raises(ConfigError, match="agent.ridge"):
        run(compose_config([*SMOKE, "agent.ridge=-1"]), output_dir=tmp_path)
    assert not (tmp_path / LOG_NAME).exists()


@pytest.mark.slow
def test_a_joblib_multirun_writes_one_folder_of_numbered_jobs_with_the_in_process_numbers(
    smoke_run,
):
    """``pushpath train -m`` over agents and rewards in two joblib workers: one sweep folder
    (workers resolve ``${pid:}`` to the launching command's pid; they once each named their
    own), its jobs filed by number and by what ran (task=lqr included), and a job in a worker
    gives exactly the numbers of the same run in this process."""
    sweeps = Path(os.environ["PUSHPATH_RUNS"]) / "train" / "sweep"
    before = set(sweeps.glob("*")) if sweeps.is_dir() else set()
    pushpath = Path(sys.executable).with_name("pushpath")
    command = [
        str(pushpath),
        "train",
        "-m",
        "agent=reinforce,nac",
        "reward=visual,visual_haptic",
        "task=lqr",
        "profile=smoke",
        "hydra/launcher=joblib",
        "hydra.launcher.n_jobs=2",
    ]
    subprocess.run(command, check=True, timeout=300, capture_output=True)
    (folder,) = set(sweeps.glob("*")) - before
    assert (folder / "multirun.yaml").is_file()
    jobs = sorted(p.name for p in folder.iterdir() if p.is_dir())
    assert jobs == ["0_reinforce_lqr", "1_reinforce_lqr", "2_nac_lqr", "3_nac_lqr"]
    ran = {}
    for job in jobs:
        summary = json.loads((folder / job / SUMMARY_NAME).read_text())
        ran[(summary["agent"], summary["reward"])] = folder / job
    assert set(ran) == {(a, r) for a in ("reinforce", "nac") for r in ("visual", "visual_haptic")}
    _, in_process = smoke_run
    worker = pd.read_csv(ran[("nac", "visual_haptic")] / LOG_NAME)
    pd.testing.assert_frame_equal(worker, in_process)


def test_a_launcher_this_machine_cannot_start_is_one_line_before_any_folder(
    tmp_path, monkeypatch, capsys
):
    from pushpath import cli

    monkeypatch.setenv("PATH", str(tmp_path))  # no srun here
    monkeypatch.setenv("PUSHPATH_RUNS", str(tmp_path / "runs"))
    assert cli.main(["train", "-m", "agent=reinforce,nac", "hydra/launcher=slurm"]) == 2
    error = capsys.readouterr().err.strip()
    assert error.count("\n") == 0 and "no srun on PATH" in error and "joblib" in error
    assert not (tmp_path / "runs").exists()


def test_training_runs_are_named_after_what_ran():
    from pushpath.config.paths import train_run_name

    assert train_run_name("nac", "visual_haptic", "rbfn") == "nac_visual_haptic"
    assert train_run_name("reinforce", "visual", "lqr") == "reinforce_lqr"
