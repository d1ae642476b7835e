"""Notebook 07: how far the conclusions carry — pusher compliance, the hybrid model, the five
objects, the simulator's fit (issue 12).

:func:`run` measures every scene variant of ``robustness`` (:mod:`pushpath.robustness`) in
worker processes: its density grid, and where asked its RBFN simulator and the primary
comparison reading (``robustness.reading_arms``, ``robustness.n_seeds`` learners per arm
and condition, the task-outcome criterion). Then it executes each object's learned paths
on every object (the transfer matrix) and scores the simulators on fresh off-grid physics
pushes. :func:`figures` draws every figure from the files ``run`` wrote.
"""

from __future__ import annotations

import os
import shutil
import time
from collections.abc import Sequence
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns
import torch
from joblib import Parallel, delayed
from tqdm.auto import tqdm

from ..config import ConfigFamily
from ..config.variants import variant_overrides
from ..metrics.stats import CLAIMS, claim_family
from ..metrics.survival import censor_at
from ..metrics.transfer import best_straight_push
from ..plotting import THEME
from ..readings.report import plot_verdicts
from ..results import Results
from ..robustness.jobs import (
    VariantResult,
    best_physics_straight_push,
    execute_paths,
    measure_simulator,
    measure_variant,
    offgrid_pushes,
    push_rows,
    run_cache,
)
from ..robustness.summaries import grid_row
from ..robustness.variants import Variant, checked_variants
from ..scene.travel import push_travel
from ..surrogate import APPROXIMATORS
from ..surrogate.crossval import scores

OUTPUTS = tuple(c for columns in APPROXIMATORS.values() for c in columns)
"""The simulator's outputs scored off the grid: roll, pitch, yaw (deg), pk1, pk2, pk4 (PDC)."""
PRIMARY_CRITERION = "task_outcome"


@dataclass(frozen=True)
class RobustnessResult:
    """What notebook 07 shows (each a table ``run`` wrote)."""

    variants: pd.DataFrame
    compliance: pd.DataFrame
    hybrid: pd.DataFrame
    learning: pd.DataFrame
    verdicts: pd.DataFrame
    transfer_matrix: pd.DataFrame
    transfer_valid: pd.DataFrame
    transfer_fraction: pd.DataFrame
    simulators: pd.DataFrame
    metrics: dict


def n_jobs(setting: int) -> int:
    return setting or os.cpu_count() or 1


def parallel(calls: Sequence, workers: int, desc: str, progress: bool) -> list:
    """Run ``delayed`` calls in worker processes (in order of the returned list)."""
    generator = Parallel(n_jobs=workers, return_as="generator")(calls)
    return list(tqdm(generator, total=len(calls), desc=desc, disable=not progress))


def variant_table(results: Sequence[VariantResult], desired) -> pd.DataFrame:
    """One row per variant: its name, scene, grid summary and CEM optimum (wall times are in
    ``metrics/robustness.json``: not results)."""
    rows = []
    for r in results:
        v = r.variant
        rows.append(
            {
                "variant": v.name,
                "support": v.support,
                "object": v.object,
                "pusher_stiffness_n_per_m": v.stiffness_n_per_m,
                "grid_step_deg": v.grid_step_deg,
                "reading": v.reading,
                "canonical": v.canonical,
                **grid_row(r.frame, desired),
                "optimum_r_stepV_deg": r.optimum_deg,
            }
        )
    table = pd.DataFrame(rows)
    invalid = [c for c in table.columns if c.startswith("invalid_")]
    table[invalid] = table[invalid].fillna(0).astype(int)
    return table


def learned_table(results: Sequence[VariantResult]) -> pd.DataFrame:
    """Every learner of every reading, with its variant's columns."""
    frames = [
        r.learned.assign(
            variant=r.variant.name,
            support=r.variant.support,
            object=r.variant.object,
            pusher_stiffness_n_per_m=r.variant.stiffness_n_per_m,
        )
        for r in results
        if r.learned is not None and r.variant.reading
    ]
    return pd.concat(frames, ignore_index=True)


