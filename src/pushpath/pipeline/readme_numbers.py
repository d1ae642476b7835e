"""The README's result numbers: a block between two markers in ``README.md``, generated from
the committed record (``results/sensitivity/tables/``, ``results/tables/``) whenever the
canonical ``docs/results.md`` is, so the front page's numbers and the record cannot drift
(``tests/pipeline/test_readme_numbers.py`` fails when they do)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from ..files import write_text_atomic
from ..runs import COMMITTED_RESULTS, REPO_ROOT
from ..sensitivity.report import LEARNER_LABELS
from ..vocabulary import PRIMARY_CRITERION
from .markdown import MissingResults

README = REPO_ROOT / "README.md"
START = "<!-- numbers: generated from results/ by pushpath results-page; do not edit -->"
END = "<!-- numbers: end -->"


def _read(results: Path, part: str) -> pd.DataFrame:
    path = results / part
    if not path.is_file():
        raise MissingResults(part)
    return pd.read_csv(path)


def _median(row) -> str:
    if row.median_censored:
        return f"none by {int(row.budget)}"
    return f"{row.median_episodes:.0f} [{row.ci_low:.0f}, {row.ci_high:.0f}]"


def _verdict(row) -> str:
    return row.verdict if pd.isna(row.p_holm) else f"{row.verdict}, Holm p {row.p_holm:.2g}"


def numbers_block(results: Path = COMMITTED_RESULTS) -> str:
    """The block's Markdown: the tuned comparison, claim 1 there, claim 2 at the slides'
    weight and at its best weight, and the pipeline's run of the tables as printed."""
    tuned = _read(results, "sensitivity/tables/tuned_comparison.csv")
    claims = _read(results, "sensitivity/tables/sensitivity_claims.csv")
    ratios = _read(results, "sensitivity/tables/haptic_ratios.csv")
    summary = _read(results, "tables/comparison_summary.csv")
    lines = [
        "Median episodes before learned [95% CI] at each learner's tuned step, 30 evaluation "
        "seeds, task outcome (`docs/results.md` has every number):",
        "",
        "| learner | alpha | visual | visual-haptic (w = 0.01) |",
        "|---|---|---|---|",
    ]
    for learner, rows in tuned.groupby("learner", sort=False):
        by = rows.set_index("condition")
        cells = [
            f"{_median(by.loc[c])}, {by.loc[c, 'learned']:.0%} learned"
            for c in ("visual", "visual_haptic")
        ]
        alpha = by.learning_rate.iloc[0]
        lines.append(f"| {LEARNER_LABELS[learner]} | {alpha:.3g} | {cells[0]} | {cells[1]} |")
    first = claims[claims.claim.str.startswith("1")]
    lines += [
        "",
        "- Claim 1 (NAC faster than REINFORCE) at tuned steps: "
        + "; ".join(
            f"{LEARNER_LABELS[a]}: "
            + ", ".join(f"{r.condition} {_verdict(r)}" for r in rows.itertuples())
            for a, rows in first.groupby("a", sort=False)
        )
        + ".",
    ]
    second = claims[claims.claim.str.startswith("2") & ~claims.control]
    slides = second[second.haptic_weight.round(3).isin([0.01, 0.573])]
    lines.append(
        "- Claim 2 at the slides' weight (w = 0.01 read in deg, 0.573 in rad): "
        + "; ".join(
            f"{LEARNER_LABELS[r.a]} w = {r.haptic_weight:.3g}, pK' {r.haptic_reference}: "
            f"{_verdict(r)}"
            for r in slides.itertuples()
        )
        + "."
    )
    best = ratios[~ratios.censored].sort_values("ratio").groupby("learner", sort=False).head(1)
    lines.append(
        "- Claim 2, the smallest VH/V ratio of median episodes per learner: "
        + "; ".join(
            f"{LEARNER_LABELS[r.learner]} {r.ratio:.2f} [{r.ratio_low:.2f}, {r.ratio_high:.2f}] "
            f"at w = {r.haptic_weight:.3g}, pK' {r.haptic_reference}"
            for r in best.itertuples()
        )
        + "."
    )
    printed = summary[
        (summary.criterion == PRIMARY_CRITERION) & summary.agent.isin(["reinforce", "nac"])
    ]
    lines.append(
        "- The tables as printed (the pipeline's run, returns in deg), share learned: "
        + ", ".join(f"{r.label} {r.learned:.0%}" for r in printed.itertuples())
        + "."
    )
    return "\n".join(lines)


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
