"""Users' runs write their own folders; the canonical run's skip cache is local."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

import pytest

import pushpath.pipeline.runner as runner
import pushpath.runs as runs
from pushpath.pipeline import PipelineError, reproduce
from pushpath.pipeline.manifest import read_manifest
from pushpath.results import Results
from tests.pipeline.test_pipeline import WRITE_TABLE, _notebook, _statuses


def test_run_names_are_stable_across_processes_readable_and_distinct():
    """A run's folder is found again by a later process: the name does not depend on the
    interpreter's string-hash seed."""
    code = "import sys; from pushpath.runs import run_name; print(run_name(sys.argv[1:]))"
    names = {
        subprocess.run(
            [sys.executable, "-c", code, "profile=smoke", "agent.sigma=0.3"],
            env={**os.environ, "PYTHONHASHSEED": seed},
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        for seed in ("1", "2")
    }
    assert names == {runs.run_name(["profile=smoke", "agent.sigma=0.3"])}
    assert runs.run_name(["profile=smoke"]).startswith("profile-smoke-")
    assert runs.run_name(["a=1", "b=2"]) != runs.run_name(["b=2", "a=1"])
    assert runs.run_name([], prefix="manual").startswith("manual-defaults-")


def test_open_run_states_its_overrides_and_refuses_another_run(isolated_run_folders):
    folder = runs.open_run(["agent.sigma=0.3"], name="mine")
    assert folder == runs.RUNS_DIR / "mine"
    record = json.loads((folder / runs.RUN_FILE).read_text())
    assert record["overrides"] == ["agent.sigma=0.3"]
    assert runs.open_run(["agent.sigma=0.3"], name="mine") == folder  # same run: reused
    with pytest.raises(ValueError, match="pick another name"):
        runs.open_run(["agent.sigma=0.5"], name="mine")
    for bad in ("../escape", "..", ".", "train", "figures", ""):
        with pytest.raises(ValueError, match="run name|not directly inside"):
            runs.open_run([], name=bad or "a/b")


def test_the_doc_examples_hold():
    import doctest

    import pushpath.config.variants as variants

    for module in (runs, variants):
        assert doctest.testmod(module).failed == 0, module.__name__


def test_a_notebook_run_by_hand_writes_its_own_folder_and_reads_the_record():
    out = Results.at("", "", ["agent.sigma=0.3"])
    assert out.root.parent == runs.RUNS_DIR and out.root.name.startswith("manual-agent.sigma-0.3")
    assert out.inputs == runs.COMMITTED_RESULTS
    out.table(__import__("pandas").DataFrame({"x": [1]}), "probe")
    assert (out.root / "tables" / "probe.csv").is_file()
    assert not (runs.COMMITTED_RESULTS / "tables" / "probe.csv").exists()


def test_written_files_are_readable_by_everyone(tmp_path):
    from pushpath.files import write_text_atomic

    path = write_text_atomic(tmp_path / "x.txt", "x")
    assert path.stat().st_mode & 0o777 == 0o644


@pytest.fixture
def record(tmp_path, monkeypatch):
    """A tiny pipeline with a 'committed record' folder standing in for results/."""
    notebooks = tmp_path / "notebooks"
    notebooks.mkdir()
    _notebook(notebooks / "00_table.ipynb", WRITE_TABLE)
    committed = tmp_path / "record"
    monkeypatch.setattr(runner, "COMMITTED_RESULTS", committed)
    steps = (runner.Step("00", "00_table.ipynb", config_sections=("agent",)),)
    return dict(steps=steps, notebooks_dir=notebooks, log=lambda _: None), committed


@pytest.mark.slow
def test_a_fresh_clone_recomputes_then_a_second_run_skips(record):
    project, committed = record
    assert _statuses(reproduce([], **project)) == ["ran"]  # canonical: writes the record
    assert (committed / "tables" / "sigma.csv").read_text() == "sigma\n0.4\n"
    assert _statuses(reproduce([], **project)) == ["skipped"]
    shutil.rmtree(runner.LOCAL_CACHE)  # a fresh clone: the record's manifests, no local cache
    assert read_manifest(committed, "00") is not None
    assert _statuses(reproduce([], **project)) == ["ran"]
    assert _statuses(reproduce([], **project)) == ["skipped"]


@pytest.mark.slow
def test_a_run_with_overrides_never_touches_the_record(record):
    project, committed = record
    reproduce([], **project)
    before = {p: p.read_bytes() for p in committed.rglob("*") if p.is_file()}
    assert _statuses(reproduce(["agent.sigma=0.3"], **project)) == ["ran"]
    folder = runs.RUNS_DIR / runs.run_name(["agent.sigma=0.3"])
    assert (folder / "tables" / "sigma.csv").read_text() == "sigma\n0.3\n"
    assert json.loads((folder / "run.json").read_text())["overrides"] == ["agent.sigma=0.3"]
    # a section the step does not read: its inputs equal the record's, so it is copied
    assert _statuses(reproduce(["grid.repeats=2"], run="same", **project)) == ["copied"]
    copied = runs.RUNS_DIR / "same" / "tables" / "sigma.csv"
    assert copied.read_text() == "sigma\n0.4\n"
    assert {p: p.read_bytes() for p in committed.rglob("*") if p.is_file()} == before


def test_failure_and_interrupt_leave_no_staging_and_stale_staging_is_removed(record, monkeypatch):
    project, committed = record
    stale = committed / ".staging" / "00-999999999"
    stale.mkdir(parents=True)
    other = committed / ".staging" / f"00-{os.getpid()}-other"  # not a pid: removed too
    other.mkdir()
    live = committed / ".staging" / f"01-{os.getppid()}"  # a live process's run: kept
    live.mkdir()

    def interrupted(step, overrides, notebooks_dir, staging, *rest):
        (staging / "tables").mkdir(parents=True)
        (staging / "tables" / "half.csv").write_text("x\n")
        raise KeyboardInterrupt

    monkeypatch.setattr(runner, "_execute", interrupted)
    with pytest.raises(KeyboardInterrupt):
        reproduce([], **project)
    assert not stale.exists() and not other.exists()
    assert live.exists()
    assert sorted((committed / ".staging").iterdir()) == [live]
    assert not (committed / "tables" / "half.csv").exists()


def test_overrides_never_write_the_record_even_when_asked(record):
    project, committed = record
    with pytest.raises(PipelineError, match="only the canonical run"):
        reproduce(["agent.sigma=0.3"], results_dir=committed, **project)


@pytest.mark.slow
def test_a_failed_notebook_is_kept_outside_the_results(tmp_path, record):
    project, committed = record
    _notebook(project["notebooks_dir"] / "00_table.ipynb", "raise ValueError('boom')")
    with pytest.raises(PipelineError) as error:
        reproduce([], **project)
    message = str(error.value)
    assert "\n" not in message and "ValueError: boom" in message
    assert (runner.FAILED_DIR / "00_table.ipynb").is_file()
    assert not any((committed / ".staging").iterdir())