def learning_summary(learned: pd.DataFrame, horizon: int) -> pd.DataFrame:
    """Per variant, agent and condition under the primary criterion: learners, budget, share
    learned and median episodes before learned (censored at the budget, as notebook 06's
    summary), the same at the common ``horizon`` the claims compare at
    (:func:`~pushpath.metrics.survival.censor_at`), and the median final task outcome."""
    primary = learned[learned.criterion == PRIMARY_CRITERION]
    at_horizon = censor_at(primary, horizon)
    return (
        primary.assign(
            learned_by_horizon=at_horizon.learned.to_numpy(),
            episodes_at_horizon=at_horizon.episodes_before_learned.to_numpy(),
        )
        .groupby(["variant", "agent", "condition"], sort=False)
        .agg(
            learners=("seed", "size"),
            budget=("budget", "first"),
            share_learned=("learned", "mean"),
            median_episodes=("episodes_before_learned", "median"),
            share_learned_by_horizon=("learned_by_horizon", "mean"),
            median_episodes_at_horizon=("episodes_at_horizon", "median"),
            median_final_outcome=("final_outcome", "median"),
        )
        .reset_index()
    )


def verdicts_table(learned: pd.DataFrame, cfg) -> pd.DataFrame:
    """The study's two claims per variant under the primary criterion
    (:func:`~pushpath.metrics.stats.claim_family`: Holm within each variant)."""
    metrics = cfg.metrics
    frames = []
    for name, rows in learned[learned.criterion == PRIMARY_CRITERION].groupby(
        "variant", sort=False
    ):
        table = claim_family(
            rows.drop(columns=["criterion"]),
            CLAIMS,
            seed=cfg.seed,
            n_resamples=metrics.bootstrap_resamples,
            alpha=metrics.test_alpha,
            confidence=metrics.confidence,
        )
        frames.append(table.assign(variant=name))
    table = pd.concat(frames, ignore_index=True)
    return table[["variant", *(c for c in table.columns if c != "variant")]]


IMBALANCE_TOLERANCE_N = 0.05
"""Tangential imbalances smaller than this (N) are not read as having a sign."""
PHYSICS_BEST = "best straight push (physics search)"
GRID_BEST = "best straight push (grid node)"
SIMULATOR_BEST = "simulator optimum (CEM)"
REFERENCES = (PHYSICS_BEST, GRID_BEST, SIMULATOR_BEST)
"""The transfer matrix's reference rows, per target object (deg)."""


@dataclass(frozen=True)
class Transfer:
    """The transfer matrix and what it is made of."""

    executed: pd.DataFrame
    """One row per source object, target object and learner (valid or not)."""
    matrix: pd.DataFrame
    """Mean r_stepV (deg) of the *valid* executions per source (rows) and target (columns),
    then the targets' :data:`REFERENCES`."""
    valid: pd.DataFrame
    """Valid executions per source and target (of ``learners``)."""
    fraction: pd.DataFrame
    """``matrix``'s sources as a fraction of each target's physics best straight push."""


def transfer_frames(
    paths_on: dict[str, pd.DataFrame],
    best_on: dict[str, dict],
    objects: dict[str, VariantResult],
    desired,
) -> Transfer:
    """The transfer matrix of the executed paths (``paths_on``: target -> its executions),
    each target's best straight push in physics (``best_on``), its grid's best node and its
    simulator's CEM optimum. An execution that lost the grasp (invalid) is counted, not
    averaged."""
    executed = pd.concat(
        [frame.assign(target=target) for target, frame in paths_on.items()], ignore_index=True
    )
    names = list(objects)
    ok = executed[executed.valid.astype(bool)]
    matrix = ok.groupby(["source", "target"]).r_stepV.mean().unstack("target")
    matrix = matrix.reindex(index=names, columns=names)
    valid = (executed.groupby(["source", "target"]).valid.sum().unstack("target").reindex(names))[
        names
    ]
    physics = pd.Series({t: best_on[t]["r_stepV"] for t in names})
    fraction = matrix / physics
    matrix.loc[PHYSICS_BEST] = physics
    matrix.loc[GRID_BEST] = [
        best_straight_push(objects[t].frame, desired)["r_stepV"] for t in names
    ]
    matrix.loc[SIMULATOR_BEST] = [objects[t].optimum_deg for t in names]

    def tidy(frame: pd.DataFrame) -> pd.DataFrame:
        return frame.rename_axis(index="learned on", columns="executed on").reset_index()

    return Transfer(executed, tidy(matrix), tidy(valid), tidy(fraction))


