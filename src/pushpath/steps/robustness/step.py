"""Notebook 07's compute-and-write: :func:`run` measures every variant in named parallel jobs
and writes every table."""

from __future__ import annotations

import os
import shutil
import time
from collections.abc import Hashable, Mapping

from joblib import Parallel, delayed
from tqdm.auto import tqdm

from ...config import ConfigFamily
from ...config.variants import variant_overrides
from ...results import Results
from ...robustness.jobs import (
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


def n_jobs(setting: int) -> int:
    """Worker processes: the setting, or every core when it is 0."""
    return setting or os.cpu_count() or 1


def parallel(calls: Mapping[Hashable, object], workers: int, desc: str, progress: bool) -> dict:
    """Run named ``delayed`` calls in worker processes: job name -> its result."""
    generator = Parallel(n_jobs=workers, return_as="generator")(calls.values())
    results = tqdm(generator, total=len(calls), desc=desc, disable=not progress)
    return dict(zip(calls, results, strict=True))


def run(family: ConfigFamily, out: Results, progress: bool = True) -> RobustnessResult:
    """Measure every variant and write every table of notebook 07."""
    start = time.perf_counter()
    cfg, rb = family.cfg, family.cfg.robustness
    desired = list(cfg.reward.desired_rotation)
    workers = n_jobs(rb.n_workers)
    listed = checked_variants(family)  # every variant's config valid before any work
    canonical = next(v for v in listed if v.canonical)
    fine = next(v for v in listed if v.grid_step_deg is not None)
    canonical_inputs = (out.input("data"), out.input("surrogate"))
    cache = run_cache(family.overrides)
    kinds = [k for k in rb.surrogates if k != cfg.surrogate.kind]
    scene = canonical.overrides(family)
    # longest first (the other simulators train slower than the RBFN, then the readings),
    # so that the workers finish together
    calls = {
        ("simulator", k): delayed(measure_simulator)(
            cache, k, variant_overrides(scene, {"surrogate": k}), canonical_inputs[0], canonical
        )
        for k in kinds
    }
    order = sorted(listed, key=lambda v: (not v.reading, v.grid_step_deg is None))
    for v in order:
        calls["variant", v.name] = delayed(measure_variant)(
            cache, v, v.overrides(family), canonical_inputs
        )
    pushes = offgrid_pushes(cfg.grid, rb.offgrid_pushes, rb.offgrid_seed)
    calls["offgrid_pushes"] = delayed(push_rows)(cache, scene, pushes)
    done = parallel(calls, workers, "variants (grid, simulator, reading)", progress)
    other_kinds = {k: done["simulator", k] for k in kinds}
    results = {v.name: done["variant", v.name] for v in listed}
    offgrid = done["offgrid_pushes"]

    scene_k = float(cfg.scene.physics.pusher_stiffness_n_per_m)
    objects = {
        v.object: results[v.name]
        for v in listed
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
        **other_kinds,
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
        {o: done["paths_on", o] for o in objects},
        {o: done["best_on", o] for o in objects},
        objects,
        desired,
    )
    out.data(transfer.executed, "robustness_transfer_paths")
    out.table(transfer.matrix, "robustness_transfer_matrix")
    out.table(transfer.valid, "robustness_transfer_valid")
    out.table(transfer.fraction, "robustness_transfer_fraction")
    out.data(offgrid, "robustness_offgrid_pushes")
    offgrid_rmse = offgrid_scores(offgrid, {n: r.simulator for n, r in simulators.items()})
    sims = simulator_table(
        offgrid_rmse, simulators, done["paths_on_scene"], peaks, done["peak_pushes"], desired
    )
    out.table(sims, "robustness_simulators")
    seconds = time.perf_counter() - start
    metrics = robustness_metrics(compliance, hybrid, transfer, sims, seconds)
    metrics["outcome_horizon"] = cfg.metrics.outcome_horizon
    metrics["seconds_per_job"] = {
        **{name: round(r.seconds, 1) for name, r in results.items()},
        **{f"simulator_{k}": round(r.seconds, 1) for k, r in other_kinds.items()},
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
        sims,
        metrics,
    )
