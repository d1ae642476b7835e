"""The pipeline runner on small synthetic notebooks: skip, rerun, fail safely."""

from __future__ import annotations

import json

import pytest

from pushpath.pipeline import PipelineError, Step, reproduce
from pushpath.pipeline.manifest import read_manifest
from pushpath.pipeline.steps import SHARED_SOURCES

WRITE_TABLE = """
from pathlib import Path
from pushpath.config import load_config
cfg = load_config(overrides)
out = Path(results_dir) / "tables"
out.mkdir(parents=True, exist_ok=True)
(out / "sigma.csv").write_text(f"sigma\\n{cfg.agent.sigma}\\n")
"""

READ_TABLE_THEN_FAIL = """
from pathlib import Path
sigma = float((Path(inputs_dir) / "tables" / "sigma.csv").read_text().split()[1])
raise RuntimeError(f"deliberate failure after reading sigma={sigma}")
"""


def _notebook(path, body):
    """Write an nbformat 4.5 notebook: the parameters cell, then ``body`` (plain JSON: the
    nbformat package's import alone costs seconds)."""

    def cell(cell_id, source, tags=()):
        metadata = {"tags": list(tags)} if tags else {}
        return dict(cell_type="code", id=cell_id, metadata=metadata, source=source)

    params = 'overrides: list = []\nresults_dir: str = ""\ninputs_dir: str = ""'
    cells = [cell("parameters", params, ["parameters"]), cell("body", body)]
    kernelspec = {"name": "pushpath", "display_name": "pushpath", "language": "python"}
    nb = {
        "nbformat": 4,
        "nbformat_minor": 5,
        "metadata": {"kernelspec": kernelspec},
        "cells": [dict(c, outputs=[], execution_count=None) for c in cells],
    }
    path.write_text(json.dumps(nb, indent=1) + "\n")


@pytest.fixture
def project(tmp_path):
    notebooks, results = tmp_path / "notebooks", tmp_path / "results"
    notebooks.mkdir()
    _notebook(notebooks / "00_table.ipynb", WRITE_TABLE)
    _notebook(notebooks / "01_fail.ipynb", READ_TABLE_THEN_FAIL)
    steps = (
        Step("00", "00_table.ipynb", config_sections=("agent",)),
        Step("01", "01_fail.ipynb", config_sections=("grid",), needs=("00",)),
    )
    return dict(steps=steps, notebooks_dir=notebooks, results_dir=results, log=lambda _: None)


def _statuses(outcomes):
    return [o.status for o in outcomes]


@pytest.mark.slow
def test_second_run_skips_and_changes_rerun(project):
    first = reproduce([], only="00", **project)
    assert _statuses(first) == ["ran"]
    table = project["results_dir"] / "tables" / "sigma.csv"
    assert table.read_text() == "sigma\n0.4\n"
    assert (project["results_dir"] / "notebooks" / "00_table.ipynb").is_file()

    assert _statuses(reproduce([], only="00", **project)) == ["skipped"]
    # a section the step does not read: still skipped
    assert _statuses(reproduce(["grid.theta_step_deg=30"], only="00", **project)) == ["skipped"]
    # a section it reads: reruns, and the output follows the override
    assert _statuses(reproduce(["agent.sigma=0.3"], only="00", **project)) == ["ran"]
    assert table.read_text() == "sigma\n0.3\n"
    # --force reruns though nothing changed
    assert _statuses(reproduce(["agent.sigma=0.3"], only="00", force=True, **project)) == ["ran"]
    # a damaged output reruns the step
    table.write_text("sigma\n99\n")
    assert _statuses(reproduce(["agent.sigma=0.3"], only="00", **project)) == ["ran"]
    assert table.read_text() == "sigma\n0.3\n"


@pytest.mark.slow
def test_manifest_records_hashes_and_time(project):
    reproduce(["agent=nac"], only="00", **project)
    manifest = read_manifest(project["results_dir"], "00")
    assert set(manifest.fingerprint) == {"notebook", "config", "source", "inputs"}
    assert set(manifest.fingerprint["config"]) == {"agent"}
    assert "tables/sigma.csv" in manifest.outputs
    assert manifest.overrides == ["agent=nac"]
    assert manifest.wall_s > 0
    raw = json.loads((project["results_dir"] / "manifests" / "00.json").read_text())
    assert raw["package_version"]