def offgrid_scores(pushes: pd.DataFrame, simulators: dict[str, object]) -> pd.DataFrame:
    """RMSE per simulator and output on the valid off-grid pushes (deg, PDC), by
    :func:`~pushpath.surrogate.crossval.scores` (as the simulator's cross-validation)."""
    valid = pushes[pushes.valid.astype(bool)]
    x = torch.tensor(valid[["theta_deg", "alpha_deg", "length_mm"]].to_numpy(float))
    measured = valid[list(OUTPUTS)].to_numpy(float)
    frames = []
    for name, simulator in simulators.items():
        with torch.no_grad():
            predicted = torch.cat([simulator.visual(x), simulator.haptic(x)], dim=1).numpy()
        table = scores(measured, predicted, list(OUTPUTS))
        frames.append(table.assign(simulator=name, pushes=len(valid)))
    return pd.concat(frames, ignore_index=True)[["simulator", "output", "pushes", "rmse"]]


def straight_peak(simulator, desired, bounds, length_mm: float, step_deg: float = 1.0) -> dict:
    """The simulator's best straight push at ``length_mm`` over a ``step_deg`` sweep of
    (theta, alpha) within ``bounds`` (deg): where it puts the peak, and its predicted r_stepV."""
    thetas = np.arange(bounds[0], bounds[1] + 1e-9, step_deg)
    alphas = np.arange(bounds[2], bounds[3] + 1e-9, step_deg)
    t, a = np.meshgrid(thetas, alphas, indexing="ij")
    x = np.stack([t.ravel(), a.ravel(), np.full(t.size, length_mm)], axis=1)
    with torch.no_grad():
        visual = simulator.visual(torch.as_tensor(x)).numpy()
    r_step = visual @ (np.asarray(desired, float) / np.linalg.norm(desired))
    best = int(np.argmax(r_step))
    return {
        "peak_theta_deg": float(x[best, 0]),
        "peak_alpha_deg": float(x[best, 1]),
        "peak_predicted_r_stepV_deg": float(r_step[best]),
    }


def simulator_table(
    scores: pd.DataFrame,
    simulators: dict[str, VariantResult],
    executed: pd.DataFrame,
    peaks: dict[str, dict],
    peak_pushes: pd.DataFrame,
    desired,
) -> pd.DataFrame:
    """One row per simulator: off-grid RMSE per output, its CEM optimum, its learned paths'
    r_stepV on itself and in physics (median over learners; in physics over the valid
    executions, counted), and its straight-push peak predicted and in physics (deg)."""
    rmse = scores.pivot(index="simulator", columns="output", values="rmse")
    rmse = rmse[list(OUTPUTS)].add_prefix("offgrid_rmse_")
    unit = np.asarray(desired, float) / np.linalg.norm(desired)
    rows = []
    for (name, result), push in zip(simulators.items(), peak_pushes.itertuples(), strict=True):
        executions = executed[executed.source == name]
        achieved = executions[executions.valid.astype(bool)]
        rotation = np.array([push.roll_deg, push.pitch_deg, push.yaw_deg])
        rows.append(
            {
                "simulator": name,
                "optimum_r_stepV_deg": result.optimum_deg,
                "path_predicted_r_stepV_deg": float(np.median(result.paths.predicted_r_stepV_deg)),
                "path_physics_r_stepV_deg": float(achieved.r_stepV.median()),
                "path_physics_valid": len(achieved),
                "paths": len(executions),
                **peaks[name],
                "peak_physics_r_stepV_deg": float(rotation @ unit),
            }
        )
    return pd.DataFrame(rows).set_index("simulator").join(rmse).reset_index()


def compliance_table(table: pd.DataFrame, verdicts: pd.DataFrame, support: str, obj: str):
    """The stiffness series of the user's support model and object: travel, validity,
    rotation range and each claim's verdict (columns ``<claim> [<stratum>]``)."""
    rows = table[(table.support == support) & (table.object == obj) & table.grid_step_deg.isna()]
    wide = verdicts.assign(column=verdicts.claim + " [" + verdicts.stratum + "]").pivot(
        index="variant", columns="column", values="verdict"
    )
    return (
        rows.set_index("variant").join(wide).reset_index().sort_values("pusher_stiffness_n_per_m")
    )


