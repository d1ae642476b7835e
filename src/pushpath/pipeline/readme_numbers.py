"""The README's result numbers: a block between two markers in ``README.md``, generated from
the committed record (``results/sensitivity/tables/``, ``results/tables/``) whenever the
canonical ``docs/results.md`` is, so the front page's numbers and the record cannot drift
(``tests/pipeline/test_readme_numbers.py`` fails when they do)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from ..files import write_text_atomic
from ..runs import COMMITTED_RESULTS, REPO_ROOT
from ..sensitivity.report import LEARNER_LABELS
from ..vocabulary import CONDITIONS, PRIMARY_CRITERION, STUDY_AGENTS
from .markdown import MissingResults, read_record

README = REPO_ROOT / "README.md"
START = "<!-- numbers: generated from results/ by pushpath results-page; do not edit -->"
END = "<!-- numbers: end -->"


MISSING = "–"
"""A cell the record has no row for."""


def _true(value) -> bool:
    """A boolean column's value read from CSV, blank (NaN) as False."""
    return bool(value) if not pd.isna(value) else False


def _tuned_cell(by: pd.DataFrame, condition: str) -> str:
    if condition not in by.index:
        return MISSING
    row = by.loc[condition]
    if _true(row.median_censored):
        median = f"none by {int(row.budget)}"
    else:
        median = f"{row.median_episodes:.0f} [{row.ci_low:.0f}, {row.ci_high:.0f}]"
    return f"alpha {row.learning_rate:.3g}: {median}, {row.learned:.0%} learned"


def _verdict(row) -> str:
    return row.verdict if pd.isna(row.p_holm) else f"{row.verdict} (Holm p {row.p_holm:.2g})"


def _short(row, label: str) -> str:
    """:func:`_verdict` without the learner's name, which the table's row gives:
    ``'not testable: VH never learns'``."""
    return _verdict(row).replace(f": {label} ", ": ")


def numbers_block(results: Path = COMMITTED_RESULTS) -> str:
    """The block's Markdown: the tuned comparison, claim 1 there, claim 2 at the slides'
    weight and at its best weight, and the pipeline's run of the tables as printed."""
    tuned = read_record(results, "sensitivity/tables/tuned_comparison.csv")
    claims = read_record(results, "sensitivity/tables/sensitivity_claims.csv")
    ratios = read_record(results, "sensitivity/tables/haptic_ratios.csv")
    summary = read_record(results, "tables/comparison_summary.csv")
    tuned = tuned[tuned.learner.isin(list(LEARNER_LABELS))]
    lines = [
        "Median episodes before learned [95% CI] at each learner's tuned step, "
        f"{int(tuned.n.max())} evaluation seeds, task outcome (`docs/results.md` has every "
        "number):",
        "",
        "| learner | visual | visual-haptic (the slides' k = [1, 1/100]) |",
        "|---|---|---|",
    ]
    for learner, rows in tuned.groupby("learner", sort=False):
        by = rows.drop_duplicates("condition").set_index("condition")
        cells = [_tuned_cell(by, c) for c in CONDITIONS]
        lines.append(f"| {LEARNER_LABELS[learner]} | {cells[0]} | {cells[1]} |")
    lines += [
        "",
        "Claim 1, NAC faster than REINFORCE at tuned steps (Holm over all the tests):",
        "",
    ]
    lines += ["| NAC rule | visual | visual-haptic |", "|---|---|---|"]
    claims = claims[claims.a.isin(list(LEARNER_LABELS))]
    first = claims[claims.claim.str.startswith("1")]
    for a, rows in first.groupby("a", sort=False):
        by = rows.drop_duplicates("condition").set_index("condition")
        cells = [
            _short(by.loc[c], LEARNER_LABELS[a]) if c in by.index else MISSING for c in CONDITIONS
        ]
        lines.append(f"| {LEARNER_LABELS[a]} | {cells[0]} | {cells[1]} |")
    second = claims[claims.claim.str.startswith("2") & ~claims.control.map(_true)]
    weights = sorted(second.haptic_weight.unique())
    keys = ["learner", "haptic_weight", "haptic_reference"]
    ratio = ratios.drop_duplicates(keys).set_index(keys)
    lines += [
        "",
        "Claim 2, visual-haptic faster than visual-only, along the haptic weight w = k_H / k_V "
        "(the slides' 1/100 is w = 0.01 read in deg, 0.573 read in rad); each cell: the VH/V "
        "ratio of median episodes [95% CI] and the verdict:",
        "",
        "| learner | pK' | " + " | ".join(f"w = {w:.3g}" for w in weights) + " |",
        "|---|---|" + "---|" * len(weights),
    ]
    for (learner, reference), rows in second.groupby(["a", "haptic_reference"], sort=False):
        by = rows.drop_duplicates("haptic_weight").set_index("haptic_weight")
        cells = []
        for w in weights:
            if w not in by.index or (learner, w, reference) not in ratio.index:
                cells.append(MISSING)
                continue
            r = ratio.loc[(learner, w, reference)]
            censored = " (VH censored)" if _true(r.censored) else ""
            cells.append(
                f"{r.ratio:.2f} [{r.ratio_low:.2f}, {r.ratio_high:.2f}]{censored}: "
                + _short(by.loc[w], LEARNER_LABELS[learner])
            )
        lines.append(f"| {LEARNER_LABELS[learner]} | {reference} | " + " | ".join(cells) + " |")
    lines.append("")
    printed = summary[(summary.criterion == PRIMARY_CRITERION) & summary.agent.isin(STUDY_AGENTS)]
    lines.append(
        "The tables as printed (the pipeline's run, returns in deg), share learned: "
        + ", ".join(f"{r.label} {r.learned:.0%}" for r in printed.itertuples())
        + "."
    )
    lines += ["", paths_line(results), "", refinement_line(results)]
    return "\n".join(lines)


