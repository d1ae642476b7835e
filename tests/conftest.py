"""Shared fixtures: no test writes into the repo's runs/, .cache/ or committed results/.

The session moves ``runs/`` and every cache (``$PUSHPATH_RUNS``, ``$PUSHPATH_CACHE``) to a
temporary folder before ``pushpath`` is imported, so processes the tests start (notebook
kernels, workers, Hydra jobs) inherit it too; :func:`working_tree_untouched` fails the
session if a test left a file in the checkout anyway.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SESSION_ROOT = Path(tempfile.mkdtemp(prefix="pushpath-tests-"))
os.environ["PUSHPATH_RUNS"] = str(SESSION_ROOT / "runs")
os.environ["PUSHPATH_CACHE"] = str(SESSION_ROOT / ".cache")

import pushpath  # noqa: E402, F401  (its numerical pins, before a test module loads numpy)

IGNORED_NOISE = ("__pycache__", ".pytest_cache", ".ruff_cache")
"""Caches of the tools themselves (Python's bytecode, pytest's, ruff's): not the tests'."""


def checkout_state(repo: Path = REPO) -> dict[str, tuple[int, int]]:
    """(size, mtime) of every file git would show or ignore in the checkout, less the tools'
    own caches and .venv: what a test run must leave as it found it."""
    listed = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "-x", ".venv", "-z"],  # and ignored ones
        cwd=repo,
        capture_output=True,
        check=True,
    ).stdout.split(b"\0")
    state = {}
    for name in filter(None, (entry.decode() for entry in listed)):
        if name.startswith(".venv/") or any(part in IGNORED_NOISE for part in name.split("/")):
            continue
        path = repo / name
        if path.is_file():
            stat = path.stat()
            state[name] = (stat.st_size, stat.st_mtime_ns)
    return state


@pytest.fixture(scope="session", autouse=True)
def working_tree_untouched():
    """Fail the session when its tests created, changed or removed a file in the checkout."""
    before = checkout_state()
    yield
    after = checkout_state()
    changed = sorted(
        name for name in set(before) | set(after) if before.get(name) != after.get(name)
    )
    shutil.rmtree(SESSION_ROOT, ignore_errors=True)
    assert not changed, f"the tests wrote into the checkout: {changed[:20]}"


@pytest.fixture(autouse=True)
def isolated_run_folders(tmp_path_factory, monkeypatch):
    """Point the run folders, the local skip cache and the failed-notebook folder at a
    temporary folder per test (the committed results/ stay the repo's, read only)."""
    import pushpath.pipeline.runner as runner
    import pushpath.runs as runs

    root = tmp_path_factory.mktemp("repo-local")
    monkeypatch.setattr(runs, "RUNS_DIR", root / "runs")
    monkeypatch.setattr(runner, "LOCAL_CACHE", root / ".cache" / "pipeline")
    monkeypatch.setattr(runner, "FAILED_DIR", root / ".cache" / "pipeline" / "failed")
    return root