def hybrid_table(table: pd.DataFrame, supports: Sequence[str], obj: str) -> pd.DataFrame:
    """Each support model at each stiffness (the user's object, study grid): the straight-ahead
    push's yaw and forces, yaw's range and the best straight push's r_stepV."""
    rows = table[table.support.isin(supports) & (table.object == obj) & table.grid_step_deg.isna()]
    columns = [
        "pusher_stiffness_n_per_m",
        "support",
        "valid",
        *(c for c in rows.columns if c.startswith("straight_")),
        "yaw_min_deg",
        "yaw_max_deg",
        "best_straight_r_stepV_deg",
        "best_straight_theta_deg",
        "best_straight_alpha_deg",
    ]
    return rows[columns].sort_values(["pusher_stiffness_n_per_m", "support"])


def travel_data(results: Sequence[VariantResult], obj: str) -> pd.DataFrame:
    """Per valid push of every study-grid variant of object ``obj``: commanded and actual
    travel (as :func:`~pushpath.scene.travel.travel_summary` counts them)."""
    frames = []
    for r in results:
        v = r.variant
        if v.grid_step_deg is None and v.object == obj:
            travel = push_travel(r.frame[r.frame.valid.astype(bool)])
            frames.append(
                travel[["theta_deg", "alpha_deg", "length_mm", "tip_travel_mm", "valid"]].assign(
                    support=v.support, object=v.object, pusher_stiffness_n_per_m=v.stiffness_n_per_m
                )
            )
    return pd.concat(frames, ignore_index=True)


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
    calls = [
        delayed(measure_simulator)(
            cache, k, variant_overrides(scene, {"surrogate": k}), canonical_inputs[0], canonical
        )
        for k in kinds
    ]
    order = sorted(listed, key=lambda v: (not v.reading, v.grid_step_deg is None))
    calls += [
        delayed(measure_variant)(cache, v, v.overrides(family), canonical_inputs) for v in order
    ]
    pushes = offgrid_pushes(cfg.grid, rb.offgrid_pushes, rb.offgrid_seed)
    calls.append(delayed(push_rows)(cache, scene, pushes))
    *measured, offgrid = parallel(calls, workers, "variants (grid, simulator, reading)", progress)
    other_kinds, measured = measured[: len(kinds)], measured[len(kinds) :]
    by_name = {r.variant.name: r for r in measured}
    results = {v.name: by_name[v.name] for v in listed}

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
        **dict(zip(kinds, other_kinds, strict=True)),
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
    calls = [delayed(execute_paths)(cache, t, sources, desired) for t in targets.values()]
    calls += [
        delayed(best_physics_straight_push)(cache, t, objects[o].frame, desired)
        for o, t in targets.items()
    ]
    calls.append(
        delayed(execute_paths)(cache, scene, {n: r.paths for n, r in simulators.items()}, desired)
    )
    calls.append(delayed(push_rows)(cache, scene, peak_pushes))
    done = parallel(calls, workers, "learned paths and straight pushes in physics", progress)
    on_objects, best_on = done[: len(targets)], done[len(targets) : 2 * len(targets)]
    on_scene, peak_rows = done[-2:]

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
        dict(zip(objects, on_objects, strict=True)),
        dict(zip(objects, best_on, strict=True)),
        objects,
        desired,
    )
    out.data(transfer.executed, "robustness_transfer_paths")
    out.table(transfer.matrix, "robustness_transfer_matrix")
    out.table(transfer.valid, "robustness_transfer_valid")
    out.table(transfer.fraction, "robustness_transfer_fraction")
    out.data(offgrid, "robustness_offgrid_pushes")
    offgrid_rmse = offgrid_scores(offgrid, {n: r.simulator for n, r in simulators.items()})
    sims = simulator_table(offgrid_rmse, simulators, on_scene, peaks, peak_rows, desired)
    out.table(sims, "robustness_simulators")
    seconds = time.perf_counter() - start
    metrics = robustness_metrics(compliance, hybrid, transfer, sims, seconds)
    metrics["outcome_horizon"] = cfg.metrics.outcome_horizon
    metrics["seconds_per_job"] = {
        **{name: round(r.seconds, 1) for name, r in results.items()},
        **{f"simulator_{k}": round(r.seconds, 1) for k, r in zip(kinds, other_kinds, strict=True)},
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


def own_and_other(square: pd.DataFrame) -> tuple[float, float]:
    """Mean of the diagonal (own object) and of the rest (another object), NaN cells left out."""
    values = square.to_numpy(float)
    own = np.eye(len(values), dtype=bool)
    return float(np.nanmean(values[own])), float(np.nanmean(values[~own]))


def robustness_metrics(compliance, hybrid, transfer: Transfer, sims, seconds: float) -> dict:
    """The headline numbers: per stiffness the tip's mean fraction and valid pushes; per
    stiffness each support model's straight-ahead yaw; the transfer matrix's own-object and
    other-object means as a fraction of each target's physics best; each simulator's
    off-grid yaw RMSE; this run's wall seconds (a resumed run counts only its own part)."""
    metrics = {"seconds": round(seconds, 1)}
    for row in compliance.itertuples():
        k = f"k{row.pusher_stiffness_n_per_m:g}"
        metrics[f"tip_fraction_mean_{k}"] = float(row.travel_mean_fraction)
        metrics[f"valid_{k}"] = int(row.valid)
    yaw = hybrid.pivot(
        index="pusher_stiffness_n_per_m", columns="support", values="straight_yaw_deg"
    )
    for k, row in yaw.iterrows():
        metrics[f"straight_yaw_deg_k{k:g}"] = {s: float(v) for s, v in row.items()}
    own, other = own_and_other(transfer.fraction.set_index("learned on"))
    metrics["transfer_own_object_fraction"] = own
    metrics["transfer_other_object_fraction"] = other
    for row in sims.itertuples():
        metrics[f"offgrid_rmse_yaw_deg_{row.simulator}"] = float(row.offgrid_rmse_yaw_deg)
    return metrics


def travel_figure(travel: pd.DataFrame) -> plt.Figure:
    """The tip's travel against the commanded P_l (mean and sd over directions), one line per
    stiffness, one panel per support model; the dashed line is a tip that follows exactly."""
    grid = sns.relplot(
        data=travel,
        x="length_mm",
        y="tip_travel_mm",
        hue="pusher_stiffness_n_per_m",
        col="support",
        kind="line",
        marker="o",
        errorbar="sd",
        palette="viridis",
        height=3.0,
    )
    for ax in grid.axes.flat:
        top = travel.length_mm.max()
        ax.plot([0, top], [0, top], "k--", lw=0.8)
    grid.set_axis_labels("commanded P_l (mm)", "tip travel along d (mm)")
    return grid.figure


def hybrid_figure(hybrid: pd.DataFrame) -> plt.Figure:
    """Straight-ahead yaw and the best straight push's r_stepV per support model and stiffness."""
    fig, axes = plt.subplots(1, 2, figsize=(8, 3), layout="constrained")
    for ax, (column, label) in zip(
        axes,
        (
            ("straight_yaw_deg", "yaw, straight ahead at P_max (deg)"),
            ("best_straight_r_stepV_deg", "best straight push r_stepV (deg)"),
        ),
        strict=True,
    ):
        sns.barplot(data=hybrid, x="pusher_stiffness_n_per_m", y=column, hue="support", ax=ax)
        ax.set_xlabel("pusher stiffness (N/m)")
        ax.set_ylabel(label)
    return fig


def transfer_figure(matrix: pd.DataFrame, valid: pd.DataFrame) -> plt.Figure:
    """Left: the mean r_stepV (deg) in physics of each source's valid learned paths on each
    target, annotated with the valid executions; right: each target's references."""
    square, counts = matrix.set_index("learned on"), valid.set_index("learned on")
    names = list(counts.index)
    paths, references = square.loc[names].astype(float), square.drop(index=names).astype(float)
    learners = int(counts.to_numpy().max())
    text = (
        paths.map(lambda v: "" if np.isnan(v) else f"{v:.2f}")
        + "\n"
        + counts.map(lambda n: f"{int(n)}/{learners} valid")
    )
    fig, axes = plt.subplots(
        1, 2, figsize=(2.6 * len(names) + 2.0, 0.7 * len(names) + 2.0), layout="constrained"
    )
    low, high = np.nanmin(square.to_numpy(float)), np.nanmax(square.to_numpy(float))
    for ax, data, annot in ((axes[0], paths, text), (axes[1], references.T, True)):
        sns.heatmap(
            data,
            annot=annot,
            fmt="" if annot is not True else ".2f",
            cmap="viridis",
            vmin=low,
            vmax=high,
            cbar=ax is axes[1],
            annot_kws={"fontsize": 7},
            ax=ax,
        )
    for i, j in zip(*np.nonzero(np.isnan(paths.to_numpy())), strict=True):  # seaborn skips NaN
        axes[0].text(
            j + 0.5, i + 0.5, text.iloc[i, j].strip(), ha="center", va="center", fontsize=7
        )
    axes[0].set(xlabel="executed on", ylabel="learned on")
    axes[0].set_title("learned paths in physics: mean r_stepV of the valid ones (deg)", fontsize=8)
    axes[1].set(xlabel="", ylabel="target object")
    axes[1].set_title("each target's references (deg)", fontsize=8)
    axes[1].tick_params(axis="x", labelrotation=20, labelsize=7)
    return fig


def simulators_figure(simulators: pd.DataFrame) -> plt.Figure:
    """Off-grid physics RMSE of each simulator, one panel per output."""
    long = simulators.melt(
        id_vars="simulator",
        value_vars=[f"offgrid_rmse_{o}" for o in OUTPUTS],
        var_name="output",
        value_name="rmse",
    ).assign(output=lambda f: f.output.str.removeprefix("offgrid_rmse_"))
    grid = sns.catplot(
        data=long,
        x="simulator",
        y="rmse",
        col="output",
        kind="bar",
        sharey=False,
        height=2.6,
        col_wrap=3,
    )
    grid.set_axis_labels("", "off-grid RMSE (deg | PDC)")
    for ax in grid.axes.flat:
        ax.tick_params(axis="x", labelrotation=30, labelsize=7)
    return grid.figure


def figures(out: Results) -> dict[str, plt.Figure]:
    """Travel, hybrid vs fixed+spring, the transfer matrix, the simulators' off-grid error and
    the verdicts per variant."""
    tables, data = out.root / "tables", out.root / "data"
    sns.set_theme(**THEME)  # as notebook 01: figure layouts do not depend on what ran before
    variants_ = pd.read_csv(tables / "robustness_variants.csv")
    verdicts = pd.read_csv(tables / "robustness_verdicts.csv")
    primary = variants_.loc[variants_.canonical, "variant"].iloc[0]
    return {
        "robustness_travel": travel_figure(pd.read_csv(data / "robustness_travel.csv")),
        "robustness_hybrid": hybrid_figure(pd.read_csv(tables / "robustness_hybrid.csv")),
        "robustness_transfer_matrix": transfer_figure(
            pd.read_csv(tables / "robustness_transfer_matrix.csv"),
            pd.read_csv(tables / "robustness_transfer_valid.csv"),
        ),
        "robustness_simulators": simulators_figure(
            pd.read_csv(tables / "robustness_simulators.csv")
        ),
        "robustness_verdicts": plot_verdicts(verdicts, list(verdicts.variant), primary),
    }


def _verdict_text(compliance: pd.DataFrame) -> list[str]:
    claims = [c for c in compliance.columns if " [" in c]
    lines = []
    for claim in claims:
        per_k = ", ".join(
            f"{k:g} N/m: {verdict}"
            for k, verdict in zip(
                compliance.pusher_stiffness_n_per_m, compliance[claim], strict=True
            )
        )
        lines.append(f"  - {claim}: {per_k}")
    return lines


def hybrid_lines(hybrid: pd.DataFrame, rule: str = "hybrid") -> list[str]:
    """The hybrid rule against the other support model at each stiffness, in the task's
    direction (r_stepV, deg), with the supports' forces (N)."""
    supports = list(dict.fromkeys(hybrid.support))
    others = [s for s in supports if s != rule]
    if rule not in supports or not others:
        return []
    other = others[0]
    wide = hybrid.set_index(["pusher_stiffness_n_per_m", "support"])
    lines = [
        f"\n**The hybrid model** against {other}: the straight-ahead push at P_max and the "
        "grid's best straight push, as r_stepV (the rotation along V_r', deg); forces in N."
    ]
    straight, best, pairs = [], [], []
    for k in sorted(set(hybrid.pusher_stiffness_n_per_m)):
        f, h = wide.loc[(k, other)], wide.loc[(k, rule)]
        lines.append(
            f"- {k:g} N/m: straight ahead {f.straight_r_stepV_deg:.2f} vs "
            f"{h.straight_r_stepV_deg:.2f} (yaw {f.straight_yaw_deg:.2f} vs "
            f"{h.straight_yaw_deg:.2f}); best straight push {f.best_straight_r_stepV_deg:.2f} vs "
            f"{h.best_straight_r_stepV_deg:.2f}. Thumb (s1) normal force "
            f"{f.straight_force_s1_n:.2f} vs {h.straight_force_s1_n:.2f}; tangential mount "
            f"force s1 {f.straight_mount_force_s1_x_n:.2f} vs {h.straight_mount_force_s1_x_n:.2f}, "
            f"s2 {f.straight_mount_force_s2_x_n:.2f} vs {h.straight_mount_force_s2_x_n:.2f}."
        )
        for row in (f, h):
            imbalance = row.straight_mount_force_s1_x_n - row.straight_mount_force_s2_x_n
            pairs.append((imbalance, row.straight_yaw_deg))
        if h.straight_r_stepV_deg > f.straight_r_stepV_deg:
            straight.append(f"{k:g}")
        if h.best_straight_r_stepV_deg > f.best_straight_r_stepV_deg:
            best.append(f"{k:g}")
    decided = [(i, y) for i, y in pairs if abs(i) >= IMBALANCE_TOLERANCE_N]
    same_sign = sum(np.sign(i) == np.sign(y) for i, y in decided)
    lines.append(
        "- Mechanism (one straight push per cell): the supports' tangential imbalance (s1 "
        "minus s2 mount force along the push) and the yaw: "
        + "; ".join(f"{i:+.2f} N, {y:+.2f} deg" for i, y in pairs)
        + f". Where the imbalance is at least {IMBALANCE_TOLERANCE_N:g} N ({len(decided)} of "
        f"{len(pairs)} cells) the yaw has its sign in {same_sign}."
    )
    lines.append(
        f"- P2 = -S_O2 enhances the rotation the task asks for, straight ahead at: "
        f"{', '.join(straight) + ' N/m' if straight else 'no stiffness'}; at the best straight "
        f"push at: {', '.join(best) + ' N/m' if best else 'no stiffness'}."
    )
    return lines


def object_lines(result: RobustnessResult) -> list[str]:
    """The transfer matrix in words: per target, its own path against the others', as a
    fraction of its physics best straight push, and how many executions kept the grasp."""
    m = result.transfer_matrix.set_index("learned on")
    fraction = result.transfer_fraction.set_index("learned on")
    valid = result.transfer_valid.set_index("learned on")
    names = list(fraction.index)
    learners = int(valid.to_numpy().max())
    own, other = own_and_other(fraction)
    lines = [
        "\n**The five objects** (learned on one object, executed on another; r_stepV of the "
        "valid executions, as a share of the target's best straight push found in physics).",
        f"- Own object: {own:.0%} of the target's best on average; another object: {other:.0%}.",
    ]

    def share(value: float) -> str:
        return "no execution kept the grasp" if np.isnan(value) else f"{value:.0%}"

    for target in names:
        others = fraction[target].drop(target).dropna()
        spread = f"{others.min():.0%} to {others.max():.0%}" if len(others) else share(np.nan)
        lines.append(
            f"- on {target} (best straight push {m.loc[PHYSICS_BEST, target]:.2f} deg in "
            f"physics, {m.loc[GRID_BEST, target]:.2f} at the best grid node): own path "
            f"{share(fraction.loc[target, target])} ({int(valid.loc[target, target])}/"
            f"{learners} valid), others {spread} "
            f"({int(valid[target].drop(target).sum())}/{learners * (len(names) - 1)} valid)."
        )
    return lines


def answers(result: RobustnessResult) -> str:
    """A short written answer per question, every number read from the result's tables."""
    c, sims = result.compliance, result.simulators
    lines = ["**Pusher compliance.**"]
    for row in c.itertuples(index=False):
        invalid = {
            k.removeprefix("invalid_"): v
            for k, v in row._asdict().items()
            if k.startswith("invalid_") and pd.notna(v) and v
        }
        reasons = ", ".join(f"{k} {int(v)}" for k, v in invalid.items()) or "none invalid"
        lines.append(
            f"- {row.pusher_stiffness_n_per_m:g} N/m: the tip follows "
            f"{row.travel_mean_fraction:.1%} of P_l on average over the valid pushes (at "
            f"{row.travel_longest_mm:g} mm: {row.travel_mean_fraction_at_longest:.1%}, "
            f"mean {row.travel_mean_tip_travel_at_longest_mm:.2f}, max "
            f"{row.travel_max_tip_travel_at_longest_mm:.2f}, straight ahead "
            f"{row.travel_straight_tip_travel_at_longest_mm:.2f} mm); {row.valid} of "
            f"{row.pushes} pushes valid ({reasons}); yaw {row.yaw_min_deg:.2f} to "
            f"{row.yaw_max_deg:.2f} deg; best grid node r_stepV "
            f"{row.best_straight_r_stepV_deg:.2f} deg, simulator optimum "
            f"{row.optimum_r_stepV_deg:.2f} deg."
        )
    lines.append("- The claims' verdicts (task outcome, Holm within each stiffness):")
    lines += _verdict_text(c)
    lines += hybrid_lines(result.hybrid)
    lines += object_lines(result)
    lines.append(
        f"\n**Learning per variant**: share learned by episode "
        f"{result.metrics['outcome_horizon']} (the claims' common horizon), task outcome."
    )
    for (agent, condition), part in result.learning.groupby(["agent", "condition"], sort=False):
        shares = ", ".join(
            f"{r.variant} {r.share_learned_by_horizon:.0%}" for r in part.itertuples()
        )
        lines.append(f"- {agent} {condition}: {shares}.")
    lines.append("\n**The simulator's fit** (fresh off-grid physics pushes; deg).")
    for row in sims.itertuples(index=False):
        lines.append(
            f"- {row.simulator}: RMSE yaw {row.offgrid_rmse_yaw_deg:.3f}, roll "
            f"{row.offgrid_rmse_roll_deg:.3f}, pitch {row.offgrid_rmse_pitch_deg:.3f} deg, "
            f"pk1 {row.offgrid_rmse_pk1:.2f} PDC; learned path r_stepV "
            f"{row.path_predicted_r_stepV_deg:.2f} predicted vs "
            f"{row.path_physics_r_stepV_deg:.2f} in physics; its straight-push peak at "
            f"({row.peak_theta_deg:g}, {row.peak_alpha_deg:g}) deg: "
            f"{row.peak_predicted_r_stepV_deg:.2f} predicted vs "
            f"{row.peak_physics_r_stepV_deg:.2f} in physics."
        )
    lines += fine_grid_lines(result.variants, sims)
    return "\n".join(lines)


def fine_grid_lines(variants_: pd.DataFrame, sims: pd.DataFrame) -> list[str]:
    """The finer grid against the study's: the best straight push each grid measured, and
    where each one's simulator puts the peak, predicted and in physics (deg)."""
    study = variants_[variants_.canonical].iloc[0]
    fine = variants_[variants_.grid_step_deg.notna()].iloc[0]
    step = f"{fine.grid_step_deg:g}"
    by_name = sims.set_index("simulator")
    coarse_sim, fine_sim = by_name.iloc[0], by_name.loc[f"{by_name.index[0]}_step{step}"]
    lines = [
        f"\n**The finer grid** ({step} deg against the study's).",
        f"- Best straight push measured: {fine.best_straight_r_stepV_deg:.2f} deg at "
        f"({fine.best_straight_theta_deg:g}, {fine.best_straight_alpha_deg:g}) on the "
        f"{step} deg grid, {study.best_straight_r_stepV_deg:.2f} deg at "
        f"({study.best_straight_theta_deg:g}, {study.best_straight_alpha_deg:g}) on the "
        "study's.",
    ]
    for name, row in (("study's grid", coarse_sim), (f"{step} deg grid", fine_sim)):
        gap = row.peak_physics_r_stepV_deg - row.peak_predicted_r_stepV_deg
        lines.append(
            f"- Simulator on the {name}: peak at ({row.peak_theta_deg:g}, "
            f"{row.peak_alpha_deg:g}) deg, {row.peak_predicted_r_stepV_deg:.2f} predicted, "
            f"{row.peak_physics_r_stepV_deg:.2f} in physics (physics {gap:+.2f} deg above it)."
        )
    return lines