def paths_line(results: Path = COMMITTED_RESULTS) -> str:
    """One sentence of the path study's answer (``pushpath paths``, read by step 08)."""
    path = results / "metrics" / "paths_in_physics.json"
    if not path.is_file():
        return "Paths in physics: not in this record (`pushpath paths`, then step 08)."
    m = json.loads(path.read_text())
    learning = read_record(results, "paths/tables/paths_learning.csv")
    best_arm = learning.loc[learning["physics"].idxmax()]
    return (
        f"Paths in physics (`pushpath paths`): a random 12-step path's outcome differs from "
        f"the straight push to its end point by {m['path_dependence_rmse_deg']:.2f} deg RMSE "
        f"(AprilTag error {m['apriltag_mean_error_deg']:.2f} deg); a CMA-ES search of "
        f"{m['search_episodes']} physics episodes found a best path "
        f"{m['search_best_minus_straight_deg']:+.2f} deg from the best straight push "
        f"({m['best_straight_r_stepV_deg']:.2f} deg); learning in physics, the best arm's "
        f"median final path is {best_arm['physics']:.2f} deg ({best_arm['arm']}, "
        f"{best_arm['condition']}, {int(best_arm['learned'])}/{int(best_arm['learners'])} "
        "learned)."
    )


def refinement_line(results: Path = COMMITTED_RESULTS) -> str:
    """One sentence of the refinement loop's answer (``pushpath refine``)."""
    try:
        rounds = read_record(results, "refinement/tables/refinement_rounds.csv")
        arms = read_record(results, "refinement/tables/refinement_arms.csv")
    except MissingResults:
        return "Refinement: not in this record (`pushpath refine`)."
    loop = rounds[rounds.design == "loop"].sort_values("round")
    first, last = loop.iloc[0], loop.iloc[-1]
    pushes = int(last.pushes_fitted)

    def best_gap(design: str) -> pd.Series:
        rows = arms[(arms.design == design) & (arms.pushes_fitted == pushes)]
        return rows.loc[rows.gap_to_best_deg.idxmax()]

    loop_best, blind_best = best_gap("loop"), best_gap("blind")
    target = json.loads((results / "refinement/metrics/refinement.json").read_text())
    gap = float(target["target_gap_deg"])
    return (
        f"Refining the simulator where the learners go (`pushpath refine`): with {pushes} "
        f"extra physics pushes its error at the physics optimum went from "
        f"{first.error_at_physics_optimum_deg:+.2f} to {last.error_at_physics_optimum_deg:+.2f} "
        f"deg; the best arm's learned paths end {loop_best.gap_to_best_deg:+.2f} deg from the "
        f"best straight push in physics ({loop_best.arm}), against "
        f"{blind_best.gap_to_best_deg:+.2f} deg with as many pushes spent blindly "
        f"({blind_best.arm}; the target, within {gap:g} deg, is "
        f"{'met' if loop_best.gap_to_best_deg >= -gap else 'not met'} by the loop)."
    )


def render(readme: str, results: Path = COMMITTED_RESULTS) -> str:
    """``readme`` with the text between :data:`START` and :data:`END` replaced by
    :func:`numbers_block`; ValueError when the markers are missing or out of order."""
    start, end = readme.find(START), readme.find(END)
    if start < 0 or end < start:
        raise ValueError(f"README.md has no '{START}' ... '{END}' block; put both markers back")
    return readme[: start + len(START)] + "\n" + numbers_block(results) + "\n" + readme[end:]


def write_readme_numbers(results: Path = COMMITTED_RESULTS, readme: Path = README) -> Path:
    """Rewrite the README's block from ``results`` (write, then rename)."""
    write_text_atomic(readme, render(readme.read_text(), results))
    return readme
