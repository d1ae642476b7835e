"""A step reruns when code it runs changes: its declared sources cover what its module imports."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from pushpath.pipeline.steps import SHARED_SOURCES, STEPS

pytestmark = pytest.mark.slow  # a Python subprocess per step

PACKAGE = Path(__import__("pushpath").__file__).parent
NOT_RESULTS = ("pipeline/", "registration.py", "runs.py", "cli.py")
"""Imported along the way, but they decide where and how a step runs, not its numbers."""


def _imported_files(module: str) -> set[str]:
    """pushpath files (relative to the package) that importing ``module`` loads."""
    code = (
        "import json, sys; import importlib; importlib.import_module(sys.argv[1]); "
        "print(json.dumps([m.__file__ for n, m in list(sys.modules.items()) "
        "if n.startswith('pushpath') and getattr(m, '__file__', None)]))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, module], capture_output=True, text=True, check=True
    ).stdout
    return {str(Path(f).resolve().relative_to(PACKAGE.resolve())) for f in json.loads(out)}


def _covered(path: str, sources: tuple[str, ...]) -> bool:
    return any(path == s or path.startswith(s.rstrip("/") + "/") for s in sources)


@pytest.mark.parametrize("step", [s for s in STEPS if s.module], ids=lambda s: s.name)
def test_declared_sources_cover_the_step_modules_imports(step):
    declared = (*SHARED_SOURCES, *step.sources, *NOT_RESULTS)
    missing = sorted(
        path
        for path in _imported_files(f"pushpath.steps.{step.module}")
        if not _covered(path, declared)
    )
    assert not missing, f"step {step.number} runs {missing}: add them to its sources="
