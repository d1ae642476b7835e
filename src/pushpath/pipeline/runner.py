"""``pushpath reproduce``: run the numbered notebooks with papermill, each after the steps
it needs (several at once, :mod:`.schedule`).

Each step runs only when something it depends on changed: the notebook, the
config sections it reads, the ``pushpath`` source, or the outputs of the steps
it needs. A step writes into a staging folder; only when the notebook finished
are its outputs moved into ``results/`` and its manifest written, so a failing
step leaves every earlier result intact.
"""

from __future__ import annotations

import os
import shutil
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from omegaconf import OmegaConf

from .. import __version__
from ..config import REPO_ROOT, compose_config, to_validated, variant_overrides
from ..files import file_sha256, write_json_atomic
from ..locks import Busy, exclusive
from ..progress import STATUS_ENV
from ..runs import COMMITTED_RESULTS, LOCAL_CACHE, open_run
from .fingerprint import PipelineError, fingerprint, is_current, reference_match
from .heartbeat import heartbeat, pid_alive
from .kernel import interrupt_kernels, with_environment
from .manifest import MANIFEST_DIR, Manifest, read_manifest
from .results_page import write_results_page
from .schedule import default_slots, niceness, run_by_needs
from .steps import STEPS, Step, with_needs

KERNEL_NAME = "pushpath"
NOTEBOOKS_DIR = REPO_ROOT / "notebooks"
STAGING_DIR = ".staging"
FAILED_DIR = LOCAL_CACHE / "failed"
"""Executed copies of failed notebooks (with their tracebacks), kept for reading."""


@dataclass
class StepOutcome:
    """What happened to one step of a run."""

    step: Step
    status: str  # "ran" or "skipped"
    wall_s: float


def _check_kernel() -> None:
    from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel

    from .kernel import kernel_is_pinned

    try:
        KernelSpecManager().get_kernel_spec(KERNEL_NAME)
    except NoSuchKernel:
        raise PipelineError(
            f"no Jupyter kernel named {KERNEL_NAME!r}: run `make setup` (or "
            f"`{sys.executable} -m ipykernel install --sys-prefix --name {KERNEL_NAME}` "
            f"and `{sys.executable} -m pushpath.pipeline.kernel`)"
        ) from None
    if not kernel_is_pinned(KERNEL_NAME):
        raise PipelineError(
            f"the Jupyter kernel {KERNEL_NAME!r} starts without the numerical pins: run "
            f"`make setup` (or `{sys.executable} -m pushpath.pipeline.kernel`)"
        )


