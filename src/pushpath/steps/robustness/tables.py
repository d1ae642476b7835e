"""Notebook 07's tables, from the jobs' results: variants, learning, verdicts, transfer,
the simulators' fit, and ``metrics/robustness.json``."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import torch

from ...metrics.stats import CLAIMS, claim_family
from ...metrics.survival import censor_at
from ...metrics.transfer import best_straight_push
from ...robustness.jobs import (
    VariantResult,
)
from ...robustness.summaries import grid_row
from ...scene.travel import push_travel
from ...surrogate import APPROXIMATORS
from ...surrogate.crossval import scores
from ...vocabulary import PRIMARY_CRITERION

OUTPUTS = tuple(c for columns in APPROXIMATORS.values() for c in columns)
"""The simulator's outputs scored off the grid: roll, pitch, yaw (deg), pk1, pk2, pk4 (PDC)."""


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
    averaged: pd.DataFrame
    """Per source and target, whether the cell enters the own/other-object averages
    (:func:`own_and_other`): at least ``min_valid_share`` of its executions kept the grasp."""


def transfer_frames(
    paths_on: dict[str, pd.DataFrame],
    best_on: dict[str, dict],
    objects: dict[str, VariantResult],
    desired,
    min_valid_share: float,
) -> Transfer:
    """The transfer matrix of the executed paths (``paths_on``: target -> its executions),
    each target's best straight push in physics (``best_on``), its grid's best node and its
    simulator's CEM optimum. An execution that lost the grasp (invalid) is counted, not
    averaged; a cell with under ``min_valid_share`` of its executions valid is kept in the
    matrix but left out of the averages."""
    executed = pd.concat(
        [frame.assign(target=target) for target, frame in paths_on.items()], ignore_index=True
    )
    names = list(objects)
    ok = executed[executed.valid.astype(bool)]
    matrix = ok.groupby(["source", "target"]).r_stepV.mean().unstack("target")
    matrix = matrix.reindex(index=names, columns=names)
    by_cell = executed.groupby(["source", "target"]).valid
    valid = by_cell.sum().unstack("target").reindex(index=names, columns=names)
    share = (by_cell.sum() / by_cell.size()).unstack("target").reindex(index=names, columns=names)
    averaged = share.fillna(0.0) >= min_valid_share
    physics = pd.Series({t: best_on[t]["r_stepV"] for t in names})
    fraction = matrix / physics
    matrix.loc[PHYSICS_BEST] = physics
    matrix.loc[GRID_BEST] = [
        best_straight_push(objects[t].frame, desired)["r_stepV"] for t in names
    ]
    matrix.loc[SIMULATOR_BEST] = [objects[t].optimum_deg for t in names]

    def tidy(frame: pd.DataFrame) -> pd.DataFrame:
        return frame.rename_axis(index="learned on", columns="executed on").reset_index()

    return Transfer(executed, tidy(matrix), tidy(valid), tidy(fraction), tidy(averaged))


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


def own_and_other(square: pd.DataFrame, averaged: pd.DataFrame) -> tuple[float, float]:
    """Mean of the diagonal (own object) and of the rest (another object) of ``square``, over
    the cells ``averaged`` keeps (:attr:`Transfer.averaged`, same index and columns); NaN
    where none is kept."""
    values = square.to_numpy(float)
    values = np.where(averaged.loc[square.index, square.columns].to_numpy(bool), values, np.nan)
    own = np.eye(len(values), dtype=bool)

    def mean(cells: np.ndarray) -> float:
        cells = cells[~np.isnan(cells)]
        return float(cells.mean()) if len(cells) else float("nan")

    return mean(values[own]), mean(values[~own])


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
    averaged = transfer.averaged.set_index("learned on")
    own, other = own_and_other(transfer.fraction.set_index("learned on"), averaged)
    metrics["transfer_own_object_fraction"] = own
    metrics["transfer_other_object_fraction"] = other
    metrics["transfer_cells_left_out"] = int((~averaged.to_numpy(bool)).sum())
    per_cell = transfer.executed.groupby(["source", "target"]).size()
    metrics["transfer_executions_per_cell"] = int(per_cell.max())
    for row in sims.itertuples():
        metrics[f"offgrid_rmse_yaw_deg_{row.simulator}"] = float(row.offgrid_rmse_yaw_deg)
    return metrics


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
    transfer_averaged: pd.DataFrame
    simulators: pd.DataFrame
    metrics: dict
