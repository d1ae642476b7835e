"""Notebook 07's compute-and-write: :func:`run` measures every variant in named parallel jobs
and writes every table."""

from __future__ import annotations

import shutil
import time
from collections.abc import Hashable, Mapping
from dataclasses import dataclass
from pathlib import Path

from joblib import delayed

from ...config import ConfigFamily
from ...config.variants import variant_overrides
from ...jobs import run_jobs
from ...locks import exclusive
from ...progress import track
from ...results import Results
from ...robustness.jobs import (
    VariantResult,
    best_physics_straight_push,
    execute_paths,
    measure_simulator,
    measure_variant,
    offgrid_pushes,
    push_rows,
    run_cache,
)
from ...robustness.variants import Variant, checked_variants
from .tables import (
    RobustnessResult,
    compliance_table,
    hybrid_table,
    learned_table,
    learning_summary,
    offgrid_scores,
    robustness_metrics,
    simulator_table,
    straight_peak,
    transfer_frames,
    travel_data,
    variant_table,
    verdicts_table,
)


def parallel(calls: Mapping[Hashable, object], workers: int, desc: str, progress: bool) -> dict:
    """Run named ``delayed`` calls in worker processes (:func:`~pushpath.jobs.run_jobs`):
    job name -> its result."""
    results = track(run_jobs(list(calls.values()), workers), len(calls), desc, "jobs", progress)
    return dict(zip(calls, results, strict=True))


@dataclass(frozen=True)
class Measured:
    """The first round of jobs: every variant, the other simulators and the off-grid pushes."""

    variants: list[Variant]
    """Every variant, in :func:`~pushpath.robustness.variants.checked_variants` order."""
    results: dict[str, VariantResult]
    """Variant name -> what its job measured."""
    other_simulators: dict[str, VariantResult]
    """Simulator kind (``robustness.surrogates`` but the config's) -> its job's result."""
    offgrid: object
    """The fresh off-grid physics pushes (one row each)."""

    @property
    def canonical(self) -> Variant:
        return next(v for v in self.variants if v.canonical)

    @property
    def fine(self) -> Variant:
        return next(v for v in self.variants if v.grid_step_deg is not None)


@dataclass(frozen=True)
class Executed:
    """The second round of jobs: learned paths and straight pushes in physics."""

    objects: dict[str, VariantResult]
    """Object -> its reading's variant (the object support, the scene's stiffness)."""
    simulators: dict[str, VariantResult]
    """Simulator name -> the variant that fitted it."""
    peaks: dict[str, dict]
    """Simulator name -> its straight-push peak (:func:`~.tables.straight_peak`)."""
    paths_on: dict[str, object]
    """Target object -> every object's learned paths executed on it."""
    best_on: dict[str, dict]
    """Target object -> its best straight push in physics."""
    paths_on_scene: object
    """Every simulator's learned paths executed in the user's scene."""
    peak_pushes: object
    """Each simulator's peak push executed in the user's scene."""


def measure_all(
    family: ConfigFamily, inputs: tuple[Path, Path], cache: Path, workers: int, progress: bool
) -> Measured:
    """Every variant's job (grid, simulator, reading), the other simulators' and the off-grid
    pushes', longest first (the other simulators train slower than the RBFN, then the
    readings), so that the workers finish together."""
    cfg, rb = family.cfg, family.cfg.robustness
    listed = checked_variants(family)  # every variant's config valid before any work
    canonical = next(v for v in listed if v.canonical)
    kinds = [k for k in rb.surrogates if k != cfg.surrogate.kind]
    scene = canonical.overrides(family)
    calls = {
        ("simulator", k): delayed(measure_simulator)(
            cache, k, variant_overrides(scene, {"surrogate": k}), inputs[0], canonical
        )
        for k in kinds
    }
    order = sorted(listed, key=lambda v: (not v.reading, v.grid_step_deg is None))
    for v in order:
        calls["variant", v.name] = delayed(measure_variant)(cache, v, v.overrides(family), inputs)
    pushes = offgrid_pushes(cfg.grid, rb.offgrid_pushes, rb.offgrid_seed)
    calls["offgrid_pushes"] = delayed(push_rows)(cache, scene, pushes)
    done = parallel(calls, workers, "variants (grid, simulator, reading)", progress)
    return Measured(
        variants=listed,
        results={v.name: done["variant", v.name] for v in listed},
        other_simulators={k: done["simulator", k] for k in kinds},
        offgrid=done["offgrid_pushes"],
    )