@pytest.mark.slow
def test_failing_step_names_cell_and_keeps_earlier_results(project):
    reproduce([], only="00", **project)
    before = (project["results_dir"] / "tables" / "sigma.csv").read_text()
    with pytest.raises(PipelineError) as error:
        reproduce([], **project)
    message = str(error.value)
    assert "step 01 (01_fail.ipynb) failed in cell" in message
    assert "RuntimeError" in message and "deliberate failure after reading sigma=0.4" in message
    assert (project["results_dir"] / "tables" / "sigma.csv").read_text() == before
    assert read_manifest(project["results_dir"], "01") is None  # no manifest for a failed step
    assert not (project["results_dir"] / "notebooks" / "01_fail.ipynb").exists()


@pytest.mark.slow
def test_only_runs_what_the_step_needs(project):
    with pytest.raises(PipelineError):
        reproduce([], only="01", **project)
    # 00 ran first, as 01 needs it
    assert read_manifest(project["results_dir"], "00") is not None


def test_bad_override_fails_before_any_step(project):
    from pushpath.config import ConfigError

    with pytest.raises(ConfigError, match="agent.sigma"):
        reproduce(["agent.sigma=-1"], **project)
    assert not project["results_dir"].exists()


def test_unknown_step_is_named(project):
    with pytest.raises(KeyError, match="known steps: 00"):
        reproduce([], only="07", **project)


def test_source_hash_follows_only_declared_sources(tmp_path):
    from pushpath.pipeline.fingerprint import source_hash

    (tmp_path / "config").mkdir()
    for name in (*SHARED_SOURCES, "alpha.py", "beta.py"):
        if name != "config":
            (tmp_path / name).write_text(f"# {name}\n")
    (tmp_path / "config" / "x.py").write_text("x = 1\n")
    step = Step("00", "00_table.ipynb", config_sections=("agent",), sources=("alpha.py",))
    everything = Step("00", "00_table.ipynb", config_sections=("agent",))
    before, before_all = source_hash(step, tmp_path), source_hash(everything, tmp_path)
    (tmp_path / "beta.py").write_text("# changed\n")
    assert source_hash(step, tmp_path) == before  # not a declared source
    assert source_hash(everything, tmp_path) != before_all
    (tmp_path / "config" / "x.py").write_text("x = 2\n")
    assert source_hash(step, tmp_path) != before  # shared sources always count
    with pytest.raises(PipelineError, match="lists source 'gamma.py'"):
        source_hash(Step("00", "n", config_sections=(), sources=("gamma.py",)), tmp_path)


def test_config_files_hash_follows_the_listed_conf_files(tmp_path):
    from pushpath.pipeline.fingerprint import config_files_hash

    (tmp_path / "scene").mkdir()
    (tmp_path / "scene" / "a.yaml").write_text("k: 1\n")
    (tmp_path / "gp.yaml").write_text("k: 1\n")
    (tmp_path / "other.yaml").write_text("k: 1\n")
    step = Step("07", "n", config_sections=(), config_files=("scene", "gp.yaml"))
    before = config_files_hash(step, tmp_path)
    (tmp_path / "other.yaml").write_text("k: 2\n")
    assert config_files_hash(step, tmp_path) == before  # not listed
    (tmp_path / "scene" / "a.yaml").write_text("k: 2\n")
    after = config_files_hash(step, tmp_path)
    assert after["scene"] != before["scene"] and after["gp.yaml"] == before["gp.yaml"]
    with pytest.raises(PipelineError, match="lists config file 'missing'"):
        config_files_hash(Step("07", "n", config_sections=(), config_files=("missing",)), tmp_path)


