"""A step reruns when code it runs changes: its declared sources cover what its module imports."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from pushpath.pipeline.steps import SHARED_SOURCES, STEPS

pytestmark = pytest.mark.slow  # a Python subprocess

PACKAGE = Path(__import__("pushpath").__file__).parent
NOT_RESULTS = ("pipeline/", "registration.py", "runs.py", "cli.py")
"""Imported along the way, but they decide where and how a step runs, not its numbers."""

STEP_MODULES = {s.name: f"pushpath.steps.{s.module}" for s in STEPS if s.module}

IMPORTS_PER_MODULE = r"""
import importlib, json, os, sys, traceback
import pushpath  # every module of the package imports this first, so each child has it anyway
import cma, cv2, hydra, IPython, matplotlib.pyplot, pandas, pybullet, scipy.stats, seaborn  # shared
import sklearn, stable_baselines3, torch.utils.data, tqdm.auto  # (none of them imports pushpath)

assert not [m for m in sys.modules if m.startswith("pushpath.steps")]
found = {}
for module in sys.argv[1:]:
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # a fresh import of one module, in a copy of this process
        os.close(read)
        try:
            importlib.import_module(module)
            files = [m.__file__ for n, m in list(sys.modules.items())
                     if n.startswith("pushpath") and getattr(m, "__file__", None)]
            with os.fdopen(write, "w") as pipe:
                json.dump(files, pipe)
        except BaseException:
            traceback.print_exc()
            os._exit(1)
        os._exit(0)
    os.close(write)
    with os.fdopen(read) as pipe:
        text = pipe.read()
    if os.waitpid(pid, 0)[1]:
        sys.exit(f"importing {module} failed")
    found[module] = json.loads(text)
print(json.dumps(found))
"""
"""A subprocess that imports each module given in a fork of itself: what a fresh process
importing it would load of pushpath, at the cost of one interpreter start for all of them."""


@pytest.fixture(scope="module")
def imported_files() -> dict[str, set[str]]:
    """Step module -> the pushpath files (relative to the package) that importing it loads."""
    modules = sorted(set(STEP_MODULES.values()))
    out = subprocess.run(
        [sys.executable, "-c", IMPORTS_PER_MODULE, *modules],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    root = PACKAGE.resolve()
    return {
        module: {str(Path(f).resolve().relative_to(root)) for f in files}
        for module, files in json.loads(out).items()
    }


def _covered(path: str, sources: tuple[str, ...]) -> bool:
    return any(path == s or path.startswith(s.rstrip("/") + "/") for s in sources)


@pytest.mark.parametrize("step", [s for s in STEPS if s.module], ids=lambda s: s.name)
def test_declared_sources_cover_the_step_modules_imports(step, imported_files):
    declared = (*SHARED_SOURCES, *step.sources, *NOT_RESULTS)
    files = imported_files[STEP_MODULES[step.name]]
    assert any(f.startswith(f"steps/{step.module}") for f in files)  # the child imported it
    missing = sorted(path for path in files if not _covered(path, declared))
    assert not missing, f"step {step.number} runs {missing}: add them to its sources="