def _execute(
    step: Step,
    overrides: list[str],
    notebooks_dir: Path,
    staging: Path,
    results_dir: Path,
    failed_dir: Path,
    progress: Path,
    niceness: int = 0,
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
            kernel_manager_class=with_environment({STATUS_ENV: str(progress)}, niceness),
            cwd=str(notebooks_dir),
            progress_bar=sys.stderr.isatty(),
            log_output=False,
        )
    except PapermillExecutionError as error:
        kept = failed_dir / step.notebook
        kept.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(executed, kept)
        raise PipelineError(
            f"step {step.number} ({step.notebook}) failed in cell {error.exec_count} "
            f"with {error.ename}: {' '.join(str(error.evalue).split())} (cell source and "
            f"traceback: {kept}; "
            f"earlier results are untouched)"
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


def _copy_reference(manifest: Manifest, reference: Path, results_dir: Path) -> dict[str, str]:
    """Copy a reference step's outputs into a run folder (write, then rename)."""
    for relative in manifest.outputs:
        target = results_dir / relative
        target.parent.mkdir(parents=True, exist_ok=True)
        part = target.with_name(f".{target.name}.part")
        shutil.copyfile(reference / relative, part)
        os.replace(part, target)
    return dict(manifest.outputs)


def remove_stale_staging(results_dir: Path) -> list[Path]:
    """Remove staging folders left by runs that are no longer alive (``NN-<pid>``)."""
    removed = []
    for folder in sorted((Path(results_dir) / STAGING_DIR).glob("*-*")):
        pid = folder.name.rsplit("-", 1)[-1]
        if not pid.isdigit() or not pid_alive(int(pid)):
            shutil.rmtree(folder, ignore_errors=True)
            removed.append(folder)
    return removed


@dataclass(frozen=True)
class Target:
    """Where a run writes (``results_dir``) and where it keeps its skip cache."""

    results_dir: Path
    cache_dir: Path
    canonical: bool
    reference: Path | None = None
    """Where a step with the same inputs is copied from instead of recomputed (None: the
    canonical run, which recomputes)."""

    @property
    def results_page(self) -> Path:
        """Where the run's generated results page goes: ``docs/results.md`` beside the
        committed record for the canonical run, else ``results.md`` in the run folder."""
        if self.canonical:
            return self.results_dir.parent / "docs" / "results.md"
        return self.results_dir / "results.md"

    @property
    def failed_dir(self) -> Path:
        """Where executed copies of failed notebooks are kept (outside the results)."""
        return FAILED_DIR if self.canonical else self.results_dir / "failed"

    @classmethod
    def of(
        cls,
        overrides: list[str],
        results_dir: Path | None,
        run: str | None,
        reference: Path | None = None,
    ) -> Target:
        """The committed record for the canonical run (no overrides), else a run folder that
        copies unchanged steps from ``reference`` (default: the committed record)."""
        if results_dir is None and run is None and not overrides:
            if reference is not None:
                raise PipelineError(
                    "the canonical run recomputes every step; --reference needs a run folder "
                    "(overrides or --run NAME)"
                )
            return cls(COMMITTED_RESULTS, LOCAL_CACHE / "results", True)
        if results_dir is None:
            results_dir = open_run(overrides, name=run)
        results_dir = Path(results_dir)
        canonical = results_dir.resolve() == COMMITTED_RESULTS.resolve()
        if canonical and overrides:
            raise PipelineError(
                f"only the canonical run (no overrides) writes {COMMITTED_RESULTS}; "
                "drop results_dir to write a run folder under runs/"
            )
        if canonical:
            return cls(results_dir, LOCAL_CACHE / "results", True)
        if reference is None:
            reference = COMMITTED_RESULTS
        elif not (Path(reference) / MANIFEST_DIR).is_dir():
            raise PipelineError(
                f"--reference {reference} holds no {MANIFEST_DIR}/: name a results folder a "
                "pushpath reproduce wrote (results/ or a run folder under runs/)"
            )
        elif Path(reference).resolve() == results_dir.resolve():
            raise PipelineError(f"--reference {reference} is the folder this run writes")
        return cls(results_dir, results_dir / MANIFEST_DIR, False, Path(reference))


def reproduce(
    overrides: list[str] = (),
    *,
    force: bool = False,
    only: str | None = None,
    steps: tuple[Step, ...] = STEPS,
    notebooks_dir: Path = NOTEBOOKS_DIR,
    results_dir: Path | None = None,
    run: str | None = None,
    reference: Path | None = None,
    slots: int | None = None,
    log=print,
) -> list[StepOutcome]:
    """Run the pipeline (or ``only`` one step and what it needs) under ``overrides``,
    ``slots`` steps at once (default :func:`~.schedule.default_slots`), each as soon as the
    steps it needs are done.

    With no overrides (and no ``results_dir`` or ``run``) it is the canonical run and writes
    the committed ``results/``; otherwise it writes ``results_dir`` or ``runs/<run>/``
    (default name from the overrides), where a step whose inputs equal those of the same
    step in ``reference`` (default: the committed ``results/``; or an earlier run's folder)
    is copied from there instead of recomputed. A step reruns when its
    fingerprint differs from the one cached for that folder on this machine (never the
    committed manifests: a fresh clone recomputes every step).
    """
    overrides = list(overrides)
    cfg = compose_config(overrides)
    to_validated(cfg)  # a bad override fails here, before any notebook runs
    _check_kernel()
    plan = with_needs(only, steps) if only is not None else list(steps)
    target = Target.of(overrides, results_dir, run, reference)
    try:
        with exclusive(
            target.cache_dir / "run.lock",
            f"{target.results_dir}",
            "wait for it to finish, or write elsewhere with --run NAME",
        ):
            shared = _Run(overrides, cfg, target, force, Path(notebooks_dir), log)
            return _reproduce(plan, shared, slots or default_slots())
    except Busy as busy:
        raise PipelineError(str(busy)) from None


_CONFIGS = threading.Lock()
"""Held while a step's thread composes or hashes configs (steps run in threads, several at
once)."""


@dataclass(frozen=True)
class _Run:
    """What every step of one ``reproduce`` call shares."""

    overrides: list[str]
    cfg: object
    """The composed config of ``overrides``."""
    target: Target
    force: bool
    notebooks_dir: Path
    log: object


def _reproduce(plan: list[Step], run: _Run, slots: int) -> list[StepOutcome]:
    """:func:`reproduce`'s steps, run while it holds the target's lock, ``slots`` at once
    (:func:`~.schedule.run_by_needs`)."""
    results_dir = run.target.results_dir
    remove_stale_staging(results_dir)
    if not run.target.canonical:
        run.log(f"writing to {results_dir} (the committed results/ are not touched)")
    heads = {step.number: f"[{i}/{len(plan)}] {step.name}" for i, step in enumerate(plan, 1)}

    expected = {step.number: _last_wall_s(step, results_dir) for step in plan}

    def expected_s(step: Step) -> float:
        return expected[step.number]

    # the critical path first, where steps share the cores and there is a `nice` to run
    shared = slots > 1 and shutil.which("nice") is not None
    nice = niceness(plan, expected_s) if shared else dict.fromkeys(expected, 0)

    def run_one(step: Step) -> StepOutcome:
        return _step(step, heads[step.number], run, nice[step.number])

    outcomes = run_by_needs(plan, run_one, slots, expected_s, run.log, interrupt_kernels)
    write_results_page(results_dir, run.target.results_page)
    return outcomes


def _last_wall_s(step: Step, results_dir: Path) -> float:
    """The step's wall time in its last run here, else in the record's (0: never run)."""
    last = read_manifest(results_dir, step.number) or read_manifest(COMMITTED_RESULTS, step.number)
    return last.wall_s if last else 0.0


def _step(step: Step, head: str, run: _Run, niceness: int = 0) -> StepOutcome:
    """One step: skipped when unchanged here, copied from the reference when its inputs
    equal the reference's, else run (its processes at CPU ``niceness``); its manifest
    written."""
    overrides, cfg, target, log = run.overrides, run.cfg, run.target, run.log
    force, notebooks_dir = run.force, run.notebooks_dir
    results_dir = target.results_dir
    with _CONFIGS:  # Hydra composes through one global instance; the run's cfg is shared
        step_cfg = cfg
        if step.agent:
            step_cfg = compose_config(
                variant_overrides(overrides, {"agent": step.agent}, selected_agent=cfg.agent.name)
            )
        prints = fingerprint(step, step_cfg, notebooks_dir, results_dir)
        profile = OmegaConf.select(cfg, "profile.name")
    if not force and is_current(step, prints, target.cache_dir, results_dir):
        log(f"{head}: skipped (unchanged since its last run here)")
        return StepOutcome(step, "skipped", 0.0)
    reused = (
        None if (force or target.canonical) else reference_match(step, prints, target.reference)
    )
    previous = read_manifest(results_dir, step.number)
    start = time.perf_counter()
    if reused is not None:
        outputs = _copy_reference(reused, target.reference, results_dir)
        wall_s, status = reused.wall_s, "copied"
        log(f"{head}: same inputs as in {target.reference}, copied from there")
    else:
        priority = " (off the critical path: lower CPU priority)" if niceness else ""
        log(f"{head}: running{priority} ...")
        progress = target.cache_dir / "progress" / step.number
        with heartbeat(head, progress, log):
            outputs = _run_step(step, overrides, notebooks_dir, target, progress, niceness)
            status = "ran"
        wall_s = time.perf_counter() - start
    for relative in set(previous.outputs if previous else ()) - set(outputs):
        (results_dir / relative).unlink(missing_ok=True)  # no longer written by the step
    manifest = Manifest(
        step=step.number,
        notebook=step.notebook,
        fingerprint=prints,
        outputs=outputs,
        overrides=overrides,
        profile=profile,
        package_version=__version__,
        wall_s=round(wall_s, 2),
    )
    write_json_atomic(manifest.path(results_dir), manifest.to_json())
    write_json_atomic(target.cache_dir / f"{step.number}.json", manifest.to_json())
    if status == "ran":
        log(f"{head}: done in {wall_s:.1f} s, {len(outputs)} files")
    return StepOutcome(step, status, wall_s)


def _run_step(
    step: Step,
    overrides: list[str],
    notebooks_dir: Path,
    target: Target,
    progress: Path,
    niceness: int = 0,
):
    """Execute the step's notebook into staging (its kernel's progress bars write to
    ``progress``), then promote its outputs; staging is removed whatever happens (a
    failure, Ctrl-C)."""
    results_dir = target.results_dir
    staging = results_dir / STAGING_DIR / f"{step.number}-{os.getpid()}"
    shutil.rmtree(staging, ignore_errors=True)
    try:
        failed_dir = target.failed_dir
        _execute(
            step, overrides, notebooks_dir, staging, results_dir, failed_dir, progress, niceness
        )
        return _promote(staging, results_dir)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