def test_record_inputs_hash_follows_the_tables_of_the_listed_folders(tmp_path):
    from pushpath.pipeline.fingerprint import record_inputs_hash

    tables = tmp_path / "sensitivity" / "tables"
    tables.mkdir(parents=True)
    (tables / "best.csv").write_text("a\n1\n")
    step = Step("06", "n", config_sections=(), record_inputs=("sensitivity/tables",))
    before = record_inputs_hash(step, tmp_path)
    (tables / "notes.txt").write_text("not a table\n")
    assert record_inputs_hash(step, tmp_path) == before
    (tables / "best.csv").write_text("a\n2\n")
    changed = record_inputs_hash(step, tmp_path)
    assert changed != before
    (tables / "curve.png").write_bytes(b"\x89PNG")  # a figure counts too
    assert record_inputs_hash(step, tmp_path) != changed
    with pytest.raises(PipelineError, match=r"git checkout -- results/sweep"):
        record_inputs_hash(Step("06", "n", config_sections=(), record_inputs=("sweep",)), tmp_path)


@pytest.mark.slow
def test_scalar_keys_and_step_overrides_are_fingerprinted(project):
    from pushpath.config import compose_config, config_hash

    _notebook(project["notebooks_dir"] / "02_nac.ipynb", "x = 1")
    steps = (Step("02", "02_nac.ipynb", config_sections=("agent", "n_seeds"), agent="nac"),)
    run = dict(project, steps=steps)
    assert _statuses(reproduce([], **run)) == ["ran"]
    assert _statuses(reproduce([], **run)) == ["skipped"]
    manifest = read_manifest(project["results_dir"], "02")
    # the agent hashed is the one the notebook composes (nac), not the default (reinforce)
    assert manifest.fingerprint["config"]["agent"] == config_hash(
        compose_config(["agent=nac"])["agent"]
    )
    assert _statuses(reproduce(["n_seeds=3"], **run)) == ["ran"]  # a top-level scalar
    assert _statuses(reproduce(["n_seeds=3"], **run)) == ["skipped"]


def test_a_field_of_a_section_is_fingerprinted_alone():
    from pushpath.config import compose_config
    from pushpath.pipeline.fingerprint import config_prints
    from pushpath.pipeline.steps import step_by_number

    rbfn = step_by_number("03")  # of the agent, it reads the return's gamma and horizon
    prints = config_prints(rbfn, compose_config([]))
    assert prints == config_prints(rbfn, compose_config(["agent=nac", "agent.sigma=0.3"]))
    for changed in ("agent.gamma=0.9", "agent.horizon=5"):
        assert prints != config_prints(rbfn, compose_config([changed])), changed
    with pytest.raises(PipelineError, match="'agent.gamm'"):
        config_prints(Step("03", "n", config_sections=("agent.gamm",)), compose_config([]))


@pytest.mark.slow
def test_outputs_a_step_no_longer_writes_are_removed(project):
    (project["notebooks_dir"] / "00_table.ipynb").unlink()
    _notebook(
        project["notebooks_dir"] / "00_table.ipynb",
        WRITE_TABLE + '\n(out / "old.csv").write_text("x\\n1\\n")',
    )
    reproduce([], only="00", **project)
    old = project["results_dir"] / "tables" / "old.csv"
    assert old.is_file()
    _notebook(project["notebooks_dir"] / "00_table.ipynb", WRITE_TABLE)
    reproduce([], only="00", **project)
    assert not old.exists()
    assert (project["results_dir"] / "tables" / "sigma.csv").is_file()


@pytest.mark.slow  # runs a notebook twice
def test_a_run_copies_the_steps_whose_inputs_equal_its_reference_run(project, tmp_path):
    earlier = project["results_dir"]
    assert _statuses(reproduce(["agent.sigma=0.3"], only="00", **project)) == ["ran"]
    later = dict(project, results_dir=tmp_path / "later")
    copied = reproduce(["agent.sigma=0.3"], only="00", reference=earlier, **later)
    assert _statuses(copied) == ["copied"]
    table = "tables/sigma.csv"
    assert (later["results_dir"] / table).read_bytes() == (earlier / table).read_bytes()
    # another input than the reference's: recomputed
    other = dict(project, results_dir=tmp_path / "other")
    assert _statuses(reproduce(["agent.sigma=0.2"], only="00", reference=earlier, **other)) == [
        "ran"
    ]


