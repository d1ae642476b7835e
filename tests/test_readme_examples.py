"""Every command the README shows runs, at the smallest profile that exercises it.

The commands are read from README.md's ``bash`` blocks, so a new example without a test
here fails :func:`test_every_readme_command_has_a_test`. Each runs as a user would type it
(a subprocess of the venv's tools, from the repo root), with ``profile=smoke`` added where it
computes; pipeline runs copy the steps their inputs share with one smoke run of the whole
pipeline (``--reference``), so each recomputes only what its own overrides change.
"""

from __future__ import annotations

import re
import shlex
import subprocess
from pathlib import Path

import pytest

from pushpath.pipeline import STEPS

from .conftest import SMOKE_REPRODUCTION as BASE  # the run every pipeline example copies from
from .conftest import with_venv_tools

REPO = Path(__file__).resolve().parents[1]
SMOKE = "profile=smoke"

SMOKE_FORM = {
    BASE: None,  # run once per session by the `smoke_pipeline` fixture
    ".venv/bin/pushpath reproduce agent=nac agent.sigma=0.3": [
        "pushpath reproduce agent=nac agent.sigma=0.3 profile=smoke --reference {smoke}"
    ],
    ".venv/bin/pushpath reproduce --only 04 reward.visual_unit=rad": [
        "pushpath reproduce --only 04 reward.visual_unit=rad profile=smoke --reference {smoke}"
    ],
    ".venv/bin/pushpath config agent=nac": ["pushpath config agent=nac"],
    ".venv/bin/pushpath train agent=nac reward=visual_haptic n_seeds=30": [
        "pushpath train agent=nac reward=visual_haptic n_seeds=30 profile=smoke"
    ],
    ".venv/bin/pushpath train -m agent=reinforce,nac hydra/launcher=joblib": [
        "pushpath train -m agent=reinforce,nac hydra/launcher=joblib profile=smoke"
    ],
}
"""README command -> the commands this test runs for it (``{smoke}``: the smoke run)."""

COVERED_ELSEWHERE = {
    "make reproduce": "the canonical run itself (docs/reproducing.md times it); its smoke form is "
    "the base run here",
    "make test": "this test suite (CI's .ci/run calls it)",
    ".venv/bin/pushpath figures": "tests/pipeline/test_notebooks.py runs it on the smoke run "
    "(--results) and compares every figure byte for byte with the one its notebook drew",
    ".venv/bin/pushpath sweep": "the 16-cell multirun; tests/readings/test_sweep.py runs a "
    "2x2 corner of the same multirun in a subprocess and checks it against in-process cells",
    ".venv/bin/pushpath paths": "learning and searching in physics (about 25 min); "
    "tests/pathstudy/test_command.py runs the same study on a tiny size twice (the rerun "
    "runs no job) and the command's refusals",
    ".venv/bin/pushpath refine": "the refinement loop and its blind comparison (about 3 min); "
    "tests/refinement/test_command.py runs the same on a tiny size for every simulator",
    ".venv/bin/pushpath sensitivity": "the four-round sweep of about an hour; "
    "tests/sensitivity/test_job.py runs the same command on a tiny grid at the smoke profile, "
    "twice (the rerun must run no job)",
}
"""README commands not run here, each with where it is run instead."""


def readme_commands(readme: Path = REPO / "README.md") -> list[str]:
    """The commands of the README's ``bash`` blocks, comments stripped."""
    blocks = re.findall(r"```bash\n(.*?)```", readme.read_text(), flags=re.S)
    lines = (line.split(" #")[0].strip() for block in blocks for line in block.splitlines())
    return [line for line in lines if line]


def run(command: str, **format_args) -> subprocess.CompletedProcess:
    """``command`` from the repo root, the venv's tools first on PATH; fails on non-zero."""
    argv = shlex.split(command.format(**format_args))
    done = subprocess.run(
        argv, cwd=REPO, env=with_venv_tools(), capture_output=True, text=True, timeout=1800
    )
    assert done.returncode == 0, f"{command}: exit {done.returncode}\n{done.stderr[-3000:]}"
    return done


def test_every_readme_command_has_a_test():
    commands = readme_commands()
    assert BASE in commands
    untested = [c for c in commands if c not in SMOKE_FORM and c not in COVERED_ELSEWHERE]
    assert not untested, f"README commands without a test in {Path(__file__).name}: {untested}"
    stale = [c for c in (*SMOKE_FORM, *COVERED_ELSEWHERE) if c not in commands]
    assert not stale, f"tests of commands the README no longer shows: {stale}"


@pytest.mark.slow
def test_the_smoke_reproduction_runs_every_step(smoke_pipeline):
    folder, _ = smoke_pipeline
    assert sorted(p.name for p in (folder / "manifests").glob("0*.json")) == [
        f"{step.number}.json" for step in STEPS
    ]


def _examples(needs_smoke_run: bool) -> list[str]:
    return [
        command
        for command, forms in SMOKE_FORM.items()
        if forms and any("{smoke}" in form for form in forms) == needs_smoke_run
    ]


@pytest.mark.slow
@pytest.mark.parametrize("readme_command", _examples(True), ids=lambda c: c[14:])
def test_readme_pipeline_command_runs(readme_command, smoke_pipeline):
    for command in SMOKE_FORM[readme_command]:
        run(command, smoke=smoke_pipeline[0])


@pytest.mark.slow
@pytest.mark.parametrize("readme_command", _examples(False), ids=lambda c: c[14:])
def test_readme_command_runs(readme_command):
    for command in SMOKE_FORM[readme_command]:
        run(command)