def execute_all(
    family: ConfigFamily, measured: Measured, cache: Path, workers: int, progress: bool
) -> Executed:
    """Each object's learned paths on every object, each object's best straight push, and
    every simulator's learned paths and straight-push peak in the user's scene."""
    cfg, rb = family.cfg, family.cfg.robustness
    desired = list(cfg.reward.desired_rotation)
    results, canonical, fine = measured.results, measured.canonical, measured.fine
    scene = canonical.overrides(family)
    scene_k = float(cfg.scene.physics.pusher_stiffness_n_per_m)
    objects = {
        v.object: results[v.name]
        for v in measured.variants
        if v.reading
        and v.support == rb.object_support
        and v.grid_step_deg is None
        and v.stiffness_n_per_m == scene_k
    }
    objects = {o: objects[o] for o in rb.objects}
    sources = {o: r.paths for o, r in objects.items() if r.paths is not None}
    kind = cfg.surrogate.kind
    simulators = {
        kind: results[canonical.name],
        **measured.other_simulators,
        f"{kind}_step{fine.grid_step_deg:g}": results[fine.name],
    }
    bounds = (
        cfg.grid.theta_min_deg,
        cfg.grid.theta_max_deg,
        cfg.grid.alpha_min_deg,
        cfg.grid.alpha_max_deg,
    )
    p_max = float(max(cfg.grid.lengths_mm))
    peaks = {n: straight_peak(r.simulator, desired, bounds, p_max) for n, r in simulators.items()}
    peak_pushes = [(p["peak_theta_deg"], p["peak_alpha_deg"], p_max) for p in peaks.values()]
    targets = {o: Variant(rb.object_support, o, scene_k).overrides(family) for o in objects}
    calls = {
        ("paths_on", o): delayed(execute_paths)(cache, t, sources, desired)
        for o, t in targets.items()
    }
    for o, t in targets.items():
        calls["best_on", o] = delayed(best_physics_straight_push)(
            cache, t, objects[o].frame, desired
        )
    calls["paths_on_scene"] = delayed(execute_paths)(
        cache, scene, {n: r.paths for n, r in simulators.items()}, desired
    )
    calls["peak_pushes"] = delayed(push_rows)(cache, scene, peak_pushes)
    done = parallel(calls, workers, "learned paths and straight pushes in physics", progress)
    return Executed(
        objects=objects,
        simulators=simulators,
        peaks=peaks,
        paths_on={o: done["paths_on", o] for o in objects},
        best_on={o: done["best_on", o] for o in objects},
        paths_on_scene=done["paths_on_scene"],
        peak_pushes=done["peak_pushes"],
    )


def run(family: ConfigFamily, out: Results, progress: bool = True) -> RobustnessResult:
    """Measure every variant and write every table of notebook 07, holding the lock on its
    job cache (shared by every run of the same overrides and code) until it is removed."""
    cache = run_cache(family.overrides)
    with exclusive(
        cache.with_name(f"{cache.name}.lock"),
        f"step 07's job cache {cache}",
        "wait for it to finish (its finished jobs are then gone: this run recomputes them)",
    ):
        return _run(family, out, progress, cache)


def _run(family: ConfigFamily, out: Results, progress: bool, cache: Path) -> RobustnessResult:
    start = time.perf_counter()
    cfg, rb = family.cfg, family.cfg.robustness
    desired = list(cfg.reward.desired_rotation)
    workers = rb.n_workers  # 0: one per core (run_jobs)
    inputs = (out.input("data"), out.input("surrogate"))
    measured = measure_all(family, inputs, cache, workers, progress)
    executed = execute_all(family, measured, cache, workers, progress)
    results, simulators = measured.results, executed.simulators

    table = variant_table(results.values(), desired)
    out.table(table, "robustness_variants")
    learned = learned_table(results.values())
    out.data(learned, "robustness_learned", compress=True)
    learning = learning_summary(learned, cfg.metrics.outcome_horizon)
    out.table(learning, "robustness_learning")
    verdicts = verdicts_table(learned, cfg)
    out.table(verdicts, "robustness_verdicts")
    compliance = compliance_table(table, verdicts, cfg.scene.support.name, cfg.scene.object.name)
    out.table(compliance, "robustness_compliance")
    hybrid = hybrid_table(table, rb.support_models, cfg.scene.object.name)
    out.table(hybrid, "robustness_hybrid")
    out.data(travel_data(results.values(), cfg.scene.object.name), "robustness_travel")
    transfer = transfer_frames(
        executed.paths_on, executed.best_on, executed.objects, desired, rb.transfer_min_valid_share
    )
    out.data(transfer.executed, "robustness_transfer_paths")
    out.table(transfer.matrix, "robustness_transfer_matrix")
    out.table(transfer.valid, "robustness_transfer_valid")
    out.table(transfer.fraction, "robustness_transfer_fraction")
    out.table(transfer.averaged, "robustness_transfer_averaged")
    out.data(measured.offgrid, "robustness_offgrid_pushes")
    offgrid_rmse = offgrid_scores(measured.offgrid, {n: r.simulator for n, r in simulators.items()})
    sims = simulator_table(
        offgrid_rmse,
        simulators,
        executed.paths_on_scene,
        executed.peaks,
        executed.peak_pushes,
        desired,
    )
    out.table(sims, "robustness_simulators")
    seconds = time.perf_counter() - start
    metrics = robustness_metrics(compliance, hybrid, transfer, sims, seconds)
    metrics["outcome_horizon"] = cfg.metrics.outcome_horizon
    metrics["transfer_min_valid_share"] = rb.transfer_min_valid_share
    metrics["seconds_per_job"] = {
        **{name: round(r.seconds, 1) for name, r in results.items()},
        **{f"simulator_{k}": round(r.seconds, 1) for k, r in measured.other_simulators.items()},
    }
    out.metrics(metrics, "robustness")
    shutil.rmtree(cache, ignore_errors=True)  # written: nothing left to resume
    return RobustnessResult(
        table,
        compliance,
        hybrid,
        learning,
        verdicts,
        transfer.matrix,
        transfer.valid,
        transfer.fraction,
        transfer.averaged,
        sims,
        metrics,
    )