def test_a_reference_that_is_not_a_run_is_refused(project, tmp_path):
    with pytest.raises(PipelineError, match="holds no manifests/"):
        reproduce(["agent.sigma=0.3"], only="00", reference=tmp_path / "nothing", **project)
    with pytest.raises(PipelineError, match="needs a run folder"):
        reproduce([], reference=project["results_dir"])


WRITE_PROGRESS_FOLDER = """
import os, time
from pathlib import Path
out = Path(results_dir) / "tables"
out.mkdir(parents=True, exist_ok=True)
started = time.time()
time.sleep(1.0)
name = Path(os.environ["PUSHPATH_PROGRESS"]).name
(out / f"progress_{name}.csv").write_text(f"folder,start,end\\n{name},{started},{time.time()}\\n")
"""


@pytest.mark.slow  # two notebooks in two kernels at once
def test_independent_steps_run_at_once_each_kernel_with_its_own_progress_folder(tmp_path):
    """Two steps that need nothing run in two slots at once; each kernel starts with its own
    step's progress folder in its environment (not the process's, which both share)."""
    notebooks = tmp_path / "notebooks"
    notebooks.mkdir()
    for number in ("00", "01"):
        _notebook(notebooks / f"{number}_progress.ipynb", WRITE_PROGRESS_FOLDER)
    steps = tuple(Step(n, f"{n}_progress.ipynb", config_sections=()) for n in ("00", "01"))
    results = tmp_path / "results"
    outcomes = reproduce(
        [], steps=steps, notebooks_dir=notebooks, results_dir=results, slots=2, log=print
    )
    assert _statuses(outcomes) == ["ran", "ran"]
    spans = {}
    for number in ("00", "01"):
        folder, start, end = (
            (results / "tables" / f"progress_{number}.csv").read_text().split()[1].split(",")
        )
        assert folder == number  # its own step's folder
        spans[number] = (float(start), float(end))
    (a0, a1), (b0, b1) = spans["00"], spans["01"]
    assert a0 < b1 and b0 < a1  # they overlapped


INTERRUPTED_RUN = """
import json, signal, sys
from pathlib import Path
signal.signal(signal.SIGINT, signal.default_int_handler)  # a shell may start us ignoring it
from pushpath.pipeline import Step, reproduce
notebooks, results = Path(sys.argv[1]), Path(sys.argv[2])
steps = tuple(Step(n, f"{n}_sleep.ipynb", config_sections=()) for n in ("00", "01"))
try:
    reproduce([], steps=steps, notebooks_dir=notebooks, results_dir=results, slots=2)
except KeyboardInterrupt:
    print("interrupted", flush=True)
"""


@pytest.mark.slow  # two kernels, interrupted
def test_ctrl_c_stops_every_running_step_and_leaves_no_staging(tmp_path):
    """Jupyter starts each kernel in a session of its own, so the terminal's Ctrl-C reaches
    only the pipeline: it interrupts every running step's kernel, each step removes its
    staging folder, and the run ends at once instead of after the steps."""
    import signal
    import subprocess
    import sys
    import time

    notebooks, results = tmp_path / "notebooks", tmp_path / "results"
    notebooks.mkdir()
    body = WRITE_PROGRESS_FOLDER.replace("time.sleep(1.0)", "time.sleep(120.0)")
    for number in ("00", "01"):
        _notebook(notebooks / f"{number}_sleep.ipynb", body)
    script = tmp_path / "run.py"
    script.write_text(INTERRUPTED_RUN)
    command = [sys.executable, str(script), str(notebooks), str(results)]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, text=True)
    staging = results / ".staging"
    deadline = time.monotonic() + 60
    while len(list(staging.glob("*/tables"))) < 2:  # both notebooks are in their cell
        assert time.monotonic() < deadline and process.poll() is None
        time.sleep(0.2)
    sent = time.monotonic()
    process.send_signal(signal.SIGINT)
    out, _ = process.communicate(timeout=60)
    assert time.monotonic() - sent < 30  # not the notebooks' 120 s
    assert "interrupted" in out
    assert not list(staging.iterdir()) and not (results / "tables").exists()
