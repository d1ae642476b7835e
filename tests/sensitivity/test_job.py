"""One job: the haptic reference at the optimum, the app's plan file and its resume, and the
command end to end (a tiny grid at the smoke profile, as a Hydra multirun)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pandas as pd
import pytest
import torch

from pushpath.config import ConfigError, load_config
from pushpath.metrics.optimum import visual_outcome_optimum
from pushpath.pipeline.results_page import results_page
from pushpath.sensitivity.app import JOB_NAME, LEARNED_NAME, done, read_plan, run_entry
from pushpath.sensitivity.command import load_settings, split_overrides, write_plan
from pushpath.sensitivity.job import run_job, with_haptic_reference
from pushpath.sensitivity.plan import Job, Settings
from pushpath.surrogate import RBFNPushTask


def test_the_optimum_reference_makes_the_haptic_reward_zero_at_the_optimum(surrogate):
    cfg = load_config(["profile=smoke", "lobe=minor"])
    initial = with_haptic_reference(surrogate, cfg, "initial")
    assert initial is surrogate
    moved = with_haptic_reference(surrogate, cfg, "optimum")
    assert moved.models is surrogate.models  # the approximators are shared
    task = RBFNPushTask.from_config(moved, cfg)
    optimum = visual_outcome_optimum(RBFNPushTask.from_config(surrogate, cfg), cfg.metrics)
    end = optimum.states[-1:]
    assert task.step_rewards(end)[0, 1].item() == pytest.approx(0.0, abs=1e-9)
    start = task.step_rewards(torch.zeros(1, 3, dtype=torch.float64))[0, 1].item()
    assert start < -1.0  # the initial grasp is now far from the reference: R_H < 0 there
    assert RBFNPushTask.from_config(surrogate, cfg).step_rewards(end)[0, 1].item() < -1.0


def test_a_missing_or_corrupt_plan_names_the_fix(tmp_path):
    with pytest.raises(ConfigError, match="run pushpath sensitivity"):
        read_plan(tmp_path / "plan.json")
    (tmp_path / "plan.json").write_text('{"settings": {"steps": "many"}}')
    with pytest.raises(ConfigError, match="not a plan file"):
        read_plan(tmp_path / "plan.json")


def test_an_entry_runs_once_and_a_rerun_keeps_it(tmp_path):
    job = Job("curves", "nac_standard", 0.0, "tuning", ("visual",))
    plan = write_plan(tmp_path, Settings(), ["profile=smoke"], [job])
    folder = tmp_path / "0"
    record = run_entry(plan, 0, folder)
    learned = pd.read_csv(folder / LEARNED_NAME)
    assert set(learned.seed) == {1000, 1001} and set(learned.condition) == {"visual"}
    assert json.loads(record.read_text())["job"] == job.as_dict()
    assert done(folder, job, ["profile=smoke"], Settings())
    stamp = record.stat().st_mtime_ns
    run_entry(plan, 0, folder)
    assert record.stat().st_mtime_ns == stamp  # not rerun
    assert not done(folder, job, ["profile=smoke", "lobe=minor"], Settings())  # other config
    assert not done(folder, job, ["profile=smoke"], Settings(tuning_seed=2000))  # other seeds
    with pytest.raises(ConfigError, match="index=3"):
        run_entry(plan, 3, folder)


@pytest.mark.slow  # a subprocess of the Hydra app
def test_a_job_gives_the_same_rows_in_another_process(tmp_path):
    job = Job("haptic_tune", "reinforce", -1.0, "tuning", ("visual_haptic",), 0.5, "optimum")
    plan = write_plan(tmp_path, Settings(), ["profile=smoke"], [job])
    here = run_job(job, Settings(), ["profile=smoke"])[0]
    command = [sys.executable, "-m", "pushpath.sensitivity.app", f"plan={plan}", "index=0"]
    command.append(f"hydra.run.dir={tmp_path / 'there'}")
    subprocess.run(command, check=True, capture_output=True, timeout=600)
    there = pd.read_csv(tmp_path / "there" / LEARNED_NAME)
    assert set(here.haptic_reference) == {"optimum"} and set(here.condition) == {"visual_haptic"}
    pd.testing.assert_frame_equal(there, here.reset_index(drop=True), check_dtype=False)


def test_overrides_split_into_settings_launcher_and_config():
    given = ["settings.steps=[0]", "hydra/launcher=joblib", "hydra.launcher.n_jobs=1", "lobe=minor"]
    assert split_overrides(given) == (
        ["settings.steps=[0]"],
        ["hydra/launcher=joblib", "hydra.launcher.n_jobs=1"],
        ["lobe=minor"],
    )
    assert load_settings(["settings.steps=[0.0,1.0]"]).steps == [0.0, 1.0]
    with pytest.raises(ConfigError, match="invalid sensitivity setting"):
        load_settings(["settings.stepz=[0]"])
    with pytest.raises(ConfigError, match="learner 'sac'"):
        load_settings(["settings.learners=[sac]"])


TINY = [
    "profile=smoke",
    "settings.learners=[reinforce,nac_standard]",
    "settings.steps=[0.0]",
    "settings.haptic_weight_steps=[0.0]",
    "settings.haptic_zero=false",
    "settings.haptic_references=[optimum]",
    "settings.retune_offsets=[0.0]",
]


@pytest.mark.slow
def test_the_command_runs_every_round_and_a_rerun_does_no_job_again(tmp_path):
    env = {**os.environ, "PUSHPATH_RUNS": str(tmp_path)}
    # Hydra's basic launcher runs the jobs in this process, one after another: each of these
    # tiny rounds costs less than a pool of workers starts in (the pool: test_app.py's)
    serial = "hydra/launcher=basic"
    command = [sys.executable, "-m", "pushpath.cli", "sensitivity", *TINY, serial, "--name", "tiny"]
    first = subprocess.run(command, env=env, capture_output=True, text=True, timeout=900)
    assert first.returncode == 0, first.stderr[-3000:]
    folder = tmp_path / "sensitivity" / "tiny"
    rounds = {
        r: sorted((folder / r).glob(f"*/{JOB_NAME}"))
        for r in ("curves", "tuned", "haptic_tune", "haptic")
    }
    assert {r: len(p) for r, p in rounds.items()} == {
        "curves": 2,
        "tuned": 2,
        "haptic_tune": 2,
        "haptic": 2,
    }
    claims = pd.read_csv(folder / "tables" / "sensitivity_claims.csv")
    assert set(claims.claim.str[:1]) == {"1", "2"} and claims.verdict.notna().all()
    assert (folder / "figures" / "sensitivity.png").stat().st_size > 10_000
    record = tmp_path / "record"
    record.mkdir()
    (record / "sensitivity").symlink_to(folder)
    page = results_page(record).split("## A fair comparison")[1].split("\n## ")[0]
    assert "The tuned comparison (evaluation seeds)" in page and "Not in this run" not in page
    assert "on 2 tuning seeds" in page and "REINFORCE, the table's alpha = 0.005" in page
    stamps = {p: p.stat().st_mtime_ns for paths in rounds.values() for p in paths}
    again = subprocess.run(command, env=env, capture_output=True, text=True, timeout=900)
    assert again.returncode == 0, again.stderr[-3000:]
    assert {p: p.stat().st_mtime_ns for p in stamps} == stamps  # every job was kept


def test_a_bad_override_stops_before_any_job(tmp_path, monkeypatch, capsys):
    from pushpath import cli

    monkeypatch.setenv("PUSHPATH_RUNS", str(tmp_path))
    for bad, message in (
        ("agent.learning_rat=1", "invalid config"),
        ("settings.steps=x", "invalid sensitivity"),
    ):
        assert cli.main(["sensitivity", bad]) == 2
        error = capsys.readouterr().err.strip()
        assert error.count("\n") == 0 and message in error, error
    assert not (tmp_path / "sensitivity").exists()
