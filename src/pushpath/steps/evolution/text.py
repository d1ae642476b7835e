"""Notebook 01's generated text: the hybrid's difference line and the conclusion's sentences."""

from __future__ import annotations

import pandas as pd


def difference_line(diff: pd.DataFrame, reference: str) -> str:
    """Means over the pushes valid in both: yaw difference, |yaw| change, slip difference."""
    both = diff[diff.both_valid]
    abs_change = both.yaw_deg_hybrid.abs() - both[f"yaw_deg_{reference}"].abs()
    return (
        f"hybrid minus {reference} over {len(both)} pushes valid in both: yaw difference mean "
        f"{both.yaw_deg_diff.mean():+.3f} deg, |yaw| change mean {abs_change.mean():+.3f} deg; "
        f"slip difference mean {both.slip_mm_diff.mean():+.3f} mm"
    )


def conclusion_lines(conclusion) -> list[str]:
    """A :class:`~.reading.Conclusion` as sentences, one per finding (this module reads its
    fields and imports nothing of :mod:`.reading`, which calls it)."""
    lines = []
    pick, ref = conclusion.recommended, conclusion.reference_name
    if pick is None:
        lines.append(
            "No support model with both supports kept the grasp on every push: widen the "
            "validity check or shrink the push set before the density experiment."
        )
    else:
        lines.append(
            f"Recommended for the density push experiment: {pick.name} -- the largest mean "
            f"|yaw per mm| ({pick.mean_abs_yaw_per_mm:.3f} deg/mm, max "
            f"{pick.max_abs_yaw_per_mm:.3f}) among the models with all three pressures and "
            f"no grasp loss in {pick.n_pushes} pushes; mean slip {pick.mean_slip_mm:.2f} mm."
        )
        signs = (
            "both signs of yaw, so the desired positive yaw is reachable"
            if pick.both_yaw_signs
            else "yaw of one sign only"
        )
        lines.append(
            f"With {pick.name}, yaw per mm spans {pick.min_yaw_per_mm:+.3f} .. "
            f"{pick.max_yaw_per_mm:+.3f} deg/mm over the push set: {signs}."
        )
    other = conclusion.largest_yaw_any
    if other is not None and (pick is None or other.name != pick.name):
        how = (
            f"it turns the object about the single thumb contact (slip there "
            f"{other.mean_slip_mm:.2f} mm on average) while its centre moves up to "
            f"{other.max_centre_shift_mm:.2f} mm"
            if other.mean_slip_mm < 0.2
            else f"the object slides over the thumb ({other.mean_slip_mm:.2f} mm on average)"
        )
        lines.append(
            f"{other.name} turns the box more ({other.mean_abs_yaw_per_mm:.3f} deg/mm) but "
            f"has no second support, so pk4 stays at the baseline; {how}."
        )
    if conclusion.hybrid is not None and conclusion.reference is not None:
        h, f = conclusion.hybrid, conclusion.reference
        verb = "less" if h.mean_abs_yaw_per_mm < f.mean_abs_yaw_per_mm else "more"
        lines.append(
            f"The literal hybrid model (P2 = -S_O2) gives {verb} yaw than {ref} on the "
            f"box: mean |yaw per mm| {h.mean_abs_yaw_per_mm:.3f} vs "
            f"{f.mean_abs_yaw_per_mm:.3f} deg/mm."
        )
    for yaw_ref, yaw_hybrid in conclusion.straight_yaw_deg:
        lines.append(
            f"Straight push (theta 0, alpha {conclusion.flat_alpha_deg:g}, "
            f"{conclusion.longest_mm:g} mm): "
            f"yaw {yaw_ref:+.2f} deg with {ref}, {yaw_hybrid:+.2f} deg with hybrid."
        )
    lines.append(
        "Hybrid across objects: "
        + ", ".join(
            f"{o.name} {o.mean_abs_yaw_per_mm:.3f} deg/mm ({o.grasp_losses} losses)"
            for o in conclusion.hybrid_objects
        )
        + "."
    )
    if conclusion.more_yaw_objects is not None:
        lines.append(
            f"Compared with {ref}, the hybrid gives more mean |yaw per mm| on: "
            f"{', '.join(conclusion.more_yaw_objects) or 'no object'}; fewer grasp losses on: "
            f"{', '.join(conclusion.fewer_losses_objects) or 'no object'}; more grasp losses on: "
            f"{', '.join(conclusion.more_losses_objects) or 'no object'}."
        )
    lines.append(
        f"AprilTag tracking error: mean {conclusion.tag_mean_deg:.3f}, "
        f"max {conclusion.tag_max_deg:.3f} deg over {conclusion.tag_poses} poses on "
        f"{conclusion.tag_objects} objects, {conclusion.tag_missed} missed"
        + (
            ": the visual feature is good to under a degree."
            if conclusion.tag_max_deg < 1.0
            else "."
        )
    )
    return lines
