"""Shared fixtures: no test writes into the repo's runs/, .cache/ or committed results/."""

from __future__ import annotations

import pytest


@pytest.fixture(autouse=True)
def isolated_run_folders(tmp_path_factory, monkeypatch):
    """Point the run folders, the local skip cache and the failed-notebook folder at a
    temporary folder (the committed results/ stay the repo's, read only)."""
    import pushpath.pipeline.runner as runner
    import pushpath.runs as runs

    root = tmp_path_factory.mktemp("repo-local")
    monkeypatch.setattr(runs, "RUNS_DIR", root / "runs")
    monkeypatch.setattr(runner, "LOCAL_CACHE", root / ".cache" / "pipeline")
    monkeypatch.setattr(runner, "FAILED_DIR", root / ".cache" / "pipeline" / "failed")
    return root
