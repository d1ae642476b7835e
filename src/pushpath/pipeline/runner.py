"""``pushpath reproduce``: run the numbered notebooks in order with papermill.

Each step runs only when something it depends on changed: the notebook, the
config sections it reads, the ``pushpath`` source, or the outputs of the steps
it needs. A step writes into a staging folder; only when the notebook finished
are its outputs moved into ``results/`` and its manifest written, so a failing
step leaves every earlier result intact.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from omegaconf import OmegaConf

from .. import __version__
from ..config import REPO_ROOT, compose_config, overrides_for_agent, to_validated
from ..files import file_sha256, tree_sha256, write_json_atomic
from .manifest import Manifest, read_manifest
from .steps import SHARED_SOURCES, STEPS, Step, with_needs

KERNEL_NAME = "pushpath"
NOTEBOOKS_DIR = REPO_ROOT / "notebooks"
RESULTS_DIR = REPO_ROOT / "results"
SOURCE_DIR = Path(__file__).resolve().parents[1]


class PipelineError(RuntimeError):
    """A step failed or cannot start; the message names the notebook, the cell and the fix."""


@dataclass
class StepOutcome:
    """What happened to one step of a run."""

    step: Step
    status: str  # "ran" or "skipped"
    wall_s: float


def _check_kernel() -> None:
    from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel

    try:
        KernelSpecManager().get_kernel_spec(KERNEL_NAME)
    except NoSuchKernel:
        raise PipelineError(
            f"no Jupyter kernel named {KERNEL_NAME!r}: run `make setup` (or "
            f"`{sys.executable} -m ipykernel install --sys-prefix --name {KERNEL_NAME}`)"
        ) from None


def source_hash(step: Step, root: Path = SOURCE_DIR) -> str:
    """sha256 of the ``pushpath`` sources the step depends on (all of them if undeclared)."""
    if step.sources is None:
        return tree_sha256(root)
    digest = hashlib.sha256()
    for name in sorted({*SHARED_SOURCES, *step.sources}):
        path = root / name
        if not path.exists():
            raise PipelineError(f"step {step.number} lists source {name!r}, not in {root}")
        digest.update(name.encode())
        digest.update((tree_sha256(path) if path.is_dir() else file_sha256(path)).encode())
    return digest.hexdigest()


def _config_hash(cfg, key: str) -> str:
    """Hash of the top-level ``key``: a section as is, a scalar (``n_seeds``) as ``{key: v}``."""
    from ..config import config_hash

    value = cfg[key]
    return config_hash(value if OmegaConf.is_config(value) else OmegaConf.create({key: value}))


def fingerprint(step: Step, cfg, notebooks_dir: Path, results_dir: Path) -> dict:
    """Everything a step's outputs depend on, as hashes.

    ``cfg`` is the config the step's notebook composes (for an agent's step,
    ``overrides_for_agent(overrides, step.agent)``).
    """

    inputs = {}
    for need in step.needs:
        manifest = read_manifest(results_dir, need)
        if manifest is None:
            raise PipelineError(f"step {step.number} needs step {need}, which has not run")
        inputs.update(manifest.data_outputs())
    return {
        "notebook": file_sha256(notebooks_dir / step.notebook),
        "config": {key: _config_hash(cfg, key) for key in step.config_sections},
        "source": source_hash(step),
        "inputs": inputs,
    }


def _is_current(step: Step, prints: dict, results_dir: Path) -> bool:
    manifest = read_manifest(results_dir, step.number)
    return (
        manifest is not None
        and manifest.fingerprint == prints
        and manifest.outputs_intact(results_dir)
    )


def _execute(
    step: Step, overrides: list[str], notebooks_dir: Path, staging: Path, results_dir: Path
) -> None:
    import papermill
    from papermill.exceptions import PapermillExecutionError

    executed = staging / "notebooks" / step.notebook
    executed.parent.mkdir(parents=True, exist_ok=True)
    try:
        papermill.execute_notebook(
            str(notebooks_dir / step.notebook),
            str(executed),
            parameters={
                "overrides": list(overrides),
                "results_dir": str(staging),
                "inputs_dir": str(results_dir),
            },
            kernel_name=KERNEL_NAME,
            cwd=str(notebooks_dir),
            progress_bar=sys.stderr.isatty(),
            log_output=False,
        )
    except PapermillExecutionError as error:
        raise PipelineError(
            f"step {step.number} ({step.notebook}) failed in cell {error.exec_count} "
            f"with {error.ename}: {error.evalue}\n"
            f"--- cell source ---\n{error.source}\n"
            f"--- traceback ---\n" + "\n".join(error.traceback) + "\n"
            f"executed copy kept at {executed}; earlier results are untouched"
        ) from None


def _promote(staging: Path, results_dir: Path) -> dict[str, str]:
    """Move every staged file into results/ (one rename each); their hashes by relative path."""
    outputs = {}
    for path in sorted(p for p in staging.rglob("*") if p.is_file()):
        relative = path.relative_to(staging)
        target = results_dir / relative
        target.parent.mkdir(parents=True, exist_ok=True)
        outputs[str(relative)] = file_sha256(path)
        os.replace(path, target)
    return outputs


def reproduce(
    overrides: list[str] = (),
    *,
    force: bool = False,
    only: str | None = None,
    steps: tuple[Step, ...] = STEPS,
    notebooks_dir: Path = NOTEBOOKS_DIR,
    results_dir: Path = RESULTS_DIR,
    log=print,
) -> list[StepOutcome]:
    """Run the pipeline (or ``only`` one step and what it needs) under ``overrides``."""
    overrides = list(overrides)
    cfg = compose_config(overrides)
    to_validated(cfg)  # a bad override fails here, before any notebook runs
    _check_kernel()
    plan = with_needs(only, steps) if only is not None else list(steps)
    results_dir = Path(results_dir)
    outcomes = []
    for index, step in enumerate(plan, start=1):
        head = f"[{index}/{len(plan)}] {step.name}"
        step_cfg = (
            compose_config(overrides_for_agent(overrides, step.agent)) if (step.agent) else cfg
        )
        prints = fingerprint(step, step_cfg, notebooks_dir, results_dir)
        if not force and _is_current(step, prints, results_dir):
            log(f"{head}: skipped (unchanged since its last run)")
            outcomes.append(StepOutcome(step, "skipped", 0.0))
            continue
        log(f"{head}: running ...")
        staging = results_dir / ".staging" / f"{step.number}-{os.getpid()}"
        shutil.rmtree(staging, ignore_errors=True)
        start = time.perf_counter()
        _execute(step, overrides, notebooks_dir, staging, results_dir)
        wall_s = time.perf_counter() - start
        previous = read_manifest(results_dir, step.number)
        outputs = _promote(staging, results_dir)
        for relative in set(previous.outputs if previous else ()) - set(outputs):
            (results_dir / relative).unlink(missing_ok=True)  # no longer written by the step
        shutil.rmtree(staging, ignore_errors=True)
        manifest = Manifest(
            step=step.number,
            notebook=step.notebook,
            fingerprint=prints,
            outputs=outputs,
            overrides=overrides,
            profile=OmegaConf.select(cfg, "profile.name"),
            package_version=__version__,
            wall_s=round(wall_s, 2),
        )
        write_json_atomic(manifest.path(results_dir), manifest.to_json())
        log(f"{head}: done in {wall_s:.1f} s, {len(outputs)} files")
        outcomes.append(StepOutcome(step, "ran", wall_s))
    return outcomes
