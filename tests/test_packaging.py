"""pushpath as a package: its declared dependencies are what it imports, and a wheel,
installed into a fresh venv, imports and composes its config outside any checkout."""

from __future__ import annotations

import ast
import importlib.metadata
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import tomllib
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
SRC = REPO / "src" / "pushpath"


def normalise(name: str) -> str:
    """A distribution name as PEP 503 compares them (``scikit_learn`` == ``scikit-learn``)."""
    return re.sub(r"[-_.]+", "-", name).lower()


def declared_dependencies() -> set[str]:
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    return {
        normalise(re.split(r"[\s<>=!~;\[]", spec, maxsplit=1)[0])
        for spec in project["dependencies"]
    }


def imported_top_level(src: Path = SRC) -> set[str]:
    """The top-level names of every absolute import in ``src`` (in functions too)."""
    names = set()
    for path in src.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names |= {alias.name.partition(".")[0] for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names.add(node.module.partition(".")[0])
    return names


def test_every_imported_package_is_a_declared_dependency():
    third_party = imported_top_level() - set(sys.stdlib_module_names) - {"pushpath", "__future__"}
    providers = importlib.metadata.packages_distributions()
    unknown = sorted(name for name in third_party if name not in providers)
    assert unknown == [], f"imports no installed distribution provides: {unknown}"
    needed = {normalise(dist) for name in third_party for dist in providers[name]}
    assert needed - declared_dependencies() == set(), "imported but not in pyproject.toml"
    assert {"stable-baselines3", "scikit-learn", "cma", "joblib"} <= needed  # the check sees them


def build_wheel(target: Path) -> Path:
    """A wheel of the checkout, built from a copy (a build leaves build/ beside its sources)."""
    source = target / "source"
    source.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(REPO / name, source / name)
    noise = shutil.ignore_patterns("__pycache__", "*.egg-info")
    for name in ("src", "conf"):
        shutil.copytree(REPO / name, source / name, symlinks=True, ignore=noise)
    wheels = target / "wheels"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation"]
        + ["--quiet", "--wheel-dir", str(wheels), str(source)],
        check=True,
        capture_output=True,
    )
    (wheel,) = wheels.glob("pushpath-*.whl")
    return wheel


def fresh_venv(folder: Path) -> Path:
    """A venv without pushpath whose interpreter sees this venv's packages (a .pth file)
    but neither the checkout nor the editable install's finder (a .pth line adds a folder
    to sys.path; the .pth files inside it, the editable finder's among them, do not run)."""
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(folder)], check=True)
    python = folder / "bin" / "python"
    site = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    ours = dict.fromkeys([sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]])
    (Path(site) / "project_packages.pth").write_text("".join(f"{p}\n" for p in ours))
    return python


@pytest.mark.slow
def test_a_wheel_in_a_fresh_venv_imports_and_composes_the_config_outside_a_checkout(tmp_path):
    wheel = build_wheel(tmp_path)
    names = set(__import__("zipfile").ZipFile(wheel).namelist())
    assert {"pushpath/conf/config.yaml", "pushpath/conf/agent/nac.yaml"} <= names
    python = fresh_venv(tmp_path / "venv")
    subprocess.run(
        [sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps"]
        + ["--no-index", "--quiet", str(wheel)],
        check=True,
        capture_output=True,
    )
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    where = subprocess.run(
        [
            str(python),
            "-c",
            "import pushpath, pushpath.config as c; print(pushpath.__file__);"
            "print(c.CONF_DIR); print(c.REPO_ROOT)",
        ],
        cwd=outside,
        env=env,
        check=True,
        capture_output=True,
        text=True,
    ).stdout.split()
    installed = tmp_path / "venv"
    assert all(Path(p).is_relative_to(installed) for p in where[:2]), where  # not the checkout
    assert Path(where[2]) == outside  # outside a checkout, folders go under the current one
    printed = subprocess.run(
        [str(installed / "bin" / "pushpath"), "config", "agent=nac"],
        cwd=outside,
        env=env,
        capture_output=True,
        text=True,
    )
    assert printed.returncode == 0, printed.stderr
    config = yaml.safe_load(printed.stdout)
    assert config["agent"]["learning_rate"] == 0.5 and config["report"]["curve_window"] == 25


@pytest.mark.slow  # a fresh interpreter: this one has imported everything
def test_a_process_that_fits_no_regressor_does_not_import_scikit_learn():
    """The steps, the training app and the simulator package import scikit-learn only where a
    GP is fitted or the RBFN cross-validated (it costs every notebook kernel and worker about
    0.3 s of start-up otherwise); a fit still finds it."""
    steps = ", ".join(f"pushpath.steps.{name}" for name in ("learning", "comparison", "robustness"))
    code = (
        f"import sys, pushpath.surrogate, pushpath.agents.app, {steps}\n"
        "assert 'sklearn' not in sys.modules, 'sklearn imported'\n"
        "from pushpath.surrogate.crossval import folds\n"
        "import numpy as np\n"
        "assert len(folds(np.arange(12.0).reshape(4, 3), 2, 0)) == 2\n"
        "assert 'sklearn' in sys.modules\n"
    )
    in_a_fresh_interpreter(code)


@pytest.mark.slow  # a fresh interpreter: this one has imported everything
def test_a_worker_that_trains_or_pushes_does_not_import_matplotlib():
    """The modules whose functions run in worker processes (step 07's jobs, a cell's training,
    a density grid, the learning steps' extra runs) compute without loading matplotlib or
    seaborn (about 0.7 s of a spawned worker's start-up, where workers cannot be forked);
    the figures still find them."""
    workers = "pushpath.robustness.jobs, pushpath.readings.cell, pushpath.density.runner"
    code = (
        f"import sys, pushpath.agents.curves, {workers}\n"
        "loaded = [m for m in ('matplotlib', 'seaborn') if m in sys.modules]\n"
        "assert not loaded, f'{loaded} imported'\n"
        "from pushpath.agents.plots import plot_curves\n"
        "assert 'matplotlib.pyplot' in sys.modules\n"
    )
    in_a_fresh_interpreter(code)


def in_a_fresh_interpreter(code: str) -> None:
    """Run ``code`` in a new Python process of this venv; fail with its error output."""
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
