"""Notebook 07's generated text: a short written answer per question, every number read from
the result's tables."""

from __future__ import annotations

import numpy as np
import pandas as pd

from .tables import (
    GRID_BEST,
    IMBALANCE_TOLERANCE_N,
    PHYSICS_BEST,
    RobustnessResult,
    own_and_other,
)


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
    averaged = result.transfer_averaged.set_index("learned on").astype(bool)
    names = list(fraction.index)
    learners = int(result.metrics["transfer_executions_per_cell"])
    rule = result.metrics["transfer_min_valid_share"]
    own, other = own_and_other(fraction, averaged)
    left_out = int((~averaged.to_numpy()).sum())
    lines = [
        "\n**The five objects** (learned on one object, executed on another; r_stepV of the "
        "valid executions, as a share of the target's best straight push found in physics).",
        f"- Own object: {percent(own)} of the target's best on average; another object: "
        f"{percent(other)}. A cell enters these averages only when at least {rule:.0%} of its "
        f"{learners} executions kept the grasp: {left_out} of {averaged.size} cells are left "
        "out (marked below).",
    ]

    def share(source: str, target: str) -> str:
        value = fraction.loc[source, target]
        if np.isnan(value):
            return "no execution kept the grasp"
        return f"{value:.0%}" + ("" if averaged.loc[source, target] else " (left out)")

    for target in names:
        kept = averaged[target].drop(target)
        others = fraction[target].drop(target)[kept]
        spread = (
            f"{others.min():.0%} to {others.max():.0%}"
            if len(others)
            else "no other object's cell has enough valid executions"
        )
        lines.append(
            f"- on {target} (best straight push {m.loc[PHYSICS_BEST, target]:.2f} deg in "
            f"physics, {m.loc[GRID_BEST, target]:.2f} at the best grid node): own path "
            f"{share(target, target)} ({int(valid.loc[target, target])}/{learners} valid), "
            f"others {spread} over {int(kept.sum())} of {len(kept)} objects "
            f"({int(valid[target].drop(target).sum())}/{learners * (len(names) - 1)} valid)."
        )
    return lines


def percent(value: float) -> str:
    """A share as a whole percentage, or a dash where nothing was averaged."""
    return "-" if np.isnan(value) else f"{value:.0%}"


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
