"""Every notebook: stored clean, parameterised, registered, and runs under the smoke profile."""

from __future__ import annotations

import ast
import json
import subprocess

import pandas as pd
import pytest

from pushpath.pipeline import STEPS
from pushpath.pipeline.runner import NOTEBOOKS_DIR

from ..conftest import with_venv_tools

NOTEBOOKS = sorted(NOTEBOOKS_DIR.glob("*.ipynb"))


def test_every_notebook_is_a_pipeline_step():
    assert sorted(p.name for p in NOTEBOOKS) == sorted(s.notebook for s in STEPS)
    assert [s.number for s in STEPS] == sorted(s.number for s in STEPS)
    for step in STEPS:
        assert step.notebook.startswith(step.number + "_")


def _source(cell: dict) -> str:
    """A cell's text (the JSON stores it as a string or a list of lines)."""
    source = cell["source"]
    return source if isinstance(source, str) else "".join(source)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_is_stored_clean_and_parameterised(path):
    nb = json.loads(path.read_text())  # the JSON itself: nbformat's import alone costs seconds
    assert nb["nbformat"] == 4
    code = [c for c in nb["cells"] if c["cell_type"] == "code"]
    assert all(not c["outputs"] and c["execution_count"] is None for c in code), (
        "stored with outputs"
    )
    tagged = [c for c in nb["cells"] if "parameters" in c.get("metadata", {}).get("tags", [])]
    assert len(tagged) == 1, "exactly one cell tagged 'parameters'"
    assigned = {}
    for node in ast.parse(_source(tagged[0])).body:
        assert isinstance(node, ast.AnnAssign), "the parameters cell only assigns parameters"
        assigned[node.target.id] = ast.literal_eval(node.value)
    assert assigned.get("overrides") == [], "parameters cell holds `overrides: list = []`"
    assert set(assigned) <= {"overrides", "results_dir", "inputs_dir"}
    assert nb["metadata"]["kernelspec"]["name"] == "pushpath"


@pytest.mark.slow
def test_every_notebook_is_valid_nbformat_4():
    import nbformat

    for path in NOTEBOOKS:
        nbformat.validate(nbformat.read(path, as_version=4))


@pytest.fixture(scope="module")
def smoke_results(smoke_pipeline):
    """The smoke reproduction's run folder and the step lines of its log."""
    results, log = smoke_pipeline
    return results, [line for line in log.splitlines() if line.startswith("[")]


@pytest.mark.slow
def test_every_notebook_runs_under_smoke(smoke_results):
    results, lines = smoke_results
    ran = [line for line in lines if ": done in " in line]
    assert len(ran) == len(STEPS), lines  # every step computed, none skipped or copied
    for step in STEPS:
        assert (results / "notebooks" / step.notebook).is_file()
        assert (results / "manifests" / f"{step.number}.json").is_file()
    assert (results / "results.md").is_file()  # the run's own results page


@pytest.mark.slow
def test_parameters_notebook_reports_smoke_changes(smoke_results):
    results, _ = smoke_results
    table = pd.read_csv(results / "tables" / "parameters.csv")
    differing = set(table.loc[~table.matches, "config_key"])
    assert differing == {
        "agent.max_episodes",
        "grid.theta_step_deg",
        "grid.alpha_step_deg",
        "grid.lengths_mm",
    }
    assert not (results / ".staging").exists() or not any((results / ".staging").iterdir())


@pytest.mark.slow
def test_the_figures_command_redraws_what_the_kernels_drew_byte_for_byte(smoke_results, tmp_path):
    """The README's ``pushpath figures``, as a user types it, on the smoke run: the figures
    are a reproducible function of the data files (seeded jitter, no timestamps)."""
    results, _ = smoke_results
    command = ["pushpath", "figures", "--results", str(results), "--out", str(tmp_path)]
    done = subprocess.run(
        command, env=with_venv_tools(), capture_output=True, text=True, timeout=900
    )
    assert done.returncode == 0, done.stderr[-3000:]
    drawn = {p.name for p in (results / "figures").glob("*.png")}
    written = {p.name for p in (tmp_path / "figures").glob("*.png")}
    assert written == drawn and f"{len(drawn)} figures from {results}" in done.stdout
    for name in sorted(written):
        assert (tmp_path / "figures" / name).read_bytes() == (
            results / "figures" / name
        ).read_bytes(), name


@pytest.mark.slow
def test_no_table_cell_holds_a_newline(smoke_results):
    results, _ = smoke_results
    for path in [*results.glob("tables/*.csv"), *results.glob("data/*.csv")]:
        frame = pd.read_csv(path)
        text = frame.select_dtypes(include=["object", "str"])  # text: str, or mixed objects
        assert not text.apply(lambda col: col.astype(str).str.contains("\n")).any().any(), path


@pytest.mark.slow
def test_the_comparison_writes_the_push_animation(smoke_results):
    from PIL import Image

    from pushpath.config import load_config

    results, _ = smoke_results
    cfg = load_config(["profile=smoke"]).animation
    with Image.open(results / "figures" / "push_animation.gif") as gif:
        assert gif.n_frames == cfg.frames
        assert gif.size == (2 * cfg.width_px, cfg.height_px)  # learned path | straight push
